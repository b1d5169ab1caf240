// The window of `vwc sim` (module vwc_window): GLFW, OpenGL 3.3 core and Dear ImGui 1.86, after
// ImGui's example_glfw_opengl3 and MuJoCo's simulate (play, pause, step and speed on screen, a
// help overlay, drag and drop). Headless (--screenshot, --state, --bench) it steps the device a
// frame per UI step in simulated time, applies the script, and writes what it drew.
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <imgui_internal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "sim/engine/script.h"
#include "sim/window/gl_functions.h"
#include "sim/window/panels.h"

#include <GLFW/glfw3.h>

namespace vwc::sim::window {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr double kPeriodS = 0.2;       // a device frame (5 FPS, §3.1) per headless UI step
constexpr double kWalkSpeedMS = 1.0;   // W/S: a walking pace
constexpr double kTurnRateDegS = 45;   // A/D
constexpr double kTiltRateDegS = 20;   // Up/Down
constexpr double kRollRateDegS = 20;   // Q/E
constexpr float kDragDegPerPx = 0.3f;  // the world view's orbit per pixel dragged
constexpr float kZoomPerStep = 0.9f;   // and its zoom per wheel step

// --- the keys, the script ---------------------------------------------------------------------

WalkInput WalkOf(const std::set<std::string>& keys) {
  auto held = [&keys](const char* k) { return keys.count(k) ? 1.0 : 0.0; };
  WalkInput w;
  w.forward_m_s = kWalkSpeedMS * (held("W") - held("S"));
  w.turn_deg_s = kTurnRateDegS * (held("A") - held("D"));
  w.tilt_deg_s = kTiltRateDegS * (held("DOWN") - held("UP"));
  w.roll_deg_s = kRollRateDegS * (held("E") - held("Q"));
  return w;
}

void Orbit(UiState& ui, float dx_px, float dy_px) {
  ui.orbit_yaw_deg -= dx_px * kDragDegPerPx;
  ui.orbit_pitch_deg = std::clamp(ui.orbit_pitch_deg + dy_px * kDragDegPerPx, 5.0f, 89.0f);
}

// One script event: keys into the held set, everything else to the host or the UI state. Its
// numbers were checked when the script was read (ParseScript). Returns "" or why it failed.
std::string Apply(const ScriptEvent& e, UiState& ui, Host& host) {
  const std::vector<std::string>& a = e.args;
  const std::string& c = e.command;
  auto number = [](const std::string& text) { return std::strtod(text.c_str(), nullptr); };
  if (c == "key") {
    if (a[1] == "down")
      ui.keys_held.insert(a[0]);
    else
      ui.keys_held.erase(a[0]);
  } else if (c == "walk") {
    host.SetWalking(a[0] == "on");
  } else if (c == "height") {
    host.SetWalkHeight(number(a[0]));
  } else if (c == "set") {
    if (!host.SetParam(a[0], number(a[1]))) return "unknown field " + a[0];
  } else if (c == "method") {
    host.SetMethod(a[0]);
  } else if (c == "window") {
    host.SetWindowMode(a[0]);
  } else if (c == "timing") {
    host.SetTiming(a[0]);
  } else if (c == "seed") {
    host.SetSeed(std::strtoull(a[0].c_str(), nullptr, 10));
  } else if (c == "noise") {
    host.SetNoise(a[0] == "on");
  } else if (c == "play") {
    host.SetPlaying(true);
  } else if (c == "pause") {
    host.SetPlaying(false);
  } else if (c == "step") {
    host.StepFrame();
  } else if (c == "speed") {
    host.SetSpeed(number(a[0]));
  } else if (c == "restart") {
    host.Restart();
  } else if (c == "view") {
    for (int m = 0; m < kDeviceViewModes; ++m)
      if (a[0] == kDeviceViewModeNames[m]) ui.view_mode = static_cast<DeviceViewMode>(m);
  } else if (c == "mouse") {
    if (a[0] == "drag")
      Orbit(ui, static_cast<float>(number(a[1])), static_cast<float>(number(a[2])));
    else
      ui.distance_m *= std::pow(kZoomPerStep, static_cast<float>(number(a[1])));
  } else if (c == "follow") {
    ui.follow = a[0] == "on";
  } else if (c == "record") {
    const std::string error = host.RecordWalk(a[0]);
    ui.notice = error.empty() ? "walk recorded: " + a[0] : error;
    return error;
  } else if (c == "open") {
    host.OpenScene(a[0]);
  } else if (c == "help") {
    ui.show_help = a[0] == "on";
  } else if (c == "mute") {
    const auto s = host.Latest();
    host.SetAudio(a[0] == "on", s->status.volume);
  } else if (c == "buzz") {
    host.SetBuzz(a[0] == "on");
  } else if (c == "reset") {
    host.ResetParams();
  }
  return "";
}

// The event applied; a failure is shown on screen, and ends a headless run with
// "SCRIPT:LINE: COMMAND: why" in `error` (false).
bool ApplyScripted(const ScriptEvent& e, const WindowOptions& o, UiState& ui, Host& host,
                   std::string& error) {
  const std::string why = Apply(e, ui, host);
  if (why.empty()) return true;
  ui.notice = "script line " + std::to_string(e.line) + ": " + why;
  if (!o.headless) return true;
  error = o.script_name + ":" + std::to_string(e.line) + ": " + e.command + ": " + why;
  return false;
}

// --- the keyboard of the interactive window ---------------------------------------------------

void ReadKeyboard(GLFWwindow* window, UiState& ui, Host& host, const Snapshot& s) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  // held: the walk
  static const std::pair<const char*, int> kKeys[] = {
      {"W", GLFW_KEY_W},   {"S", GLFW_KEY_S},       {"A", GLFW_KEY_A}, {"D", GLFW_KEY_D},
      {"UP", GLFW_KEY_UP}, {"DOWN", GLFW_KEY_DOWN}, {"Q", GLFW_KEY_Q}, {"E", GLFW_KEY_E}};
  for (const auto& [name, key] : kKeys)
    if (glfwGetKey(window, key) == GLFW_PRESS)
      ui.keys_held.insert(name);
    else
      ui.keys_held.erase(name);
  // pressed: the shortcuts (the help overlay lists them)
  if (ImGui::IsKeyPressed(GLFW_KEY_F1, false)) ui.show_help = !ui.show_help;
  if (ImGui::IsKeyPressed(GLFW_KEY_SPACE, false)) host.SetPlaying(!s.status.playing);
  if (ImGui::IsKeyPressed(GLFW_KEY_PERIOD, true)) host.StepFrame();
  if (ImGui::IsKeyPressed(GLFW_KEY_BACKSPACE, false)) host.Restart();
  if (ImGui::IsKeyPressed(GLFW_KEY_TAB, false)) host.SetWalking(!s.status.walking);
  if (ImGui::IsKeyPressed(GLFW_KEY_EQUAL, true) || ImGui::IsKeyPressed(GLFW_KEY_KP_ADD, true))
    host.SetSpeed(std::min(10.0, (s.status.speed > 0 ? s.status.speed : 1) * 2));
  if (ImGui::IsKeyPressed(GLFW_KEY_MINUS, true) || ImGui::IsKeyPressed(GLFW_KEY_KP_SUBTRACT, true))
    host.SetSpeed(std::max(0.1, (s.status.speed > 0 ? s.status.speed : 1) / 2));
  if (ImGui::IsKeyPressed(GLFW_KEY_PAGE_UP, true))
    host.SetWalkHeight(s.status.walk_height_m + 0.05);
  if (ImGui::IsKeyPressed(GLFW_KEY_PAGE_DOWN, true))
    host.SetWalkHeight(s.status.walk_height_m - 0.05);
  if (ImGui::IsKeyPressed(GLFW_KEY_V, false))
    ui.view_mode =
        static_cast<DeviceViewMode>((static_cast<int>(ui.view_mode) + 1) % kDeviceViewModes);
  if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) ui.follow = !ui.follow;
  if (ImGui::IsKeyPressed(GLFW_KEY_M, false)) host.SetAudio(!s.status.muted, s.status.volume);
  if (ImGui::IsKeyPressed(GLFW_KEY_B, false)) host.SetBuzz(!s.status.buzz);
  if (ImGui::IsKeyPressed(GLFW_KEY_F2, false)) {
    const std::string error = host.RecordWalk(ui.record_path);
    ui.notice = error.empty() ? "walk recorded: " + ui.record_path : error;
  }
  if (ImGui::IsKeyPressed(GLFW_KEY_F12, false)) ui.screenshot_requested = true;
}

