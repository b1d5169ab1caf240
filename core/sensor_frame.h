// What the phone delivers to the Virtual White Cane every 0.2 s: the input contract of the
// pipeline (PIPELINE.md "Input contract", §2.1, §4.2.3). Frames are defined in core/frames.h.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/frames.h"
#include "core/intrinsics.h"

namespace vwc::core {

// One return of the time-of-flight camera: a point in the depth-camera frame and its confidence.
struct PointXYZC {
  float x_m = 0;
  float y_m = 0;
  float z_m = 0;
  float confidence = 0;  // C in [0, 1] (§2.1)
};

struct SensorFrame {
  double timestamp_s = 0;              // 0.2 s steps at 5 FPS (§3.1)
  std::vector<PointXYZC> points;       // unordered, valid returns only: a hole is a missing point
  Eigen::Matrix4d T_world_device = Eigen::Matrix4d::Identity();  // start-of-service pose
  bool has_pose = true;  // false for a bare recording (a PCD with gravity only)
  Eigen::Vector3d gravity_camera{0, 9.81, 0};  // gravity in the depth-camera frame, pointing down
  Intrinsics intrinsics;
  // > 0: the points are already an organized grid of grid_width_px x grid_height_px (row-major,
  // NaN where the camera saw nothing), as an organized PCD of another depth camera delivers them;
  // the grid is then the image, and no reprojection is needed (issue 3 §6).
  int grid_width_px = 0;
  int grid_height_px = 0;
  DisplayRotation display_rotation = DisplayRotation::kRot90;  // portrait, as held in the thesis
};

// Tilt of the optical axis below the horizontal, in degrees, from gravity (§3.1).
double TiltDeg(const Eigen::Vector3d& gravity_camera);

}  // namespace vwc::core
