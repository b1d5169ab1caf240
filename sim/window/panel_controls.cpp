// Panel 7 (with 8 and 9): play, pause, step, speed and restart; the scene picker; method, window
// mode and timing profile; the sensor's noise and seed; every pipeline and sensor field with its
// default and a reset; walk mode and recording; the radar's sound and the vibration.
#include <algorithm>
#include <cstdio>
#include <cstring>

#include "sim/window/panels.h"

namespace vwc::sim::window {

namespace {

// A combo over fixed names; returns the chosen one when it changed.
bool Combo(const char* label, const std::string& current, const std::vector<std::string>& names,
           std::string& chosen) {
  bool changed = false;
  if (ImGui::BeginCombo(label, current.empty() ? "(camera's own)" : current.c_str())) {
    for (const std::string& n : names)
      if (ImGui::Selectable(n.empty() ? "(camera's own)" : n.c_str(), n == current)) {
        chosen = n;
        changed = true;
      }
    ImGui::EndCombo();
  }
  return changed;
}

void TextField(const char* label, std::string& text) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, "%s", text.c_str());
  if (ImGui::InputText(label, buffer, sizeof buffer)) text = buffer;
}

// Play, pause, step, restart and speed, and the device's clock.
void DrawClock(const EngineStatus& st, Host& host) {
  if (ImGui::Button(st.playing ? "pause (space)" : "play (space)")) host.SetPlaying(!st.playing);
  ImGui::SameLine();
  if (ImGui::Button("step (.)")) host.StepFrame();
  ImGui::SameLine();
  if (ImGui::Button("restart")) host.Restart();
  bool fast = st.speed <= 0;
  if (ImGui::Checkbox("as fast as possible", &fast)) host.SetSpeed(fast ? 0 : 1);
  if (!fast) {
    float speed = static_cast<float>(st.speed);
    if (ImGui::SliderFloat("speed", &speed, 0.1f, 10.0f, "%.2fx", ImGuiSliderFlags_Logarithmic))
      host.SetSpeed(speed);
  }
  ImGui::Text("t %.1f s, %lld frames, device %.1fx real time", st.frames * 0.2,
              static_cast<long long>(st.frames), st.realtime_factor);
}

// The scene: the library, a file, or one dropped on the window.
void DrawSceneSection(const Snapshot& s, UiState& ui, Host& host) {
  if (!ImGui::CollapsingHeader("Scene", ImGuiTreeNodeFlags_DefaultOpen)) return;
  static std::vector<std::string> library;  // listed once per process
  if (library.empty()) library = host.LibraryScenes();
  std::string chosen;
  if (Combo("library", s.scene ? s.scene->name : "", library, chosen)) host.OpenScene(chosen);
  TextField("file", ui.scene_path);
  ImGui::SameLine();
  if (ImGui::Button("open")) host.OpenScene(ui.scene_path);
  ImGui::TextDisabled("or drop a scene file on the window; edits reload");
}

// The device: method, window mode, timing profile, the sensor's effects and seed.
void DrawDeviceSection(const EngineStatus& st, Host& host) {
  if (!ImGui::CollapsingHeader("Device", ImGuiTreeNodeFlags_DefaultOpen)) return;
  std::string chosen;
  if (Combo("method", st.method, st.methods, chosen)) host.SetMethod(chosen);
  if (Combo("window", st.window_mode, {"", "thesis", "geometric"}, chosen))
    host.SetWindowMode(chosen);
  if (Combo("timing", st.timing, {"phab2pro", "desktop", "zero"}, chosen)) host.SetTiming(chosen);
  bool noise = st.noise;
  if (ImGui::Checkbox("sensor effects (noise, dropout, flying pixels)", &noise))
    host.SetNoise(noise);
  int seed = static_cast<int>(st.seed);
  if (ImGui::InputInt("seed", &seed) && seed >= 0) host.SetSeed(static_cast<std::uint64_t>(seed));
}

