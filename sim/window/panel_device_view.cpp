// Panel 2: the 224 x 172 image as the phone displays it (portrait: 172 x 224), as depth, labels
// (floor green, obstacles red, §5.1), ground truth, or the error view (correct floor green, false
// floor magenta, missed floor yellow).
#include <algorithm>

#include "sim/window/panels.h"

namespace vwc::sim::window {

void DrawDeviceViewPanel(const Snapshot& s, UiState& ui) {
  if (BeginPanel("Device view", ui)) {
    for (int m = 0; m < kDeviceViewModes; ++m) {
      if (m > 0) ImGui::SameLine();
      int mode = static_cast<int>(ui.view_mode);
      if (ImGui::RadioButton(kDeviceViewModeNames[m], &mode, m))
        ui.view_mode = static_cast<DeviceViewMode>(m);
    }
    const FrameView* v = ShownFrame(s, ui);
    if (v != nullptr && v->image_width_px > 0) {
      const int mode = static_cast<int>(ui.view_mode);
      const ImTextureID tex =
          ui.textures->Get(std::string("device_") + kDeviceViewModeNames[mode], v->index,
                           v->image_width_px, v->image_height_px, v->images[mode]);
      // the image as large as the panel allows, its aspect kept
      const ImVec2 avail = ImGui::GetContentRegionAvail();
      const float scale = std::max(
          0.1f, std::min((avail.y - 40) / v->image_height_px, avail.x / v->image_width_px));
      const ImVec2 size(v->image_width_px * scale, v->image_height_px * scale);
      const ImVec2 p = ImGui::GetCursorScreenPos();
      ImGui::Dummy(size);  // ImGui::Image's place, its picture copied from the canvas
      CanvasKey key;
      key.Add(tex).Add(v).Add(v->index).Add(v->time_s);
      ui.canvases->Draw(
          "device_view", key, p, size, ui.background, ImGui::GetWindowDrawList(),
          [&](ImDrawList& list) { list.AddImage(tex, p, ImVec2(p.x + size.x, p.y + size.y)); });
      ui.device_image_rect = {p.x, p.y, p.x + size.x, p.y + size.y};
      ImGui::Text("frame %d  t %.1f s  %s", v->index, v->time_s, v->verdict.c_str());
      ImGui::Text("floor %d  obstacle %d  valid %.0f %%", v->floor_points, v->obstacle_points,
                  100 * v->valid_fraction);
    } else {
      ImGui::TextUnformatted("waiting for the first frame");
    }
  }
  EndPanel("Device view", ui);
}

}  // namespace vwc::sim::window
