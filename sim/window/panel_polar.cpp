// Panel 4: the Conservative Polar Histogram's 72 sectors (§3.3.1) as a polar plot beside the
// true polar histogram (eval/true_polar_histogram.h), ahead up: each sector red from its nearest
// obstacle outwards, the tactile sector (+-10 deg, 1 m, §3.3.2) outlined, lit while the vibrator
// is on, and the radar's bins lit in turn as they sound.
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/units.h"
#include "sim/window/panels.h"

namespace vwc::sim::window {

namespace {

constexpr double kMaxRangeM = 4.0;  // the plot's radius: the sensor's 4 m range
using core::kDegToRad;

// Screen direction of a CPH angle beta (§3.3.1, beta clockwise seen from above) relative to the
// heading: ahead up, right to the right.
ImVec2 Direction(double beta_deg, double heading_deg) {
  const double a = (beta_deg - heading_deg) * kDegToRad;
  return ImVec2(static_cast<float>(std::sin(a)), static_cast<float>(-std::cos(a)));
}

void Wedge(ImDrawList* draw, ImVec2 c, float r0, float r1, double b0_deg, double b1_deg,
           double heading_deg, ImU32 colour) {
  const int n = 4;
  for (int j = 0; j < n; ++j) {
    const double a0 = b0_deg + (b1_deg - b0_deg) * j / n,
                 a1 = b0_deg + (b1_deg - b0_deg) * (j + 1) / n;
    const ImVec2 d0 = Direction(a0, heading_deg), d1 = Direction(a1, heading_deg);
    draw->AddQuadFilled(
        ImVec2(c.x + d0.x * r0, c.y + d0.y * r0), ImVec2(c.x + d0.x * r1, c.y + d0.y * r1),
        ImVec2(c.x + d1.x * r1, c.y + d1.y * r1), ImVec2(c.x + d1.x * r0, c.y + d1.y * r0), colour);
  }
}

// The radar's bursts sounding at the UI time, looped over the frame's 0.2 s warning cycle.
std::vector<const RadarBurst*> Sounding(const FrameView& v, double ui_time_s) {
  std::vector<const RadarBurst*> now;
  const double phase_s = std::fmod(ui_time_s, 0.2);
  for (const RadarBurst& b : v.bursts) {
    const double t = b.start_s - v.time_s;
    if (phase_s + 1e-9 < t || phase_s >= t + std::max(b.duration_s, 0.06)) continue;
    now.push_back(&b);
  }
  return now;
}

// The plot with its title at p (side wide): rings, sectors, the tactile sector, the radar.
void PaintPlot(ImDrawList* draw, const FrameView& v, const std::vector<double>& sectors,
               const char* title, const std::vector<const RadarBurst*>& sounding, ImVec2 p,
               ImVec2 c, float radius) {
  // no anti-aliased fringes on the wedges and rings: llvmpipe pays per thin triangle
  draw->Flags &= ~(ImDrawListFlags_AntiAliasedFill | ImDrawListFlags_AntiAliasedLines);
  draw->AddText(p, IM_COL32(220, 220, 220, 255), title);
  draw->AddCircleFilled(c, radius, IM_COL32(25, 28, 32, 255), 72);
  const int bins = static_cast<int>(sectors.size());
  const double width_deg = bins > 0 ? 360.0 / bins : 5;
  // range rings every metre, ahead marked (beneath the sectors)
  for (int m = 1; m <= static_cast<int>(kMaxRangeM); ++m)
    draw->AddCircle(c, static_cast<float>(radius * m / kMaxRangeM), IM_COL32(90, 90, 90, 160), 72);
  draw->AddLine(c, ImVec2(c.x, c.y - radius), IM_COL32(120, 120, 120, 200));
  // the sectors: red from the nearest obstacle to the edge
  for (int k = 0; k < bins; ++k) {
    const double d = sectors[k];
    if (!std::isfinite(d) || d > kMaxRangeM) continue;
    const float r0 = static_cast<float>(radius * d / kMaxRangeM);
    Wedge(draw, c, r0, radius, k * width_deg, (k + 1) * width_deg, v.heading_deg,
          IM_COL32(220, 30, 30, 255));
  }
  // the tactile sector: +-10 deg, 1 m
  const float tactile_r = static_cast<float>(radius * v.tactile_distance_m / kMaxRangeM);
  const double h = v.heading_deg, w = v.tactile_half_width_deg;
  if (v.vibration) Wedge(draw, c, 0, tactile_r, h - w, h + w, h, IM_COL32(255, 170, 0, 200));
  const ImVec2 l = Direction(h - w, h), r = Direction(h + w, h);
  draw->AddLine(c, ImVec2(c.x + l.x * tactile_r, c.y + l.y * tactile_r),
                IM_COL32(80, 160, 255, 255), 2);
  draw->AddLine(c, ImVec2(c.x + r.x * tactile_r, c.y + r.y * tactile_r),
                IM_COL32(80, 160, 255, 255), 2);
  draw->PathArcTo(c, tactile_r, static_cast<float>(-M_PI / 2 - w * kDegToRad),
                  static_cast<float>(-M_PI / 2 + w * kDegToRad), 12);
  draw->PathStroke(IM_COL32(80, 160, 255, 255), 0, 2);
  // the radar: the bursts sounding now
  for (const RadarBurst* b : sounding)
    Wedge(draw, c, 0, radius, b->bin * width_deg, (b->bin + 1) * width_deg, h,
          IM_COL32(255, 255, 255, 110));
}

void Plot(const FrameView& v, const std::vector<double>& sectors, const char* title, bool radar,
          PolarPlotGeometry& geometry, const UiState& ui) {
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float side = std::max(40.0f, std::min(avail.x, avail.y - 20));
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float radius = side * 0.46f;
  const ImVec2 c(p.x + side / 2, p.y + side / 2 + 16);
  geometry = {c.x, c.y, radius, kMaxRangeM};
  const std::vector<const RadarBurst*> sounding =
      radar ? Sounding(v, ui.ui_time_s) : std::vector<const RadarBurst*>{};
  // the picture, painted again only when the frame or the sounding burst changed
  ImDrawList* target = ImGui::GetWindowDrawList();
  CanvasKey key;
  key.Add(&v).Add(v.index).Add(v.time_s).Add(sectors.data()).Add(target->Flags);
  for (const RadarBurst* b : sounding) key.Add(b);
  const ImVec2 size(side, side + 16);
  ui.canvases->Draw(title, key, p, size, ui.background, target, [&](ImDrawList& list) {
    PaintPlot(&list, v, sectors, title, sounding, p, c, radius);
  });
  ImGui::Dummy(size);
}

}  // namespace

void DrawPolarPanel(const Snapshot& s, UiState& ui) {
  if (BeginPanel("Polar histogram", ui)) {
    const FrameView* v = ShownFrame(s, ui);
    if (v != nullptr) {
      const float half = ImGui::GetContentRegionAvail().x / 2 - 4;
      ImGui::BeginChild("cph", ImVec2(half, -24), false, ImGuiWindowFlags_NoScrollbar);
      Plot(*v, v->cph_m, "CPH (device)", true, ui.polar[0], ui);
      ImGui::EndChild();
      ImGui::SameLine();
      ImGui::BeginChild("truth", ImVec2(half, -24), false, ImGuiWindowFlags_NoScrollbar);
      Plot(*v, v->true_m, "true polar histogram", false, ui.polar[1], ui);
      ImGui::EndChild();
      ImGui::Text("vibration %s   %zu radar bursts this cycle", v->vibration ? "ON" : "off",
                  v->bursts.size());
    }
  }
  EndPanel("Polar histogram", ui);
}

}  // namespace vwc::sim::window
