#include "sim/engine/script.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "core/input/input_checks.h"

namespace vwc::sim::window {

namespace {

using input::InputError;
using input::Printable;
using input::ShortNumber;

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

// "a, b or c" of a list of names.
std::string Listed(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i)
    text += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return text;
}

// One line's checks: each throws InputError "FILE:LINE: FIELD: what".
class LineCheck {
 public:
  explicit LineCheck(std::string where) : where_(std::move(where)) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw InputError(where_ + Printable(field) + ": " + what);
  }
  // a parser of core/input/input_checks.h, its "FIELD: what" message put after FILE:LINE
  template <typename F>
  auto Parsed(F&& parse) const {
    try {
      return parse();
    } catch (const InputError& e) {
      throw InputError(where_ + e.what());
    }
  }
  double Number(const std::string& text, const std::string& field, double lo, double hi) const {
    const double v = Parsed([&] { return input::ParseDouble(text, Printable(field), 1e300); });
    if (v < lo || v > hi)
      Fail(field, "must be between " + ShortNumber(lo) + " and " + ShortNumber(hi) + ", got " +
                      Printable(text, 24));
    return v;
  }
  void OneOf(const std::string& text, const std::string& field,
             const std::vector<std::string>& options) const {
    if (std::find(options.begin(), options.end(), text) == options.end())
      Fail(field, "expected " + Listed(options) + ", got '" + Printable(text) + "'");
  }

 private:
  std::string where_;
};

void CheckSet(const ScriptEvent& e, const ScriptRules& rules, const LineCheck& check) {
  const core::ParamInfo* field = rules.field ? rules.field(e.args[0]) : nullptr;
  if (!field) check.Fail(e.args[0], "unknown field (the Controls panel lists every field)");
  // the number, then the registry's check: the message a params file and --set give
  const double v = check.Number(e.args[1], e.args[0], -1e300, 1e300);
  if (const std::string why = core::ValueProblem(*field, v); !why.empty())
    check.Fail(e.args[0], why);
}

void CheckSpeed(const std::string& text, const LineCheck& check) {
  const double v = check.Parsed([&] { return input::ParseDouble(text, "speed", 1e300); });
  if (v != 0 && (v < kMinSpeed || v > kMaxSpeed))
    check.Fail("speed", "must be 0 (as fast as possible) or between " + ShortNumber(kMinSpeed) +
                            " and " + ShortNumber(kMaxSpeed) + ", got " + Printable(text, 24));
}

void CheckMouse(const ScriptEvent& e, const LineCheck& check) {
  const std::vector<std::string>& a = e.args;
  if (a[0] == "wheel") {
    check.Number(a[1], "mouse wheel", -kMaxMouseWheelSteps, kMaxMouseWheelSteps);
  } else {
    check.Number(a[1], "mouse drag", -kMaxMouseDragPx, kMaxMouseDragPx);
    check.Number(a[2], "mouse drag", -kMaxMouseDragPx, kMaxMouseDragPx);
  }
}

// The arguments of an event, by command.
void CheckArguments(const ScriptEvent& e, const ScriptRules& rules, const LineCheck& check) {
  const std::vector<std::string>& a = e.args;
  const std::string& c = e.command;
  static const std::vector<std::string> kOnOff = {"on", "off"};
  if (c == "key") {
    check.OneOf(a[0], "key", {std::begin(kWalkKeys), std::end(kWalkKeys)});
    check.OneOf(a[1], "key", {"down", "up"});
  } else if (c == "walk" || c == "noise" || c == "follow" || c == "help" || c == "mute" ||
             c == "buzz") {
    check.OneOf(a[0], c, kOnOff);
  } else if (c == "height") {
    check.Number(a[0], c, kMinWalkHeightM, kMaxWalkHeightM);
  } else if (c == "set") {
    CheckSet(e, rules, check);
  } else if (c == "method") {
    check.OneOf(a[0], c, rules.methods);
  } else if (c == "window") {
    check.OneOf(a[0], c, {"thesis", "geometric"});
  } else if (c == "timing") {
    check.OneOf(a[0], c, rules.timings);
  } else if (c == "seed") {
    check.Parsed([&] { return input::ParseUnsigned(a[0], "seed"); });
  } else if (c == "speed") {
    CheckSpeed(a[0], check);
  } else if (c == "view") {
    check.OneOf(a[0], c, {"depth", "labels", "truth", "error"});
  } else if (c == "mouse") {
    CheckMouse(e, check);
  } else if (c == "open" && rules.scene_problem) {
    if (const std::string why = rules.scene_problem(a[0]); !why.empty()) check.Fail("open", why);
  }
}

// One line's words, the comment left off.
std::vector<std::string> WordsOf(const std::string& line) {
  std::istringstream words(line.substr(0, line.find('#')));
  std::vector<std::string> w;
  for (std::string word; words >> word;) w.push_back(word);
  return w;
}

ScriptEvent EventOf(const std::vector<std::string>& w, int line, const ScriptRules& rules,
                    const LineCheck& check) {
  // the time, then the command and its number of arguments
  ScriptEvent e;
  e.time_s = check.Number(w[0], "time", 0, kMaxScriptTimeS);
  if (w.size() < 2) check.Fail("command", "a command must follow the time");
  e.command = w[1];
  e.args.assign(w.begin() + 2, w.end());
  e.line = line;
  const auto arity = Arity().find(e.command);
  if (arity == Arity().end()) {
    std::vector<std::string> commands;
    for (const auto& [name, n] : Arity()) commands.push_back(name);
    check.Fail(e.command, "unknown command (" + Listed(commands) + ")");
  }
  // mouse drag takes three words (drag DX DY), mouse wheel two
  if (e.command == "mouse" && !e.args.empty() && e.args[0] != "drag" && e.args[0] != "wheel")
    check.Fail("mouse", "expected drag DX DY or wheel STEPS, got '" + Printable(e.args[0]) + "'");
  const int want =
      e.command == "mouse" && !e.args.empty() && e.args[0] == "drag" ? 3 : arity->second;
  if (static_cast<int>(e.args.size()) != want)
    check.Fail(e.command, "expected " + std::to_string(want) + " argument(s), got " +
                              std::to_string(e.args.size()));
  CheckArguments(e, rules, check);
  return e;
}

}  // namespace

std::vector<ScriptEvent> ParseScript(const std::string& text, const std::string& file_name,
                                     const ScriptRules& rules) {
  std::vector<ScriptEvent> events;
  std::istringstream lines(text);
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    const std::vector<std::string> w = WordsOf(line);
    if (w.empty()) continue;
    const LineCheck check(Printable(file_name, 256) + ":" + std::to_string(number) + ": ");
    events.push_back(EventOf(w, number, rules, check));
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const ScriptEvent& a, const ScriptEvent& b) { return a.time_s < b.time_s; });
  return events;
}

}  // namespace vwc::sim::window
