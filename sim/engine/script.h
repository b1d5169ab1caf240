// Scripted input for `vwc sim` (docs/window.md): one event per line,
//   TIME_S COMMAND ARGS...      # comment
// applied when the simulated time reaches TIME_S (headless) or the wall clock does (window).
// Commands: key NAME down|up, walk on|off, height METRES, set FIELD VALUE, method NAME,
// window NAME, timing NAME, seed N, noise on|off, play, pause, step, speed X, restart,
// view depth|labels|truth|error, mouse drag DX DY, mouse wheel STEPS, follow on|off,
// record PATH, open SCENE, help on|off, mute on|off, buzz on|off, reset (every parameter).
// Every line is checked before the run starts (ParseScript): a script that parses runs.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/parameters.h"

namespace vwc::sim::window {

struct ScriptEvent {
  double time_s = 0;
  std::string command;
  std::vector<std::string> args;
  int line = 0;  // 1-based, for messages
};

// What a script's words are checked against: the device's fields and names, and the scenes.
struct ScriptRules {
  // the field `set` names ("ransac.distance_threshold_m", "sensor.intrinsics.fx_px"), its value
  // checked with core::ValueProblem; null for a name the window does not edit
  std::function<const core::ParamInfo*(const std::string&)> field;
  std::vector<std::string> methods;  // `method`
  std::vector<std::string> timings;  // `timing`
  // why `open SCENE` cannot open that scene, or "" (unset: any scene is accepted)
  std::function<std::string(const std::string&)> scene_problem;
};

// The limits of a script's numbers (the engine's own ranges: sim/engine/engine.cpp).
inline constexpr double kMaxScriptTimeS = 1e7;      // s, an event's time (scenes' kMaxTimestampS)
inline constexpr double kMinWalkHeightM = 0.3;      // m, `height`
inline constexpr double kMaxWalkHeightM = 2.5;      // m
inline constexpr double kMinSpeed = 0.1;            // `speed`: 0 (as fast as possible) or this
inline constexpr double kMaxSpeed = 10;             // to this
inline constexpr double kMaxMouseDragPx = 100'000;  // px, `mouse drag`
inline constexpr double kMaxMouseWheelSteps = 100;  // `mouse wheel`

// Parses and checks a script; events sorted by time (stable: the file's order at the same time).
// Throws input::InputError "FILE:LINE: FIELD: what is wrong" (the input's words escaped).
std::vector<ScriptEvent> ParseScript(const std::string& text, const std::string& file_name,
                                     const ScriptRules& rules);

// The walk keys a script may hold: W S (forward, back), A D (turn), UP DOWN (tilt), Q E (roll).
inline constexpr const char* kWalkKeys[] = {"W", "S", "A", "D", "UP", "DOWN", "Q", "E"};

}  // namespace vwc::sim::window
