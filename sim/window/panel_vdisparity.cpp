// Panel 3: the v-disparity map (x = disparity index, y = image row, §4.4.1) with every Hough line
// (grey), the angle window's border-crossing bounds (orange), the accepted lines (cyan) and the
// chosen floor line (green), as Fig. 5.8 and 5.10 draw them.
#include <algorithm>

#include "sim/window/panels.h"

namespace vwc::sim::window {

void DrawVDisparityPanel(const Snapshot& s, UiState& ui) {
  if (BeginPanel("v-disparity", ui)) {
    const FrameView* v = ShownFrame(s, ui);
    if (v != nullptr && v->vd_rows > 0) {
      const ImTextureID tex =
          ui.textures->Get("vdisparity", v->index, v->vd_bins, v->vd_rows, v->vd_rgb);
      const ImVec2 avail = ImGui::GetContentRegionAvail();
      const float scale =
          std::max(0.1f, std::min(avail.x / v->vd_bins, (avail.y - 40) / v->vd_rows));
      const ImVec2 p = ImGui::GetCursorScreenPos();
      const ImVec2 size(v->vd_bins * scale, v->vd_rows * scale);
      ImGui::Dummy(size);  // ImGui::Image's place, the picture and its lines from the canvas
      ImDrawList* target = ImGui::GetWindowDrawList();
      CanvasKey key;
      key.Add(tex).Add(v).Add(v->index).Add(v->time_s).Add(target->Flags);
      ui.canvases->Draw("vdisparity", key, p, size, ui.background, target, [&](ImDrawList& list) {
        ImDrawList* draw = &list;
        draw->AddImage(tex, p, ImVec2(p.x + size.x, p.y + size.y));
        // no anti-aliased fringes on the lines: llvmpipe pays per thin triangle
        draw->Flags &= ~ImDrawListFlags_AntiAliasedLines;
        draw->PushClipRect(p, ImVec2(p.x + size.x, p.y + size.y), true);
        auto line = [&](const Segment& g, ImU32 colour, float thickness) {
          draw->AddLine(ImVec2(p.x + g.x0 * scale, p.y + g.y0 * scale),
                        ImVec2(p.x + g.x1 * scale, p.y + g.y1 * scale), colour, thickness);
        };
        for (const Segment& g : v->hough_lines) line(g, IM_COL32(130, 130, 130, 150), 1);
        line(v->window_min, IM_COL32(255, 140, 0, 255), 1);
        line(v->window_max, IM_COL32(255, 140, 0, 255), 1);
        for (const Segment& g : v->accepted_lines) line(g, IM_COL32(0, 200, 255, 255), 1.5f);
        if (v->chosen_line) line(*v->chosen_line, IM_COL32(0, 230, 0, 255), 3);
        draw->PopClipRect();
      });
      ImGui::Text("%zu Hough lines, %zu accepted, %s", v->hough_lines.size(),
                  v->accepted_lines.size(), v->chosen_line ? "floor line chosen" : "no floor line");
      ImGui::Text("tilt %.1f deg  %s", v->tilt_deg, v->verdict.c_str());
    } else {
      ImGui::TextUnformatted("no v-disparity (ransac, or no frame yet)");
    }
  }
  EndPanel("v-disparity", ui);
}

}  // namespace vwc::sim::window
