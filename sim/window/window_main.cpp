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

// The window and its OpenGL 3.3 core context, current on this thread; false with `error` when
// there is no display or no such context.
bool OpenWindow(const WindowOptions& o, Window& w, GlFunctions& gl, std::string& error) {
  if (!glfwInit()) {
    error = "no display: GLFW cannot start (" + GlfwError() +
            "); run under xvfb-run -a -s \"-screen 0 1600x900x24\" when headless";
    return false;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_RESIZABLE, o.headless ? GLFW_FALSE : GLFW_TRUE);
  w.window = glfwCreateWindow(o.width_px, o.height_px, "vwc sim", nullptr, nullptr);
  if (w.window == nullptr) {
    error = "no OpenGL 3.3 core window: " + GlfwError();
    return false;
  }
  glfwMakeContextCurrent(w.window);
  glfwSwapInterval(o.headless ? 0 : 1);
  glfwSetDropCallback(w.window, OnDrop);
  if (!o.headless) InstallInputCounters(w.window);
  if (!LoadGlFunctions(gl)) {
    error = "the OpenGL context lacks a basic function";
    return false;
  }
  return true;
}

// The canvases' repaintings spread over UI frames (one per frame; VWC_SIM_PAINTS_PER_FRAME=0:
// all at once, as before), never in a headless screenshot, whose frames must be complete.
int PaintsPerFrame(const WindowOptions& o) {
  const char* paints_env = std::getenv("VWC_SIM_PAINTS_PER_FRAME");
  if (o.headless && !o.bench) return 0;
  return paints_env != nullptr ? std::atoi(paints_env) : 1;
}

// One run of the window: Dear ImGui on the window's context, then the loop of UI frames
// (headless, one device frame per UI step; else the device runs on its own), then what the run
// leaves: the edited parameters for the next run, the bench's line.
class WindowRun {
 public:
  WindowRun(const WindowOptions& o, Host& host) : o_(o), host_(host) {}
  // The window, Dear ImGui and the state of the last run; false with `error` as OpenWindow.
  bool Open(std::string& error);
  // The UI frames until the window closes or the headless run ends; false with `error` when a
  // script line or the last frame's output fails.
  bool Loop(std::string& error);
  // The edited parameters kept, the bench's JSON line printed, Dear ImGui shut down.
  void Finish();

 private:
  enum class Step { kDraw, kSkip, kStop };
  Step Prepare(int ui_frame, std::string& error, bool& failed);
  void WatchSceneFile(const Snapshot& s, int ui_frame);
  void DrawUi(const Snapshot& s, Clock::time_point& ui_end);
  bool Present(const Snapshot& s, int ui_frame, std::string& error);
  void PrintBench() const;

  const WindowOptions& o_;
  Host& host_;
  Window window_;  // first: destroyed last, after every GL object below
  GlFunctions gl_;
  ImGuiIO* io_ = nullptr;
  Settings settings_;
  bool settings_applied_ = false;
  UiState ui_;
  std::vector<std::pair<std::string, double>> kept_;  // the edited parameters of the last run
  std::optional<Textures> textures_;
  std::optional<CanvasCache> canvases_;
  // the loop: headless, `steps_` device frames, then a few frames so that every window has its
  // size; the script's next event; the frame times (of each frame: ImGui's and the panels' CPU
  // part); the bench's diagnostics (one panel alone, the rasteriser's work per draw list)
  int steps_ = 0;
  static constexpr int kSettle = 2;
  std::size_t next_event_ = 0;
  std::vector<double> frame_ms_, ui_cpu_ms_;
  std::string only_panel_;
  bool draw_stats_ = false;
  std::map<std::string, DrawListCost> draw_costs_;
  Clock::time_point start_;
  double wall_s_ = 0;
  std::shared_ptr<const Snapshot> latest_;
  // the scene file watched for changes on disk
  std::optional<fs::file_time_type> scene_mtime_;
  std::string watched_;
  // what the last drawn frame showed: draw again only when one of these changes
  std::shared_ptr<const Snapshot> drawn_;
  long drawn_events_ = -1;
  int drawn_burst_ = -1;
  int settling_ = 0;  // ImGui needs a few frames after an input to settle hover states
};

