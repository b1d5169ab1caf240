// The parameter registry (issue 25): every parameter of the pipeline's structs declared once, with
// its dotted name, type, unit, range, default and source. Params files (eval/params_file.h),
// `vwc tune`'s search space (eval/tune.h), the window's editors, the parameter set every report
// records (eval/params_json.h), `vwc params` and docs/parameters.md are made from these tables.
// The sensor profile's fields are declared with the same descriptor in
// renderer/sensor_parameters.h.
//
// A name is the field's path in its struct, its first part the group a method reads (core/
// pipeline.h's PipelineParams without its `ground.`): vdisparity, line, mask, ransac, classify,
// adaptive, cph, hazard; tactile and acoustic (core/warnings.h); sensor (the profile).
#pragma once

#include <cmath>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/pipeline.h"
#include "core/warnings.h"

namespace vwc::core {

enum class ParamType { kBool, kInt, kReal, kChoice };  // kChoice: an enum, by its names
std::string_view ParamTypeName(ParamType type);        // "bool", "int", "real", "choice"

// How `vwc tune` draws a parameter (eval/tune.h). The search space is every parameter with a
// draw, in the registry's order, then the joint draws (JointSearch).
struct ParamSearch {
  enum class Kind {
    kNone,      // not searched
    kUniform,   // uniform in [lo, hi)
    kChoice,    // one of `choices`, each as likely
    kFactorOf,  // `of`'s value times a factor uniform in [lo, hi)
  };
  Kind kind = Kind::kNone;
  double lo = 0, hi = 0;
  std::vector<double> choices;  // kChoice: values (a choice's or bool's index)
  bool round = false;           // the drawn value rounded to a whole number
  std::string of;               // kFactorOf: the parameter the factor multiplies
  std::string keeps_ratio;      // a parameter that follows the drawn one, its ratio to it kept
};

// What a parameter is, apart from where it lives. Ranges are inclusive unless min_exclusive.
struct ParamInfo {
  std::string unit;  // "m", "deg", "px", "bins", "s", "Hz", "klux", "" for a pure number
  double min = 0, max = 1;
  bool min_exclusive = false;  // (min, max]: zero would divide or never return
  std::string source;          // thesis § or equation, or the measurement that set the default
  std::string comment;         // what it does, in a line (the window's tooltip)
  bool file = false;   // a params file may set it: open (the thesis leaves it to us, issue 11 §1)
  bool window = true;  // the window's Controls panel edits it (false: a control of its own)
  ParamSearch search;  // tune's draw
  std::vector<std::string> choices;   // kChoice: the names, by the enum's value
  std::string name;                   // filled by VWC_PARAM: the dotted name
  ParamType type = ParamType::kReal;  // filled by VWC_PARAM: from the field's C++ type
};

// One parameter of the struct Root: what it is, and how to read and set it.
template <typename Root>
struct Param {
  ParamInfo info;
  double (*get)(const Root&);
  void (*set)(Root&, double);
  double Default() const { return get(Root{}); }
};

// Why `value` cannot be the parameter's, or "": a whole number for an int, 0 or 1 for a bool,
// a choice's index, and within the range, e.g. "must be between 0.001 and 0.5, got 2". The one
// message a params file, a command-line `--set` and the window give.
std::string ValueProblem(const ParamInfo& info, double value);
// Reads `text` as the parameter's value (a number; a bool also as true/false, a choice by its
// name) into `value`; returns why it cannot be, ValueProblem's message included, or "".
std::string ParseValue(const ParamInfo& info, std::string_view text, double& value);
// The value as text: a choice by name, a bool as true/false, a number in the fewest digits that
// read back to it.
std::string FormatValue(const ParamInfo& info, double value);
// The range as text: "[0.001, 0.5]", "(0, 1000]", or the choices "{raw, log}".
std::string FormatRange(const ParamInfo& info);
// A number in the fewest digits that read back to it (%.17g at most).
std::string ShortestNumber(double value);

// A parameter of a table by name; null when there is none.
template <typename Root>
const Param<Root>* FindParam(const std::vector<Param<Root>>& table, std::string_view name) {
  for (const Param<Root>& p : table)
    if (p.info.name == name) return &p;
  return nullptr;
}

// Sets `name` in `root` after ValueProblem; returns the problem ("" when set), or "unknown
// parameter" for a name the table lacks.
template <typename Root>
std::string SetParam(const std::vector<Param<Root>>& table, Root& root, std::string_view name,
                     double value) {
  const Param<Root>* p = FindParam(table, name);
  if (!p) return std::string(name) + ": unknown parameter (vwc params lists them)";
  if (std::string why = ValueProblem(p->info, value); !why.empty())
    return std::string(name) + ": " + why;
  p->set(root, value);
  return "";
}

// The parameters of one frame through the pipeline: every field of PipelineParams but the
// method (the method registry's choice), named without `ground.`.
const std::vector<Param<PipelineParams>>& PipelineParamTable();
// The warning modules' (core/warnings.h): tactile.*, acoustic.*.
const std::vector<Param<TactileParams>>& TactileParamTable();
const std::vector<Param<AcousticParams>>& AcousticParamTable();

// A draw that scales several parameters at once, their ratios kept, each clamped to its own
// [lo, hi] and rounded when `round` (tune's "both Canny thresholds at once").
struct JointSearch {
  struct Member {
    std::string name;
    double lo = 0, hi = 0;
  };
  std::vector<Member> members;
  double factor_lo = 1, factor_hi = 1;  // the factor, uniform in [factor_lo, factor_hi)
  bool round = false;
};
const std::vector<JointSearch>& PipelineJointSearches();

// --- declaring a parameter -------------------------------------------------------------------

template <typename T>
constexpr ParamType ParamTypeOf() {
  if constexpr (std::is_same_v<T, bool>) return ParamType::kBool;
  if constexpr (std::is_enum_v<T>) return ParamType::kChoice;
  if constexpr (std::is_integral_v<T>) return ParamType::kInt;
  return ParamType::kReal;
}

template <typename T>
double ParamAsDouble(T v) {
  if constexpr (std::is_enum_v<T>)
    return static_cast<double>(static_cast<int>(v));
  else
    return static_cast<double>(v);
}

// Sets a field from a value ValueProblem passed (a whole number for ints, bools and choices).
template <typename T>
void ParamAssign(T& field, double v) {
  if constexpr (std::is_enum_v<T>)
    field = static_cast<T>(static_cast<int>(std::lround(v)));
  else if constexpr (std::is_same_v<T, bool>)
    field = v >= 0.5;
  else if constexpr (std::is_integral_v<T>)
    field = static_cast<T>(std::llround(v));
  else
    field = static_cast<T>(v);
}

template <typename Root>
Param<Root> MakeParam(ParamInfo info, std::string name, ParamType type, double (*get)(const Root&),
                      void (*set)(Root&, double)) {
  info.name = std::move(name);
  info.type = type;
  return {std::move(info), get, set};
}

// One entry of a table over Root: the field at `path` under `name`, and its ParamInfo (a braced
// list of designated initializers).
#define VWC_PARAM(Root, path, name, ...)                                                         \
  ::vwc::core::MakeParam<Root>(                                                                  \
      __VA_ARGS__, name, ::vwc::core::ParamTypeOf<std::remove_cvref_t<decltype(Root{}.path)>>(), \
      [](const Root& r) { return ::vwc::core::ParamAsDouble(r.path); },                          \
      [](Root& r, double v) { ::vwc::core::ParamAssign(r.path, v); })

}  // namespace vwc::core