// --- settings kept between interactive runs (in ImGui's ini file, beside the layout) -----------

// The settings as "key=value" lines: read from the ini file, written from the latest state.
struct Settings {
  std::map<std::string, std::string> read;     // what the file had
  std::map<std::string, std::string> current;  // what to write
};

void InstallSettingsHandler(Settings& settings) {
  ImGuiSettingsHandler h;
  h.TypeName = "VwcSim";
  h.TypeHash = ImHashStr("VwcSim");
  h.ReadOpenFn = [](ImGuiContext*, ImGuiSettingsHandler* handler, const char*) -> void* {
    return handler->UserData;
  };
  h.ReadLineFn = [](ImGuiContext*, ImGuiSettingsHandler*, void* entry, const char* line) {
    const std::string text = line;
    const std::size_t eq = text.find('=');
    if (eq != std::string::npos)
      static_cast<Settings*>(entry)->read[text.substr(0, eq)] = text.substr(eq + 1);
  };
  h.WriteAllFn = [](ImGuiContext*, ImGuiSettingsHandler* handler, ImGuiTextBuffer* out) {
    out->appendf("[%s][Settings]\n", handler->TypeName);
    for (const auto& [key, value] : static_cast<Settings*>(handler->UserData)->current)
      out->appendf("%s=%s\n", key.c_str(), value.c_str());
    out->append("\n");
  };
  h.UserData = &settings;
  ImGui::GetCurrentContext()->SettingsHandlers.push_back(h);
}

