// `vwc sim [SCENE | scene.yaml | frames DIR]`: the desktop simulator window (issue 12). The device
// runs here (sim/engine/engine.h); the window is the module vwc_window (GLFW, OpenGL 3.3, Dear
// ImGui), opened on first use, so that no other command loads an X, GLFW or GL library.
#include <cstdio>
#include <sstream>

#include "core/ground_detection.h"
#include "core/input/input_checks.h"
#include "core/input/input_limits.h"
#include "scenes/module.h"
#include "scenes/scene_file.h"
#include "sim/cli/cli.h"
#include "sim/engine/engine.h"
#include "sim/io/pcd_reader.h"
#include "sim/process/prefault.h"

namespace vwc::sim {

namespace {

// A headless run's simulated time at most (docs/limits-and-errors.md): the live scene's length.
constexpr double kMaxSimSeconds = 3600;  // s, 18 000 device frames

struct SimOptions {
  std::string scene = "office_clutter";
  std::string frames_dir;  // `vwc sim frames DIR`
  std::string screenshot, state, script, size = "1600x900";
  double seconds = 0;  // 0: 4 s for a screenshot, 10 s for --bench
  bool bench = false;
  std::string method{core::MethodName(core::DefaultMethod())};
  std::string window;
  std::string timing = "phab2pro";
  std::uint64_t seed = 1;
  bool no_noise = false;
  bool no_audio = false;
  bool keep_params = false;  // headless runs too read and write the kept parameter values
};

// "WxH" -> the window size; throws InputError naming the option.
std::pair<int, int> ParseSize(const std::string& text) {
  int w = 0, h = 0;
  char x = 0;
  std::istringstream in(text);
  if (!(in >> w >> x >> h) || x != 'x' || !in.eof() || w < 320 || h < 240 || w > 8192 || h > 8192)
    throw InputError("--size: expected WxH between 320x240 and 8192x8192, got '" +
                     input::Printable(text) + "'");
  return {w, h};
}

// What a script is checked against: the device's fields with the ranges the engine applies, its
// methods and timing profiles, and the scenes `open` can read.
window::ScriptRules ScriptRulesOfDevice() {
  window::ScriptRules rules;
  rules.field = window::FindWindowParam;
  rules.methods = core::MethodNames();
  rules.timings = core::TimingProfileNames();
  rules.scene_problem = [](const std::string& scene) -> std::string {
    try {
      scenes::LoadScene(scene);
      return "";
    } catch (const std::exception& e) {
      return e.what();
    }
  };
  return rules;
}

// The --script file read as any text input (a regular file of bounded size) and every line
// checked; throws InputError "FILE:LINE: FIELD: what is wrong".
std::vector<window::ScriptEvent> ReadScript(const std::string& path) {
  const std::string text = input::ReadBoundedFile(path, input::kMaxTextFileBytes);
  return window::ParseScript(text, path, ScriptRulesOfDevice());
}

// Where the layout and the edited parameters are kept between runs: $XDG_CONFIG_HOME/vwc or
// ~/.config/vwc; "" without either variable.
std::string ConfigPath(const char* file) {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  const char* home = std::getenv("HOME");
  if (xdg != nullptr && *xdg != '\0') return std::string(xdg) + "/vwc/" + file;
  if (home != nullptr && *home != '\0') return std::string(home) + "/.config/vwc/" + file;
  return "";
}

// The kept parameters' file, when there is one, must be what the window can read whole: a
// regular file of bounded size (never a FIFO that blocks or a device without end). Throws
// InputError "FILE: what is wrong".
void CheckKeptParamsFile(const std::string& path) {
  if (input::NotARegularFile(path) == "no such file") return;  // none kept yet
  input::ReadBoundedFile(path, input::kMaxTextFileBytes);
}

int Run(const SimOptions& o) {
  // one huge-page heap (sim/process/prefault.h): --bench median 2.31 -> 2.94 UI frames/s (loaded
  // machine)
  UseHugePageHeap();
  window::WindowOptions w;
  std::tie(w.width_px, w.height_px) = ParseSize(o.size);
  w.headless = o.bench || !o.screenshot.empty() || !o.state.empty();
  w.bench = o.bench;
  w.screenshot = o.screenshot;
  w.state_json = o.state;
  w.seconds = o.seconds > 0 ? o.seconds : (o.bench ? 10 : 4);
  if (!o.script.empty()) w.script = ReadScript(o.script), w.script_name = o.script;
  w.ini_path = ConfigPath("sim_layout.ini");
  // the parameters are kept by the window, and by a headless run only when asked (the same
  // script must give the same frames whatever was edited before)
  if (!w.headless || o.keep_params) w.params_path = ConfigPath("sim_params.ini");
  if (!w.params_path.empty()) CheckKeptParamsFile(w.params_path);
  // the device: the scene is read here (a bad file fails before a window opens); headless
  // screenshots step it frame by frame, the bench and the window run it on the wall clock
  window::EngineOptions e;
  if (o.scene == "frames" && o.frames_dir.empty())
    throw InputError("vwc sim frames DIR: the folder (written by vwc render) is missing");
  if (o.scene != "frames" && !o.frames_dir.empty())
    throw InputError("vwc sim: " + o.frames_dir + ": a second argument only after 'frames'");
  if (o.scene == "frames") e.frames_dir = o.frames_dir;
  e.scene = o.scene, e.method = o.method, e.window_mode = o.window, e.timing = o.timing;
  e.seed = o.seed, e.noise = !o.no_noise, e.audio = !o.no_audio && !w.headless;
  e.manual = w.headless && !o.bench;
  window::Engine engine(e);
  // the window, from the module vwc_window (sim/window/window_main.cpp)
  const auto run =
      scenes::ModuleFunction<decltype(&window::vwc_window_run)>("vwc_window", "vwc_window_run");
  std::string error;
  const int status = run(&w, &engine, &error);
  // the window's failure as any other: one printable line (cli.cpp)
  if (status != 0) throw std::runtime_error(error);
  return status;
}

}  // namespace

Command AddSimCommand(CLI::App& app) {
  auto o = std::make_shared<SimOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sim", "The desktop simulator: walk a scene, see, hear and tune the device pipeline live");
  cmd->add_option("scene", o->scene,
                  "Library scene or scene file (default office_clutter), or 'frames' and a "
                  "folder");
  cmd->add_option("dir", o->frames_dir,
                  "After 'frames': a folder written by vwc render, played in a loop");
  cmd->add_option("--screenshot", o->screenshot,
                  "Headless: step --seconds of simulated time, apply --script, write the window "
                  "as a PNG and exit");
  cmd->add_option("--state", o->state,
                  "Headless: also write what the window showed as JSON (panel rectangles, pose, "
                  "per-frame labels)");
  cmd->add_option("--seconds", o->seconds,
                  "Headless: simulated seconds (default 4; 10 with --bench; at most 3600)")
      ->check(PositiveUpTo(kMaxSimSeconds));
  cmd->add_option("--size", o->size, "Window size WxH (default 1600x900)");
  cmd->add_option(
      "--script", o->script,
      "Scripted input: lines 'TIME_S COMMAND ARGS' (keys, mouse, settings; docs/window.md)");
  cmd->add_flag("--bench", o->bench,
                "Run the window with the device on the wall clock for --seconds and print "
                "{ui_fps_median, ui_ms_p95, ui_ms_max, device_realtime_factor}");
  AddMethodOption(cmd, o->method);
  cmd->add_option("--window", o->window, "Hough angle window: thesis (Eq. 3.1) or geometric")
      ->check(CLI::IsMember({"thesis", "geometric"}));
  cmd->add_option("--timing", o->timing, "The device's stage times: phab2pro, desktop or zero")
      ->check(CLI::IsMember(core::TimingProfileNames()));
  cmd->add_option("--seed", o->seed, "Seed of the sensor noise")->check(SeedValue());
  cmd->add_flag("--no-noise", o->no_noise, "Clean depth (range limits and holes still apply)");
  cmd->add_flag("--no-audio", o->no_audio, "No live radar sound");
  cmd->add_flag("--keep-params", o->keep_params,
                "Headless: read and write the kept parameter values (sim_params.ini beside the "
                "layout) as the window does");
  return {cmd, [o] { return Run(*o); }};
}

}  // namespace vwc::sim
