// Panel 6: the timeline: floor IoU, valid fraction and the ground stage's time per frame, and
// the vibration and radar events; the slider scrubs back through the frames kept.
#include <algorithm>
#include <cstdio>

#include "sim/window/panels.h"

namespace vwc::sim::window {

namespace {

void Series(const char* label, const std::vector<float>& values, float lo, float hi) {
  char overlay[64];
  std::snprintf(overlay, sizeof overlay, "%s %.3g", label, values.empty() ? 0.0f : values.back());
  ImGui::PlotLines("##series", values.data(), static_cast<int>(values.size()), 0, overlay, lo, hi,
                   ImVec2(ImGui::GetContentRegionAvail().x, 60));
}

}  // namespace

void DrawTimelinePanel(const Snapshot& s, UiState& ui) {
  if (BeginPanel("Timeline", ui)) {
    std::vector<float> iou, valid, ms;
    for (const TimelineSample& t : s.timeline) {
      iou.push_back(std::max(0.0f, t.floor_iou));
      valid.push_back(t.valid_fraction);
      ms.push_back(t.total_ms);
    }
    // no anti-aliased fringes on the plots: llvmpipe pays per thin triangle
    ImDrawList* draw_list = ImGui::GetWindowDrawList();
    const ImDrawListFlags flags = draw_list->Flags;
    draw_list->Flags &= ~ImDrawListFlags_AntiAliasedLines;
    ImGui::PushID("iou");
    Series("floor IoU", iou, 0, 1);
    ImGui::PopID();
    ImGui::PushID("valid");
    Series("valid fraction", valid, 0, 1);
    ImGui::PopID();
    ImGui::PushID("ms");
    Series("ground stage ms", ms, 0, 50);
    ImGui::PopID();
    draw_list->Flags = flags;
    // the events: vibration (orange) and radar bursts (white ticks), one column per frame
    const ImVec2 p = ImGui::GetCursorScreenPos();
    const float w = ImGui::GetContentRegionAvail().x, h = 24;
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->AddRectFilled(p, ImVec2(p.x + w, p.y + h), IM_COL32(30, 30, 36, 255));
    const std::size_t n = s.timeline.size();
    for (std::size_t k = 0; k < n; ++k) {
      const float x0 = p.x + w * k / std::max<std::size_t>(n, 1);
      const float x1 = p.x + w * (k + 1) / std::max<std::size_t>(n, 1);
      if (s.timeline[k].vibration)
        draw->AddRectFilled(ImVec2(x0, p.y), ImVec2(x1, p.y + h / 2), IM_COL32(255, 170, 0, 255));
      if (s.timeline[k].bursts > 0)
        draw->AddRectFilled(ImVec2(x0, p.y + h / 2 + 2), ImVec2(x1, p.y + h),
                            IM_COL32(220, 220, 220, 60 + 40 * std::min(4, s.timeline[k].bursts)));
    }
    ImGui::Dummy(ImVec2(w, h));
    ImGui::TextDisabled("vibration (orange), radar bursts (white)");
    // scrubbing: the frames kept (the last 30 s)
    const int kept = static_cast<int>(s.recent.size());
    int shown = ui.scrub < 0 ? kept - 1 : ui.scrub;
    ImGui::SetNextItemWidth(-90);
    if (kept > 0 && ImGui::SliderInt("##scrub", &shown, 0, kept - 1, "frame %d of the kept"))
      ui.scrub = shown >= kept - 1 ? -1 : shown;
    ImGui::SameLine();
    if (ImGui::Button(ui.scrub < 0 ? "live" : "back to live")) ui.scrub = -1;
    if (const FrameView* v = ShownFrame(s, ui))
      ImGui::Text(
          "t %.1f s  IoU %s  ground %.1f ms (organize %.1f, v-disp %.1f, hough %.1f, "
          "ransac %.1f)",
          v->time_s, v->floor_iou ? std::to_string(*v->floor_iou).substr(0, 5).c_str() : "-",
          v->times.total_ms, v->times.organize_ms, v->times.vdisparity_ms, v->times.hough_ms,
          v->times.ransac_ms);
  }
  EndPanel("Timeline", ui);
}

}  // namespace vwc::sim::window