// What to keep of the device's controls and the view.
std::map<std::string, std::string> SettingsOf(const Snapshot& s, const UiState& ui) {
  const EngineStatus& st = s.status;
  return {{"method", st.method},
          {"window", st.window_mode},
          {"timing", st.timing},
          {"seed", std::to_string(st.seed)},
          {"noise", st.noise ? "1" : "0"},
          {"muted", st.muted ? "1" : "0"},
          {"volume", std::to_string(st.volume)},
          {"buzz", st.buzz ? "1" : "0"},
          {"speed", std::to_string(st.speed)},
          {"view", kDeviceViewModeNames[static_cast<int>(ui.view_mode)]},
          {"follow", ui.follow ? "1" : "0"}};
}

void ApplySettings(const std::map<std::string, std::string>& r, UiState& ui, Host& host) {
  auto get = [&r](const char* key) {
    const auto it = r.find(key);
    return it == r.end() ? std::optional<std::string>{} : it->second;
  };
  try {
    if (auto v = get("method")) host.SetMethod(*v);
    if (auto v = get("window")) host.SetWindowMode(*v == "thesis" || *v == "geometric" ? *v : "");
    if (auto v = get("timing")) host.SetTiming(*v);
    if (auto v = get("seed")) host.SetSeed(std::stoull(*v));
    if (auto v = get("noise")) host.SetNoise(*v == "1");
    if (auto v = get("speed")) host.SetSpeed(std::stod(*v));
    if (get("muted") && get("volume"))
      host.SetAudio(*get("muted") == "1", std::stod(*get("volume")));
    if (auto v = get("view"))
      for (int m = 0; m < kDeviceViewModes; ++m)
        if (*v == kDeviceViewModeNames[m]) ui.view_mode = static_cast<DeviceViewMode>(m);
    if (auto v = get("follow")) ui.follow = *v == "1";
    if (auto v = get("buzz")) host.SetBuzz(*v == "1");
  } catch (const std::exception&) {
    ui.notice = "the settings in the layout file are damaged: defaults used";
  }
}

// --- the edited parameters, kept between runs (sim_params.ini beside the layout) ---------------

// "name=value" lines, '#' comments; a damaged file (a line without '=', a value that is no
// number) throws std::runtime_error "FILE:LINE: what is wrong".
std::vector<std::pair<std::string, double>> ParseKeptParams(const std::string& text,
                                                            const std::string& file) {
  std::vector<std::pair<std::string, double>> kept;
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t eq = line.find('=');
    const std::string value = eq == std::string::npos ? "" : line.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (eq == std::string::npos || eq == 0 || value.empty() || *end != '\0' || !std::isfinite(v))
      throw std::runtime_error(file + ":" + std::to_string(n) + ": expected NAME=NUMBER");
    kept.emplace_back(line.substr(0, eq), v);
  }
  return kept;
}

// Reads the kept values and sets them; a damaged file or an unknown name: one line on screen
// and every parameter at its default. Returns what was read (to keep the names this run lacks).
std::vector<std::pair<std::string, double>> LoadKeptParams(const std::string& path, UiState& ui,
                                                           Host& host) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};  // none kept yet
  std::ostringstream text;
  text << in.rdbuf();
  try {
    const std::vector<std::pair<std::string, double>> kept = ParseKeptParams(text.str(), path);
    for (const auto& [name, value] : kept)
      if (!host.SetParam(name, value)) throw std::runtime_error(path + ": unknown field " + name);
    return kept;
  } catch (const std::exception& e) {
    host.ResetParams();
    ui.params_notice = std::string(e.what()) + "; the parameters are at their defaults";
    return {};
  }
}