bool WindowRun::Open(std::string& error) {
  // 1. the window and its OpenGL 3.3 core context
  if (!OpenWindow(o_, window_, gl_, error)) return false;
  // 2. Dear ImGui on it; the layout persists between interactive runs, never in headless ones
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  io_ = &ImGui::GetIO();
  if (o_.headless || o_.ini_path.empty()) {
    io_->IniFilename = nullptr;
  } else {
    std::error_code ec;
    fs::create_directories(fs::path(o_.ini_path).parent_path(), ec);
    io_->IniFilename = o_.ini_path.c_str();
  }
  if (io_->IniFilename != nullptr) InstallSettingsHandler(settings_);
  ImGui::StyleColorsDark();
  // the edited parameters of the last run
  if (!o_.params_path.empty()) kept_ = LoadKeptParams(o_.params_path, ui_, host_);
  ImGui_ImplGlfw_InitForOpenGL(window_.window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  textures_.emplace(gl_);
  canvases_.emplace(gl_, PaintsPerFrame(o_));
  ui_.headless = o_.headless;
  ui_.textures = &*textures_;
  ui_.canvases = &*canvases_;
  ui_.background = ImGui::GetColorU32(ImGuiCol_WindowBg, 1.0f) | IM_COL32_A_MASK;
  // 3. the loop's plan: headless, one device frame per UI step; else the device runs on its own
  steps_ = o_.headless && !o_.bench
               ? std::max(1, static_cast<int>(std::lround(o_.seconds / kPeriodS)))
               : 0;
  const char* only_env = std::getenv("VWC_SIM_ONLY_PANEL");
  only_panel_ = only_env != nullptr ? only_env : "";
  draw_stats_ = o_.bench && std::getenv("VWC_SIM_DRAW_STATS") != nullptr;
  start_ = Clock::now();
  return true;
}

bool WindowRun::Loop(std::string& error) {
  for (int ui_frame = 0;; ++ui_frame) {
    const Clock::time_point frame_start = Clock::now();
    wall_s_ = std::chrono::duration<double>(frame_start - start_).count();
    bool failed = false;
    const Step step = Prepare(ui_frame, error, failed);
    if (failed) return false;
    if (step == Step::kStop) return true;
    if (step == Step::kSkip) continue;
    // the UI frame, then its pixels
    Clock::time_point ui_end;
    const Clock::time_point ui_start = Clock::now();
    DrawUi(*latest_, ui_end);
    if (!Present(*latest_, ui_frame, error)) return false;
    if (ui_frame > 0) {  // the first frame builds the font atlas
      frame_ms_.push_back(
          std::chrono::duration<double, std::milli>(Clock::now() - frame_start).count());
      ui_cpu_ms_.push_back(std::chrono::duration<double, std::milli>(ui_end - ui_start).count());
    }
  }
}

WindowRun::Step WindowRun::Prepare(int ui_frame, std::string& error, bool& failed) {
  if (glfwWindowShouldClose(window_.window)) return Step::kStop;
  if (o_.bench && wall_s_ >= o_.seconds) return Step::kStop;
  if (steps_ > 0 && ui_frame >= steps_ + kSettle) return Step::kStop;
  // the script's events due by now (simulated time headless, the wall clock otherwise)
  const double now_s = steps_ > 0 ? ui_frame * kPeriodS : wall_s_;
  while (next_event_ < o_.script.size() && o_.script[next_event_].time_s <= now_s + 1e-9)
    if (!ApplyScripted(o_.script[next_event_++], o_, ui_, host_, error)) {
      failed = true;
      return Step::kStop;
    }
  if (!o_.headless)
    glfwWaitEventsTimeout(1.0 / 60);  // up to 60 UI frames/s, at once on input
  else
    glfwPollEvents();
  if (!g_dropped.empty()) {
    host_.OpenScene(g_dropped);
    g_dropped.clear();
  }
  // headless: one device frame per step, done before the UI draws it
  latest_ = host_.Latest();
  if (o_.headless) host_.SetWalkInput(WalkOf(ui_.keys_held));
  if (steps_ > 0 && ui_frame < steps_) {
    host_.AdvanceFrames(1);
    latest_ = host_.Latest();
  }
  WatchSceneFile(*latest_, ui_frame);
  // the interactive window draws when the snapshot, the input or the radar's burst changed
  ui_.ui_time_s = o_.headless ? ui_frame * kPeriodS : wall_s_;
  const int burst = SoundingBurst(*latest_, ui_);
  if (latest_ != drawn_ || g_input_events != drawn_events_ || burst != drawn_burst_) settling_ = 3;
  if (canvases_->Pending()) settling_ = std::max(settling_, 1);  // a canvas still to repaint
  if (!o_.headless && settling_ == 0 && !ui_.screenshot_requested) return Step::kSkip;
  settling_ = std::max(0, settling_ - 1);
  drawn_ = latest_;
  drawn_events_ = g_input_events;
  drawn_burst_ = burst;
  return Step::kDraw;
}

// Reloads the scene file when it changes on disk (interactive, about once a second).
void WindowRun::WatchSceneFile(const Snapshot& s, int ui_frame) {
  if (o_.headless || !s.scene || s.scene->source_file.empty() || ui_frame % 60 != 0) return;
  std::error_code ec;
  const auto mtime = fs::last_write_time(s.scene->source_file, ec);
  if (ec) return;
  if (watched_ == s.scene->source_file && scene_mtime_ && mtime != *scene_mtime_)
    host_.OpenScene(s.scene->source_file);
  watched_ = s.scene->source_file;
  scene_mtime_ = mtime;
}

// ImGui's frame: the keys, the panels, the draw lists, the settings kept up to date.
void WindowRun::DrawUi(const Snapshot& s, Clock::time_point& ui_end) {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  if (o_.headless) io_->DeltaTime = 1.0f / 60;  // a fixed clock: the same pictures every run
  ImGui::NewFrame();
  canvases_->NewFrame();
  // the keys, as ImGui saw them this frame (a key event always brings a frame)
  if (!o_.headless) {
    ReadKeyboard(window_.window, ui_, host_, s);
    host_.SetWalkInput(WalkOf(ui_.keys_held));
  }
  DrawFrame(s, ui_, host_, only_panel_);
  ImGui::Render();
  ui_end = Clock::now();
  if (draw_stats_) AddDrawCosts(*ImGui::GetDrawData(), draw_costs_);
  // the settings: the file's once it was read (at the first frame), then kept up to date
  if (io_->IniFilename == nullptr) return;
  if (!settings_applied_) {
    ApplySettings(settings_.read, ui_, host_);
    settings_applied_ = true;
  }
  std::map<std::string, std::string> now = SettingsOf(s, ui_);
  if (now != settings_.current) {
    settings_.current = std::move(now);
    ImGui::MarkIniSettingsDirty();
  }
}

// The draw lists rendered and shown; the screenshot (the last headless frame, or F12) and the
// state written. False with `error` when the last frame's output fails.
bool WindowRun::Present(const Snapshot& s, int ui_frame, std::string& error) {
  int fb_w = 0, fb_h = 0;
  glfwGetFramebufferSize(window_.window, &fb_w, &fb_h);
  gl_.Viewport(0, 0, fb_w, fb_h);
  const ImVec4 bg = ImGui::GetStyleColorVec4(ImGuiCol_WindowBg);
  gl_.ClearColor(bg.x, bg.y, bg.z, 1.0f);
  gl_.Clear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  const bool last = steps_ > 0 && ui_frame == steps_ + kSettle - 1;
  if ((last && !o_.screenshot.empty()) || ui_.screenshot_requested) {
    const std::string path = ui_.screenshot_requested ? "vwc_sim_screenshot.png" : o_.screenshot;
    const std::string e = host_.WritePng(path, fb_w, fb_h, ReadBack(gl_, fb_w, fb_h));
    ui_.notice = e.empty() ? "screenshot: " + path : e;
    ui_.screenshot_requested = false;
    if (!e.empty() && last) {
      error = e;
      return false;
    }
  }
  if (last && !o_.state_json.empty()) {
    const std::string e = host_.WriteText(o_.state_json, StateJson(s, ui_));
    if (!e.empty()) {
      error = e;
      return false;
    }
  }
  glfwSwapBuffers(window_.window);
  if (o_.bench) gl_.Finish();
  return true;
}

void WindowRun::Finish() {
  // the edited parameters for the next run (once the device has shown its parameters)
  if (const auto s = host_.Latest(); !o_.params_path.empty() && !s->params.empty()) {
    std::error_code ec;
    fs::create_directories(fs::path(o_.params_path).parent_path(), ec);
    const std::string e = host_.WriteText(o_.params_path, KeptParamsText(*s, kept_));
    if (!e.empty()) std::fprintf(stderr, "vwc sim: the parameters were not kept: %s\n", e.c_str());
  }
  if (o_.bench) PrintBench();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

// The bench's line: the UI frame times, the device's pace, the paints, the draw costs.
void WindowRun::PrintBench() const {
  const double median_ms = Percentile(frame_ms_, 0.5);
  const std::shared_ptr<const Snapshot> s = host_.Latest();
  nlohmann::json j = {
      {"ui_fps_median", median_ms > 0 ? 1000.0 / median_ms : 0.0},
      {"ui_ms_p95", Percentile(frame_ms_, 0.95)},
      {"ui_ms_max",
       frame_ms_.empty() ? 0.0 : *std::max_element(frame_ms_.begin(), frame_ms_.end())},
      {"device_realtime_factor", s->status.realtime_factor},
      {"ui_frames", frame_ms_.size()},
      {"ui_cpu_ms_median", Percentile(ui_cpu_ms_, 0.5)},
      {"canvas_paints", canvases_->paints()},
      {"device_frames", s->status.frames},
      {"size", std::to_string(o_.width_px) + "x" + std::to_string(o_.height_px)},
      {"gl_renderer", reinterpret_cast<const char*>(gl_.GetString(GL_RENDERER))}};
  if (draw_stats_) {
    const double frames = std::max<std::size_t>(1, frame_ms_.size() + 1);
    for (const auto& [name, c] : draw_costs_)
      j["draw_per_frame"][name] = {{"commands", c.commands / frames},
                                   {"triangles", c.triangles / frames},
                                   {"covered_px", c.covered_px / frames}};
  }
  std::printf("%s\n", j.dump().c_str());
}

int RunWindow(const WindowOptions& o, Host& host, std::string& error) {
  WindowRun run(o, host);
  if (!run.Open(error) || !run.Loop(error)) return 1;
  run.Finish();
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
