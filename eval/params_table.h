// The parameter registry as `vwc params` prints it (core/parameters.h,
// renderer/sensor_parameters.h): every parameter of the pipeline, the warning modules and the
// sensor profile, with its type, unit, range, default (the struct's) and source.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace vwc::eval {

// {"parameters": [{"name", "type", "unit", "min", "max", "default", "source"}, ...]}, in the
// registry's order (a choice's min and max are its first and last index).
nlohmann::ordered_json ParametersJson();
// One line per parameter: name, type, range, default, unit.
std::string ParametersText();
// docs/parameters.md: a table per group, generated (a test compares the committed file).
std::string ParametersMarkdown();

}  // namespace vwc::eval