// The values that differ from their defaults, and those read that this run does not list (the
// sensor's while a frames folder plays).
std::string KeptParamsText(const Snapshot& s,
                           const std::vector<std::pair<std::string, double>>& read) {
  std::string text = "# vwc sim: the edited parameters, NAME=VALUE (reset all in Controls)\n";
  char value[32];
  auto add = [&](const std::string& name, double v) {
    std::snprintf(value, sizeof value, "%.17g", v);
    text += name + "=" + value + "\n";
  };
  for (const ParamValue& p : s.params)
    if (p.value != p.default_value) add(p.name, p.value);
  for (const auto& kept : read)
    if (std::none_of(s.params.begin(), s.params.end(),
                     [&kept](const ParamValue& p) { return p.name == kept.first; }))
      add(kept.first, kept.second);
  return text;
}

// --- one UI frame -------------------------------------------------------------------------------

// `only`: a panel's name to draw that panel alone (VWC_SIM_ONLY_PANEL, for timing one panel),
// empty for all.
void DrawFrame(const Snapshot& s, UiState& ui, Host& host, const std::string& only) {
  auto want = [&only](const char* name) { return only.empty() || only == name; };
  if (want("World")) DrawWorldPanel(s, ui);
  if (want("Device view")) DrawDeviceViewPanel(s, ui);
  if (want("v-disparity")) DrawVDisparityPanel(s, ui);
  if (want("Polar histogram")) DrawPolarPanel(s, ui);
  if (want("Map")) DrawMapPanel(s, ui);
  if (want("Timeline")) DrawTimelinePanel(s, ui);
  if (want("Controls")) DrawControlsPanel(s, ui, host);
  if (ui.show_help) DrawHelpOverlay(ui);
}

// What one draw list asks of the rasteriser: triangles and the pixels they cover (overdraw
// counted), summed over the bench's frames.
struct DrawListCost {
  double triangles = 0, covered_px = 0, commands = 0;
};

void AddDrawCosts(const ImDrawData& d, std::map<std::string, DrawListCost>& costs) {
  for (int n = 0; n < d.CmdListsCount; ++n) {
    const ImDrawList& l = *d.CmdLists[n];
    DrawListCost& c = costs[l._OwnerName != nullptr ? l._OwnerName : "?"];
    c.commands += l.CmdBuffer.Size;
    for (int i = 0; i + 2 < l.IdxBuffer.Size; i += 3) {
      const ImVec2 a = l.VtxBuffer[l.IdxBuffer[i]].pos, b = l.VtxBuffer[l.IdxBuffer[i + 1]].pos,
                   e = l.VtxBuffer[l.IdxBuffer[i + 2]].pos;
      c.triangles += 1;
      c.covered_px += std::abs((b.x - a.x) * (e.y - a.y) - (e.x - a.x) * (b.y - a.y)) / 2;
    }
  }
}

// The back buffer as RGB, top row first.
std::vector<std::uint8_t> ReadBack(const GlFunctions& gl, int w, int h) {
  std::vector<std::uint8_t> bottom_up(static_cast<std::size_t>(w) * h * 3);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadBuffer(GL_BACK);
  gl.ReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, bottom_up.data());
  std::vector<std::uint8_t> rgb(bottom_up.size());
  const std::size_t row = static_cast<std::size_t>(w) * 3;
  for (int y = 0; y < h; ++y)
    std::copy_n(bottom_up.begin() + (h - 1 - y) * row, row, rgb.begin() + y * row);
  return rgb;
}

// What the window showed, for the tests: panel rectangles, the pose, the path, every frame's
// labels.
std::string StateJson(const Snapshot& s, const UiState& ui) {
  using nlohmann::json;
  json j;
  j["frames"] = s.status.frames;
  j["message"] = s.status.message;
  j["notice"] = ui.notice;
  j["params_notice"] = ui.params_notice;
  j["walking"] = s.status.walking;
  j["no_walk"] = s.status.no_walk;
  for (const ParamValue& p : s.params) j["params"][p.name] = p.value;
  j["view_mode"] = kDeviceViewModeNames[static_cast<int>(ui.view_mode)];
  for (const auto& [name, r] : ui.panel_rects) j["panels"][name] = {r[0], r[1], r[2], r[3]};
  j["device_image"] = {ui.device_image_rect[0], ui.device_image_rect[1], ui.device_image_rect[2],
                       ui.device_image_rect[3]};
  if (const FrameView* v = s.Latest()) {
    j["pose"] = {{"x_m", v->position_m.x()}, {"y_m", v->position_m.y()}, {"z_m", v->position_m.z()},
                 {"yaw_deg", v->yaw_deg},    {"tilt_deg", v->tilt_deg},  {"roll_deg", v->roll_deg}};
    j["heading_deg"] = v->heading_deg;
    j["cph_m"] = json::array();
    for (double d : v->cph_m) j["cph_m"].push_back(std::isfinite(d) ? json(d) : json(nullptr));
    j["true_m"] = json::array();
    for (double d : v->true_m) j["true_m"].push_back(std::isfinite(d) ? json(d) : json(nullptr));
  }
  for (int k = 0; k < 2; ++k) {
    const PolarPlotGeometry& p = ui.polar[k];
    j["polar"].push_back({{"centre_x", p.centre_x},
                          {"centre_y", p.centre_y},
                          {"radius_px", p.radius_px},
                          {"max_m", p.max_m}});
  }
  j["path_m"] = json::array();
  for (const Eigen::Vector2f& p : s.path_m) j["path_m"].push_back({p.x(), p.y()});
  j["timeline"] = json::array();
  for (const TimelineSample& t : s.timeline)
    j["timeline"].push_back({{"time_s", t.time_s},
                             {"floor_points", t.floor_points},
                             {"obstacle_points", t.obstacle_points},
                             {"floor_iou", t.floor_iou},
                             {"frame_hash", t.frame_hash},
                             {"vibration", t.vibration}});
  return j.dump(1);
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  return v[k];
}

