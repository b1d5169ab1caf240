#include "scenes/trajectory.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/units.h"

namespace vwc::scenes {

namespace {

using core::kDegToRad;

constexpr double kFullBobSpeed_m_s = 0.3;  // walking speed from which the bob is at full amplitude

// A keyframe as a vector of channels, interpolated one by one.
using Channels = Eigen::Matrix<double, 6, 1>;
Channels ToChannels(const DeviceKeyframe& k) {
  Channels c;
  c << k.position_m.x(), k.position_m.y(), k.height_m, k.yaw_deg, k.tilt_deg, k.roll_deg;
  return c;
}

// Slope of the chord from keyframe i to i + 1, per second.
Channels Secant(const std::vector<DeviceKeyframe>& keys, std::size_t i) {
  return (ToChannels(keys[i + 1]) - ToChannels(keys[i])) / (keys[i + 1].t_s - keys[i].t_s);
}

// Monotone tangents (Fritsch-Carlson, PCHIP weights): zero at extrema and at both ends, so the
// curve never overshoots the keyframes and starts and stops at rest.
Channels Tangent(const std::vector<DeviceKeyframe>& keys, std::size_t i) {
  Channels m = Channels::Zero();
  if (i == 0 || i + 1 >= keys.size()) return m;
  const double h0 = keys[i].t_s - keys[i - 1].t_s, h1 = keys[i + 1].t_s - keys[i].t_s;
  const Channels d0 = Secant(keys, i - 1), d1 = Secant(keys, i);
  const double w0 = 2 * h1 + h0, w1 = h1 + 2 * h0;
  for (int j = 0; j < 6; ++j)
    if (d0[j] * d1[j] > 0) m[j] = (w0 + w1) / (w0 / d0[j] + w1 / d1[j]);
  return m;
}

// Interpolated channels and their time derivative at t (held constant outside the keyframes).
std::pair<Channels, Channels> Interpolate(const std::vector<DeviceKeyframe>& keys, double t_s) {
  if (keys.size() == 1 || t_s <= keys.front().t_s)
    return {ToChannels(keys.front()), Channels::Zero()};
  if (t_s >= keys.back().t_s) return {ToChannels(keys.back()), Channels::Zero()};
  // the segment [i, i + 1] that holds t
  std::size_t i = 0;
  while (t_s > keys[i + 1].t_s) ++i;
  const double h = keys[i + 1].t_s - keys[i].t_s, s = (t_s - keys[i].t_s) / h;
  const Channels p0 = ToChannels(keys[i]), p1 = ToChannels(keys[i + 1]);
  const Channels m0 = Tangent(keys, i) * h, m1 = Tangent(keys, i + 1) * h;
  // cubic Hermite basis and its derivative
  const double s2 = s * s, s3 = s2 * s;
  const Channels value = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 +
                         (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
  const Channels rate = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 +
                         (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1) /
                        h;
  return {value, rate};
}

}  // namespace

Eigen::Matrix3d RotationWorldCamera(double yaw_deg, double tilt_deg, double roll_deg,
                                    HoldOrientation orientation) {
  const double yaw = yaw_deg * kDegToRad, tilt = tilt_deg * kDegToRad;
  // forward: the optical axis, yaw from +y counter-clockwise, tilted down
  const Eigen::Vector3d forward(-std::sin(yaw) * std::cos(tilt), std::cos(yaw) * std::cos(tilt),
                                -std::sin(tilt));
  // display right is horizontal before roll; display down completes x right, y down, z forward
  const Eigen::Vector3d right0(std::cos(yaw), std::sin(yaw), 0.0);
  const Eigen::Vector3d down0 = forward.cross(right0);
  // roll turns the image clockwise as seen by the user (right goes down)
  const Eigen::AngleAxisd roll(roll_deg * kDegToRad, forward);
  const Eigen::Vector3d right = roll * right0, down = roll * down0;
  Eigen::Matrix3d R;
  if (orientation == HoldOrientation::kLandscape) {
    // native image upright: x_C = right, y_C = down
    R << right, down, forward;
  } else {
    // portrait: the native image lies on its side, x_C = down, y_C = left (core/frames.h)
    R << down, -right, forward;
  }
  return R;
}

DevicePose Trajectory::At(double t_s) const {
  DevicePose pose;
  if (keyframes.empty()) return pose;
  const auto [c, rate] = Interpolate(keyframes, t_s);
  pose.yaw_deg = c[3];
  pose.tilt_deg = c[4];
  pose.roll_deg = c[5];
  // walking bob (once per step) and sway (once per stride), faded in with the walking speed
  const double pace = std::clamp(rate.head<2>().norm() / kFullBobSpeed_m_s, 0.0, 1.0);
  const double phase = 2.0 * M_PI * walking.step_frequency_hz * t_s;
  const double bob_m = pace * walking.bob_amplitude_m * std::sin(phase);
  const double sway_m = pace * walking.sway_amplitude_m * std::sin(0.5 * phase);
  // the sway is lateral: along the display's right, perpendicular to the heading
  const double yaw = c[3] * kDegToRad;
  const Eigen::Vector2d xy = c.head<2>() + sway_m * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
  pose.position_world_m = Eigen::Vector3d(xy.x(), xy.y(), c[2] + bob_m);
  // the camera, and the device from the fixed mounting T_device_camera
  const Eigen::Matrix3d R_world_camera =
      RotationWorldCamera(pose.yaw_deg, pose.tilt_deg, pose.roll_deg, orientation);
  pose.T_world_camera.linear() = R_world_camera;
  pose.T_world_camera.translation() = pose.position_world_m;
  pose.T_world_device.linear() = R_world_camera * core::RotationDeviceCamera().transpose();
  pose.T_world_device.translation() = pose.position_world_m;
  pose.display_rotation = orientation == HoldOrientation::kPortrait ? core::DisplayRotation::kRot90
                                                                    : core::DisplayRotation::kRot0;
  return pose;
}

}  // namespace vwc::scenes
