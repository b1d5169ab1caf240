// Angle units, defined once for the whole project: degrees in names and files, radians in the
// trigonometry.
#pragma once

#include <numbers>

namespace vwc::core {

inline constexpr double kDegToRad = std::numbers::pi / 180.0;       // radians per degree
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;       // degrees per radian
inline constexpr float kDegToRadF = static_cast<float>(kDegToRad);  // the same for float geometry

}  // namespace vwc::core
