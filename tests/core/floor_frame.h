// Frames built in a test: a portrait device over a level floor (ground detection, the registry).
#pragma once

#include <cmath>

#include "core/frames.h"
#include "core/intrinsics.h"
#include "core/sensor_frame.h"
#include "core/units.h"

namespace vwc::core {

// Camera axes in the z-up world for a device held in portrait, facing +y, tilted down (frames.h).
inline Eigen::Matrix3d PortraitCamera(double tilt_deg) {
  const double p = tilt_deg * kDegToRad;
  const Eigen::Vector3d forward(0, std::cos(p), -std::sin(p)), right(1, 0, 0);
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Matrix3d R;
  R << down, -right, forward;  // portrait: x_C = down, y_C = left
  return R;
}

inline SensorFrame EmptyFrame(double tilt_deg, const Intrinsics& K = {}) {
  SensorFrame f;
  const Eigen::Matrix3d R = PortraitCamera(tilt_deg);
  f.intrinsics = K;
  f.display_rotation = DisplayRotation::kRot90;
  f.T_world_device.topLeftCorner<3, 3>() = R * RotationDeviceCamera().transpose();
  f.gravity_camera = R.transpose() * Eigen::Vector3d(0, 0, -9.81);
  return f;
}

// Every pixel's ray hits a floor `height_m` below the camera (up to `max_range_m`).
inline SensorFrame FloorFrame(double height_m, double tilt_deg, const Intrinsics& K = {},
                              double max_range_m = 6.0) {
  SensorFrame f = EmptyFrame(tilt_deg, K);
  const Eigen::Matrix3d R = PortraitCamera(tilt_deg);
  for (int v = 0; v < K.height_px; ++v)
    for (int u = 0; u < K.width_px; ++u) {
      const Eigen::Vector3d ray = PixelRay(K, {u, v});
      const double down = -(R * ray).z();  // metres fallen per unit of z along the ray
      if (down <= 0) continue;
      const Eigen::Vector3d p = ray * (height_m / down);
      if (p.norm() > max_range_m) continue;
      f.points.push_back({float(p.x()), float(p.y()), float(p.z()), 1.0f});
    }
  return f;
}

}  // namespace vwc::core
