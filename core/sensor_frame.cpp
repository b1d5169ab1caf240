#include "core/sensor_frame.h"

#include <algorithm>
#include <cmath>

namespace vwc::core {

double TiltDeg(const Eigen::Vector3d& gravity_camera) {
  const double g = gravity_camera.norm();
  if (!(g > 0.0)) return 0.0;
  // the optical axis is z_C; gravity points down, so a camera looking down sees g_z > 0
  const double s = std::clamp(gravity_camera.z() / g, -1.0, 1.0);
  return std::asin(s) * 180.0 / M_PI;
}

}  // namespace vwc::core
