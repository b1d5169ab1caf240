#include "scenes/trajectory.h"

#include <algorithm>
#include <cmath>

namespace vwc::scenes {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

// Catmull-Rom through p1 -> p2 with neighbours p0, p3, at s in [0, 1].
double CatmullRom(double p0, double p1, double p2, double p3, double s) {
  const double s2 = s * s, s3 = s2 * s;
  return 0.5 * (2 * p1 + (-p0 + p2) * s + (2 * p0 - 5 * p1 + 4 * p2 - p3) * s2 +
                (-p0 + 3 * p1 - 3 * p2 + p3) * s3);
}

// A keyframe as a vector of channels, interpolated one by one.
Eigen::Matrix<double, 6, 1> Channels(const DeviceKeyframe& k) {
  Eigen::Matrix<double, 6, 1> c;
  c << k.position_m.x(), k.position_m.y(), k.height_m, k.yaw_deg, k.tilt_deg, k.roll_deg;
  return c;
}

DeviceKeyframe Interpolate(const std::vector<DeviceKeyframe>& keys, double t_s) {
  if (keys.size() == 1 || t_s <= keys.front().t_s) return keys.front();
  if (t_s >= keys.back().t_s) return keys.back();
  // the segment [i, i + 1] that holds t
  std::size_t i = 0;
  while (t_s > keys[i + 1].t_s) ++i;
  const std::size_t i0 = i == 0 ? 0 : i - 1;
  const std::size_t i3 = std::min(i + 2, keys.size() - 1);
  const double s = (t_s - keys[i].t_s) / (keys[i + 1].t_s - keys[i].t_s);
  const auto c0 = Channels(keys[i0]), c1 = Channels(keys[i]), c2 = Channels(keys[i + 1]),
             c3 = Channels(keys[i3]);
  Eigen::Matrix<double, 6, 1> c;
  for (int j = 0; j < 6; ++j) c[j] = CatmullRom(c0[j], c1[j], c2[j], c3[j], s);
  DeviceKeyframe k;
  k.t_s = t_s;
  k.position_m = c.head<2>();
  k.height_m = c[2];
  k.yaw_deg = c[3];
  k.tilt_deg = c[4];
  k.roll_deg = c[5];
  return k;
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
  const DeviceKeyframe k = Interpolate(keyframes, t_s);
  pose.yaw_deg = k.yaw_deg;
  pose.tilt_deg = k.tilt_deg;
  pose.roll_deg = k.roll_deg;
  // walking bob (once per step) and sway (once per stride), perpendicular to the heading
  const double phase = 2.0 * M_PI * walking.step_frequency_hz * t_s;
  const double bob_m = walking.bob_amplitude_m * std::sin(phase);
  const double sway_m = walking.sway_amplitude_m * std::sin(0.5 * phase);
  const Eigen::Vector2d lateral(std::cos(k.yaw_deg * kDegToRad), std::sin(k.yaw_deg * kDegToRad));
  const Eigen::Vector2d xy = k.position_m + sway_m * lateral;
  pose.position_world_m = Eigen::Vector3d(xy.x(), xy.y(), k.height_m + bob_m);
  // the camera, and the device from the fixed mounting T_device_camera
  const Eigen::Matrix3d R_world_camera =
      RotationWorldCamera(k.yaw_deg, k.tilt_deg, k.roll_deg, orientation);
  pose.T_world_camera.linear() = R_world_camera;
  pose.T_world_camera.translation() = pose.position_world_m;
  pose.T_world_device.linear() = R_world_camera * core::RotationDeviceCamera().transpose();
  pose.T_world_device.translation() = pose.position_world_m;
  pose.display_rotation = orientation == HoldOrientation::kPortrait ? core::DisplayRotation::kRot90
                                                                     : core::DisplayRotation::kRot0;
  return pose;
}

}  // namespace vwc::scenes