struct Window {
  GLFWwindow* window = nullptr;
  ~Window() {
    if (window != nullptr) glfwDestroyWindow(window);
    glfwTerminate();
  }
};

std::string GlfwError() {
  const char* text = nullptr;
  glfwGetError(&text);
  return text != nullptr ? text : "unknown error";
}

// Dropped files: the first one opens as the scene.
std::string g_dropped;
void OnDrop(GLFWwindow*, int count, const char** paths) {
  if (count > 0) g_dropped = paths[0];
}

// Input events so far: the interactive window draws only when something changed (llvmpipe
// spends ~100 ms on a full 1600 x 900 frame on a loaded 2-core machine). ImGui's backend chains
// to these callbacks.
long g_input_events = 0;
void CountInput() { ++g_input_events; }
void InstallInputCounters(GLFWwindow* window) {
  glfwSetCursorPosCallback(window, [](GLFWwindow*, double, double) { CountInput(); });
  glfwSetMouseButtonCallback(window, [](GLFWwindow*, int, int, int) { CountInput(); });
  glfwSetScrollCallback(window, [](GLFWwindow*, double, double) { CountInput(); });
  glfwSetKeyCallback(window, [](GLFWwindow*, int, int, int, int) { CountInput(); });
  glfwSetCharCallback(window, [](GLFWwindow*, unsigned) { CountInput(); });
  glfwSetWindowFocusCallback(window, [](GLFWwindow*, int) { CountInput(); });
  glfwSetWindowSizeCallback(window, [](GLFWwindow*, int, int) { CountInput(); });
  glfwSetWindowRefreshCallback(window, [](GLFWwindow*) { CountInput(); });
}

// Which radar burst of the shown frame sounds at the UI time (-1: none): the polar plot's
// animation changes when this does.
int SoundingBurst(const Snapshot& s, const UiState& ui) {
  const FrameView* v = ShownFrame(s, ui);
  if (v == nullptr) return -1;
  const double phase_s = std::fmod(ui.ui_time_s, 0.2);
  for (std::size_t k = 0; k < v->bursts.size(); ++k) {
    const double t = v->bursts[k].start_s - v->time_s;
    if (phase_s >= t && phase_s < t + std::max(v->bursts[k].duration_s, 0.06))
      return static_cast<int>(k);
  }
  return -1;
}