// Walk mode and recording.
void DrawWalkSection(const EngineStatus& st, UiState& ui, Host& host) {
  if (!ImGui::CollapsingHeader("Walk", ImGuiTreeNodeFlags_DefaultOpen)) return;
  if (!st.no_walk.empty()) ImGui::TextDisabled("%s", st.no_walk.c_str());
  ImGui::BeginDisabled(!st.no_walk.empty());
  bool walking = st.walking;
  if (ImGui::Checkbox("walk mode (tab): W/S walk, A/D turn, Up/Down tilt, Q/E roll", &walking))
    host.SetWalking(walking);
  float height = static_cast<float>(st.walk_height_m);
  if (ImGui::SliderFloat("holding height m", &height, 0.3f, 2.5f, "%.2f") && st.walking)
    host.SetWalkHeight(height);
  TextField("record to", ui.record_path);
  if (ImGui::Button("record walk (F2)")) {
    const std::string error = host.RecordWalk(ui.record_path);
    ui.notice = error.empty() ? "walk recorded: " + ui.record_path : error;
  }
  ImGui::EndDisabled();
}

// Hearing and feeling: the radar's sound, the buzz and the vibrator.
void DrawHearingSection(const Snapshot& s, Host& host) {
  const EngineStatus& st = s.status;
  if (!ImGui::CollapsingHeader("Hearing and feeling", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::TextWrapped("%s", st.audio.c_str());
  bool muted = st.muted;
  if (ImGui::Checkbox("mute (M)", &muted)) host.SetAudio(muted, st.volume);
  ImGui::SameLine();
  float volume = static_cast<float>(st.volume);
  ImGui::SetNextItemWidth(100);
  if (ImGui::SliderFloat("volume", &volume, 0, 2, "%.2f")) host.SetAudio(st.muted, volume);
  bool buzz = st.buzz;
  if (ImGui::Checkbox("buzz while vibrating (B)", &buzz)) host.SetBuzz(buzz);
  const FrameView* v = s.Latest();
  const bool on = v != nullptr && v->vibration;
  ImGui::PushStyleColor(ImGuiCol_Button,
                        on ? IM_COL32(230, 150, 0, 255) : IM_COL32(60, 60, 60, 255));
  ImGui::Button(on ? "VIBRATING: obstacle within 1 m ahead" : "vibrator off", ImVec2(-1, 0));
  ImGui::PopStyleColor();
}

// Every parameter, its default, a reset.
void DrawParamsSection(const Snapshot& s, UiState& ui, Host& host) {
  if (!ImGui::CollapsingHeader("Pipeline and sensor parameters")) return;
  if (ImGui::Button("reset all to defaults")) {
    host.ResetParams();
    ui.params_notice.clear();
  }
  for (const ParamValue& p : s.params) {
    ImGui::PushID(p.name.c_str());
    double value = p.value;
    const bool changed = p.value != p.default_value;
    if (changed) ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 200, 80, 255));
    ImGui::SetNextItemWidth(110);
    if (p.integer ? ImGui::InputDouble(p.name.c_str(), &value, 1, 10, "%.0f",
                                       ImGuiInputTextFlags_EnterReturnsTrue)
                  : ImGui::InputDouble(p.name.c_str(), &value, 0, 0, "%.5g",
                                       ImGuiInputTextFlags_EnterReturnsTrue))
      host.SetParam(p.name, value);
    if (changed) ImGui::PopStyleColor();
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("%s\ndefault %.6g, range %.6g..%.6g", p.comment.c_str(), p.default_value,
                        p.min, p.max);
    if (changed) {
      ImGui::SameLine();
      if (ImGui::SmallButton("reset")) host.SetParam(p.name, p.default_value);
    }
    ImGui::PopID();
  }
}

// The last error, the parameters' notice, the last action's notice.
void DrawMessages(const EngineStatus& st, const UiState& ui) {
  if (!st.message.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", st.message.c_str());
  if (!ui.params_notice.empty())
    ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", ui.params_notice.c_str());
  if (!ui.notice.empty()) ImGui::TextWrapped("%s", ui.notice.c_str());
  ImGui::TextDisabled("F1: help");
}

}  // namespace

void DrawControlsPanel(const Snapshot& s, UiState& ui, Host& host) {
  if (BeginPanel("Controls", ui)) {
    DrawClock(s.status, host);
    DrawSceneSection(s, ui, host);
    DrawDeviceSection(s.status, host);
    DrawWalkSection(s.status, ui, host);
    DrawHearingSection(s, host);
    DrawParamsSection(s, ui, host);
    DrawMessages(s.status, ui);
  }
  EndPanel("Controls", ui);
}

}  // namespace vwc::sim::window
