// The device trajectory: keyframes of how the phone is held, smoothly interpolated in time.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/frames.h"

namespace vwc::scenes {

// How the phone is held. The thesis holds it in portrait (§4.4.1: 172 columns x 224 rows after
// display rotation); landscape shows the native 224 x 172 image upright.
enum class HoldOrientation { kPortrait, kLandscape };

struct DeviceKeyframe {
  double t_s = 0;                                        // time of the keyframe
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  // on the floor, world x, y
  double height_m = 1.0;  // holding height above the floor, 0.8-1.3 m in the thesis (§3.1)
  double yaw_deg = 0;     // heading of the optical axis, 0 = world +y, counter-clockwise positive
  double tilt_deg = 30;   // pitch: optical axis below the horizontal, positive looks down (§3.1)
  double roll_deg = 0;    // about the optical axis, positive turns the image clockwise (Fig. 5.4)
};

// Walking adds a vertical bob and a lateral sway at the step frequency, faded in with the
// walking speed (full amplitude from 0.3 m/s; none while the user stands).
struct WalkingMotion {
  double bob_amplitude_m = 0.0;    // vertical, once per step
  double sway_amplitude_m = 0.0;   // lateral, once per stride (two steps)
  double step_frequency_hz = 1.8;  // typical walking cadence
};

// A sampled device pose, with everything the renderer and the frame need.
struct DevicePose {
  Eigen::Vector3d position_world_m = Eigen::Vector3d::Zero();  // the depth camera's centre
  double yaw_deg = 0;
  double tilt_deg = 0;
  double roll_deg = 0;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_device = Eigen::Isometry3d::Identity();
  core::DisplayRotation display_rotation = core::DisplayRotation::kRot90;
};

struct Trajectory {
  std::vector<DeviceKeyframe> keyframes;  // at least one, times strictly increasing
  WalkingMotion walking;
  HoldOrientation orientation = HoldOrientation::kPortrait;

  // Interpolated pose: monotone cubic (PCHIP) through the keyframes, C1, never overshooting them,
  // at rest at the first and last keyframe and held constant outside their span.
  DevicePose At(double t_s) const;
};

// The camera axes in the world for a heading, tilt and roll, as the display shows them
// (x right, y down, z forward), then turned into the native sensor frame for the orientation.
Eigen::Matrix3d RotationWorldCamera(double yaw_deg, double tilt_deg, double roll_deg,
                                    HoldOrientation orientation);

}  // namespace vwc::scenes
