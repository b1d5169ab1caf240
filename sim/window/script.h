// Scripted input for `vwc sim` (README "The simulator window"): one event per line,
//   TIME_S COMMAND ARGS...      # comment
// applied when the simulated time reaches TIME_S (headless) or the wall clock does (window).
// Commands: key NAME down|up, walk on|off, height METRES, set FIELD VALUE, method NAME,
// window NAME, timing NAME, seed N, noise on|off, play, pause, step, speed X, restart,
// view depth|labels|truth|error, mouse drag DX DY, mouse wheel STEPS, follow on|off,
// record PATH, open SCENE, help on|off, mute on|off, buzz on|off, reset (every parameter).
#pragma once

#include <string>
#include <vector>

namespace vwc::sim::window {

struct ScriptEvent {
  double time_s = 0;
  std::string command;
  std::vector<std::string> args;
  int line = 0;  // 1-based, for messages
};

// Parses a script; events sorted by time (stable: the file's order at the same time). Throws
// std::runtime_error "FILE:LINE: what is wrong".
std::vector<ScriptEvent> ParseScript(const std::string& text, const std::string& file_name);

// The walk keys a script may hold: W S (forward, back), A D (turn), UP DOWN (tilt), Q E (roll).
inline constexpr const char* kWalkKeys[] = {"W", "S", "A", "D", "UP", "DOWN", "Q", "E"};

}  // namespace vwc::sim::window
