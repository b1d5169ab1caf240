#include "sim/window/script.h"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <sstream>
#include <stdexcept>

namespace vwc::sim::window {

namespace {

// Each command and how many arguments it takes.
const std::map<std::string, int>& Arity() {
  static const std::map<std::string, int> arity = {
      {"key", 2},    {"walk", 1},    {"height", 1}, {"set", 2},   {"method", 1}, {"window", 1},
      {"timing", 1}, {"seed", 1},    {"noise", 1},  {"play", 0},  {"pause", 0},  {"step", 0},
      {"speed", 1},  {"restart", 0}, {"view", 1},   {"mouse", 2}, {"follow", 1}, {"record", 1},
      {"open", 1},   {"help", 1},    {"mute", 1},   {"buzz", 1},  {"reset", 0},
  };
  return arity;
}

bool IsNumber(const std::string& text) {
  char* end = nullptr;
  std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size();
}

bool OneOf(const std::string& s, std::initializer_list<const char*> options) {
  return std::any_of(options.begin(), options.end(), [&s](const char* o) { return s == o; });
}

// What is wrong with an event's arguments, or "".
std::string Check(const ScriptEvent& e) {
  const std::vector<std::string>& a = e.args;
  if (e.command == "key") {
    const bool known = std::any_of(std::begin(kWalkKeys), std::end(kWalkKeys),
                                   [&a](const char* k) { return a[0] == k; });
    if (!known) return "key: unknown key " + a[0] + " (W S A D UP DOWN Q E)";
    if (!OneOf(a[1], {"down", "up"})) return "key: expected down or up, got " + a[1];
  }
  if (OneOf(e.command, {"walk", "noise", "follow", "help", "mute", "buzz"}) &&
      !OneOf(a[0], {"on", "off"}))
    return e.command + ": expected on or off, got " + a[0];
  if (OneOf(e.command, {"height", "seed", "speed"}) && !IsNumber(a[0]))
    return e.command + ": expected a number, got " + a[0];
  if (e.command == "set" && !IsNumber(a[1])) return "set: expected a number, got " + a[1];
  if (e.command == "view" && !OneOf(a[0], {"depth", "labels", "truth", "error"}))
    return "view: expected depth, labels, truth or error, got " + a[0];
  if (e.command == "mouse") {
    if (a[0] == "wheel") {
      if (!IsNumber(a[1])) return "mouse wheel: expected a number, got " + a[1];
    } else if (a[0] != "drag") {
      return "mouse: expected drag DX DY or wheel STEPS, got " + a[0];
    }
  }
  return "";
}

}  // namespace

std::vector<ScriptEvent> ParseScript(const std::string& text, const std::string& file_name) {
  std::vector<ScriptEvent> events;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    // the comment off, then the words
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string word; words >> word;) w.push_back(word);
    if (w.empty()) continue;
    const std::string where = file_name + ":" + std::to_string(number) + ": ";
    if (!IsNumber(w[0]) || std::strtod(w[0].c_str(), nullptr) < 0)
      throw std::runtime_error(where + "expected a time in seconds >= 0, got " + w[0]);
    if (w.size() < 2) throw std::runtime_error(where + "a command must follow the time");
    ScriptEvent e;
    e.time_s = std::strtod(w[0].c_str(), nullptr);
    e.command = w[1];
    e.args.assign(w.begin() + 2, w.end());
    e.line = number;
    const auto arity = Arity().find(e.command);
    if (arity == Arity().end()) throw std::runtime_error(where + "unknown command " + e.command);
    // mouse drag takes three words (drag DX DY), mouse wheel two
    const int want =
        e.command == "mouse" && !e.args.empty() && e.args[0] == "drag" ? 3 : arity->second;
    if (static_cast<int>(e.args.size()) != want)
      throw std::runtime_error(where + e.command + ": expected " + std::to_string(want) +
                               " argument(s), got " + std::to_string(e.args.size()));
    if (e.command == "mouse" && e.args[0] == "drag" &&
        (!IsNumber(e.args[1]) || !IsNumber(e.args[2])))
      throw std::runtime_error(where + "mouse drag: expected two numbers");
    if (const std::string error = Check(e); !error.empty()) throw std::runtime_error(where + error);
    events.push_back(e);
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const ScriptEvent& a, const ScriptEvent& b) { return a.time_s < b.time_s; });
  return events;
}

}  // namespace vwc::sim::window