int RunWindow(const WindowOptions& o, Host& host, std::string& error) {
  const std::vector<ScriptEvent>& script = o.script;
  // 1. the window and its OpenGL 3.3 core context
  Window w;
  if (!glfwInit()) {
    error = "no display: GLFW cannot start (" + GlfwError() +
            "); run under xvfb-run -a -s \"-screen 0 1600x900x24\" when headless";
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_RESIZABLE, o.headless ? GLFW_FALSE : GLFW_TRUE);
  w.window = glfwCreateWindow(o.width_px, o.height_px, "vwc sim", nullptr, nullptr);
  if (w.window == nullptr) {
    error = "no OpenGL 3.3 core window: " + GlfwError();
    return 1;
  }
  glfwMakeContextCurrent(w.window);
  glfwSwapInterval(o.headless ? 0 : 1);
  glfwSetDropCallback(w.window, OnDrop);
  const bool interactive = !o.headless;
  if (interactive) InstallInputCounters(w.window);
  GlFunctions gl;
  if (!LoadGlFunctions(gl)) {
    error = "the OpenGL context lacks a basic function";
    return 1;
  }
  // 2. Dear ImGui on it; the layout persists between interactive runs, never in headless ones
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  std::string ini = o.ini_path;
  if (o.headless || ini.empty()) {
    io.IniFilename = nullptr;
  } else {
    std::error_code ec;
    fs::create_directories(fs::path(ini).parent_path(), ec);
    io.IniFilename = ini.c_str();
  }
  Settings settings;
  if (io.IniFilename != nullptr) InstallSettingsHandler(settings);
  bool settings_applied = false;
  ImGui::StyleColorsDark();
  UiState ui;
  // the edited parameters of the last run
  std::vector<std::pair<std::string, double>> kept;
  if (!o.params_path.empty()) kept = LoadKeptParams(o.params_path, ui, host);
  ImGui_ImplGlfw_InitForOpenGL(w.window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  Textures textures(gl);
  ui.headless = o.headless;
  ui.textures = &textures;
  // the canvases' repaintings spread over UI frames (one per frame; VWC_SIM_PAINTS_PER_FRAME=0:
  // all at once, as before), never in a headless screenshot, whose frames must be complete
  const char* paints_env = std::getenv("VWC_SIM_PAINTS_PER_FRAME");
  const int paints_per_frame = o.headless && !o.bench  ? 0
                               : paints_env != nullptr ? std::atoi(paints_env)
                                                       : 1;
  CanvasCache canvases(gl, paints_per_frame);
  ui.canvases = &canvases;
  ui.background = ImGui::GetColorU32(ImGuiCol_WindowBg, 1.0f) | IM_COL32_A_MASK;
  // 3. the loop: headless, one device frame per UI step; else the device runs on its own
  const int steps =
      o.headless && !o.bench ? std::max(1, static_cast<int>(std::lround(o.seconds / kPeriodS))) : 0;
  const int settle = 2;  // UI frames after the last step, so that every window has its size
  std::size_t next_event = 0;
  std::vector<double> frame_ms;
  std::vector<double> ui_cpu_ms;  // of each frame: ImGui's and the panels' CPU part
  // diagnostics of the bench: one panel alone, the rasteriser's work per draw list
  const char* only_env = std::getenv("VWC_SIM_ONLY_PANEL");
  const std::string only_panel = only_env != nullptr ? only_env : "";
  const bool draw_stats = o.bench && std::getenv("VWC_SIM_DRAW_STATS") != nullptr;
  std::map<std::string, DrawListCost> draw_costs;
  const Clock::time_point start = Clock::now();
  std::optional<fs::file_time_type> scene_mtime;
  std::string watched;
  // what the last drawn frame showed: draw again only when one of these changes
  std::shared_ptr<const Snapshot> drawn;
  long drawn_events = -1;
  int drawn_burst = -1;
  int settling = 0;  // ImGui needs a few frames after an input to settle hover states
  int ui_frame = 0;
  for (;; ++ui_frame) {
    const Clock::time_point frame_start = Clock::now();
    if (glfwWindowShouldClose(w.window)) break;
    const double wall_s = std::chrono::duration<double>(frame_start - start).count();
    if (o.bench && wall_s >= o.seconds) break;
    if (steps > 0 && ui_frame >= steps + settle) break;
    // the script's events due by now (simulated time headless, the wall clock otherwise)
    const double now_s = steps > 0 ? ui_frame * kPeriodS : wall_s;
    while (next_event < script.size() && script[next_event].time_s <= now_s + 1e-9)
      if (!ApplyScripted(script[next_event++], o, ui, host, error)) return 1;
    if (interactive)
      glfwWaitEventsTimeout(1.0 / 60);  // up to 60 UI frames/s, at once on input
    else
      glfwPollEvents();
    if (!g_dropped.empty()) host.OpenScene(g_dropped), g_dropped.clear();
    // headless: one device frame per step, done before the UI draws it
    std::shared_ptr<const Snapshot> s = host.Latest();
    if (o.headless) host.SetWalkInput(WalkOf(ui.keys_held));
    if (steps > 0 && ui_frame < steps) {
      host.AdvanceFrames(1);
      s = host.Latest();
    }
    // reload the scene file when it changes on disk (about once a second)
    if (!o.headless && s->scene && !s->scene->source_file.empty() && ui_frame % 60 == 0) {
      std::error_code ec;
      const auto mtime = fs::last_write_time(s->scene->source_file, ec);
      if (!ec) {
        if (watched == s->scene->source_file && scene_mtime && mtime != *scene_mtime)
          host.OpenScene(s->scene->source_file);
        watched = s->scene->source_file, scene_mtime = mtime;
      }
    }
    // the interactive window draws when the snapshot, the input or the radar's burst changed
    ui.ui_time_s = o.headless ? ui_frame * kPeriodS : wall_s;
    const int burst = SoundingBurst(*s, ui);
    if (s != drawn || g_input_events != drawn_events || burst != drawn_burst) settling = 3;
    if (canvases.Pending()) settling = std::max(settling, 1);  // a canvas still to repaint
    if (interactive && settling == 0 && !ui.screenshot_requested) continue;
    settling = std::max(0, settling - 1);
    drawn = s, drawn_events = g_input_events, drawn_burst = burst;
    // the UI frame
    const Clock::time_point ui_start = Clock::now();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    if (o.headless) io.DeltaTime = 1.0f / 60;  // a fixed clock: the same pictures every run
    ImGui::NewFrame();
    canvases.NewFrame();
    // the keys, as ImGui saw them this frame (a key event always brings a frame)
    if (interactive) ReadKeyboard(w.window, ui, host, *s), host.SetWalkInput(WalkOf(ui.keys_held));
    DrawFrame(*s, ui, host, only_panel);
    ImGui::Render();
    const Clock::time_point ui_end = Clock::now();
    if (draw_stats) AddDrawCosts(*ImGui::GetDrawData(), draw_costs);
    // the settings: the file's once it was read (at the first frame), then kept up to date
    if (io.IniFilename != nullptr) {
      if (!settings_applied) ApplySettings(settings.read, ui, host), settings_applied = true;
      std::map<std::string, std::string> now = SettingsOf(*s, ui);
      if (now != settings.current) settings.current = std::move(now), ImGui::MarkIniSettingsDirty();
    }
    int fb_w = 0, fb_h = 0;
    glfwGetFramebufferSize(w.window, &fb_w, &fb_h);
    gl.Viewport(0, 0, fb_w, fb_h);
    const ImVec4 bg = ImGui::GetStyleColorVec4(ImGuiCol_WindowBg);
    gl.ClearColor(bg.x, bg.y, bg.z, 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    // the screenshot: the last headless frame, or F12
    const bool last = steps > 0 && ui_frame == steps + settle - 1;
    if ((last && !o.screenshot.empty()) || ui.screenshot_requested) {
      const std::string path = ui.screenshot_requested ? "vwc_sim_screenshot.png" : o.screenshot;
      const std::string e = host.WritePng(path, fb_w, fb_h, ReadBack(gl, fb_w, fb_h));
      ui.notice = e.empty() ? "screenshot: " + path : e;
      ui.screenshot_requested = false;
      if (!e.empty() && last) {
        error = e;
        return 1;
      }
    }
    if (last && !o.state_json.empty()) {
      const std::string e = host.WriteText(o.state_json, StateJson(*s, ui));
      if (!e.empty()) {
        error = e;
        return 1;
      }
    }
    glfwSwapBuffers(w.window);
    if (o.bench) gl.Finish();
    if (ui_frame > 0) {  // the first frame builds the font atlas
      frame_ms.push_back(
          std::chrono::duration<double, std::milli>(Clock::now() - frame_start).count());
      ui_cpu_ms.push_back(std::chrono::duration<double, std::milli>(ui_end - ui_start).count());
    }
  }
  // the edited parameters for the next run (once the device has shown its parameters)
  if (const auto s = host.Latest(); !o.params_path.empty() && !s->params.empty()) {
    std::error_code ec;
    fs::create_directories(fs::path(o.params_path).parent_path(), ec);
    const std::string e = host.WriteText(o.params_path, KeptParamsText(*s, kept));
    if (!e.empty()) std::fprintf(stderr, "vwc sim: the parameters were not kept: %s\n", e.c_str());
  }
  if (o.bench) {
    const double median_ms = Percentile(frame_ms, 0.5);
    const std::shared_ptr<const Snapshot> s = host.Latest();
    nlohmann::json j = {
        {"ui_fps_median", median_ms > 0 ? 1000.0 / median_ms : 0.0},
        {"ui_ms_p95", Percentile(frame_ms, 0.95)},
        {"ui_ms_max", frame_ms.empty() ? 0.0 : *std::max_element(frame_ms.begin(), frame_ms.end())},
        {"device_realtime_factor", s->status.realtime_factor},
        {"ui_frames", frame_ms.size()},
        {"ui_cpu_ms_median", Percentile(ui_cpu_ms, 0.5)},
        {"canvas_paints", canvases.paints()},
        {"device_frames", s->status.frames},
        {"size", std::to_string(o.width_px) + "x" + std::to_string(o.height_px)},
        {"gl_renderer", reinterpret_cast<const char*>(gl.GetString(GL_RENDERER))}};
    if (draw_stats) {
      const double frames = std::max<std::size_t>(1, frame_ms.size() + 1);
      for (const auto& [name, c] : draw_costs)
        j["draw_per_frame"][name] = {{"commands", c.commands / frames},
                                     {"triangles", c.triangles / frames},
                                     {"covered_px", c.covered_px / frames}};
    }
    std::printf("%s\n", j.dump().c_str());
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  return 0;
}

}  // namespace

// --- helpers the panels share -------------------------------------------------------------------

Textures::~Textures() {
  for (auto& [name, e] : entries_) gl_.DeleteTextures(1, &e.id);
}

ImTextureID Textures::Get(const std::string& name, long version, int width_px, int height_px,
                          const std::vector<std::uint8_t>& rgb) {
  Entry& e = entries_[name];
  if (e.id == 0) {
    gl_.GenTextures(1, &e.id);
    gl_.BindTexture(GL_TEXTURE_2D, e.id);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  }
  const std::size_t pixels = static_cast<std::size_t>(width_px) * height_px;
  const bool alpha = rgb.size() == pixels * 4;  // RGBA
  if (e.version != version && !rgb.empty() && (rgb.size() == pixels * 3 || alpha)) {
    gl_.BindTexture(GL_TEXTURE_2D, e.id);
    gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    const GLenum format = alpha ? GL_RGBA : GL_RGB;
    gl_.TexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(format), width_px, height_px, 0, format,
                   GL_UNSIGNED_BYTE, rgb.data());
    e.version = version;
  }
  return reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(e.id));
}

