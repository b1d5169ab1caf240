// F1: every shortcut of the window.
#include "sim/window/panels.h"

namespace vwc::sim::window {

void DrawHelpOverlay(UiState& ui) {
  static const char* const kShortcuts[][2] = {
      {"F1", "this help"},
      {"Space", "play / pause"},
      {".", "one frame (paused)"},
      {"Backspace", "restart the scene"},
      {"+ / -", "speed x2 / x0.5 (0.1x to 10x)"},
      {"Tab", "walk mode on / off"},
      {"W / S", "walk forward / back (1 m/s)"},
      {"A / D", "turn left / right (45 deg/s)"},
      {"Up / Down", "tilt the phone up / down (20 deg/s)"},
      {"Q / E", "roll the phone (20 deg/s)"},
      {"PgUp / PgDn", "holding height +- 5 cm"},
      {"V", "device view: depth, labels, truth, error"},
      {"F", "world view follows the user"},
      {"M", "mute the radar (and the buzz)"},
      {"B", "the vibrator also heard as a buzz"},
      {"F2", "record the walk as a scene file"},
      {"F12", "screenshot (vwc_sim_screenshot.png)"},
      {"mouse", "World: drag orbit, right drag pan, wheel zoom"},
  };
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(display.x / 2, display.y / 2), ImGuiCond_Always,
                          ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowBgAlpha(0.92f);
  if (ImGui::Begin("Help", &ui.show_help,
                   ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse)) {
    if (ImGui::BeginTable("keys", 2)) {
      for (const auto& row : kShortcuts) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(row[0]);
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(row[1]);
      }
      ImGui::EndTable();
    }
  }
  ImGui::End();
}

}  // namespace vwc::sim::window