const FrameView* ShownFrame(const Snapshot& s, const UiState& ui) {
  if (ui.scrub >= 0 && ui.scrub < static_cast<int>(s.recent.size()))
    return s.recent[ui.scrub].get();
  return s.Latest();
}

const std::vector<PanelLayout>& DefaultLayout() {
  // controls on the left; the world, the device view and the v-disparity map on top; the polar
  // plots, the map and the timeline below
  static const std::vector<PanelLayout> layout = {
      {"Controls", 0.0f, 0.0f, 0.21f, 1.0f},           {"World", 0.21f, 0.0f, 0.37f, 0.52f},
      {"Device view", 0.58f, 0.0f, 0.19f, 0.52f},      {"v-disparity", 0.77f, 0.0f, 0.23f, 0.52f},
      {"Polar histogram", 0.21f, 0.52f, 0.30f, 0.48f}, {"Map", 0.51f, 0.52f, 0.20f, 0.48f},
      {"Timeline", 0.71f, 0.52f, 0.29f, 0.48f},
  };
  return layout;
}

bool BeginPanel(const char* name, UiState& ui) {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  for (const PanelLayout& p : DefaultLayout())
    if (std::string(p.name) == name) {
      const ImGuiCond cond = ui.headless ? ImGuiCond_Always : ImGuiCond_FirstUseEver;
      ImGui::SetNextWindowPos(ImVec2(p.x * display.x, p.y * display.y), cond);
      ImGui::SetNextWindowSize(ImVec2(p.w * display.x, p.h * display.y), cond);
    }
  // no background of its own: the panels tile the window, whose clear colour is ImGui's window
  // background (half the pixels llvmpipe would fill otherwise)
  const bool open =
      ImGui::Begin(name, nullptr, ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoBackground);
  const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
  ui.panel_rects[name] = {pos.x, pos.y, size.x, size.y};
  return open;
}

void EndPanel(const char*, UiState&) { ImGui::End(); }

ImU32 ClassColour(std::uint8_t semantic, float shade, int alpha) {
  // floor grey-blue, walls light grey, furniture brown, clutter orange, stairs purple, ramp
  // teal, person pink, door tan, ceiling white, pole cyan (scenes::SemanticClass order)
  static const int kColours[][3] = {{0, 0, 0},       {90, 100, 115},  {170, 170, 165},
                                    {150, 105, 60},  {215, 140, 40},  {150, 90, 200},
                                    {120, 70, 170},  {60, 160, 150},  {230, 120, 170},
                                    {190, 160, 110}, {235, 235, 235}, {60, 200, 220}};
  const int* c = kColours[semantic < 12 ? semantic : 0];
  auto f = [shade](int v) { return static_cast<int>(std::clamp(v * shade, 0.0f, 255.0f)); };
  return IM_COL32(f(c[0]), f(c[1]), f(c[2]), alpha);
}

extern "C" int vwc_window_run(const WindowOptions* options, Host* host, std::string* error) {
  try {
    return RunWindow(*options, *host, *error);
  } catch (const std::exception& e) {
    *error = e.what();
    return 1;
  }
}

}  // namespace vwc::sim::window
