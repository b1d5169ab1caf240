#include "scenes/trajectory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/units.h"
#include "scenes/scene_file.h"

namespace vwc::scenes {
namespace {

using core::kRadToDeg;

// The interpolated channels as one vector: x, y, height, yaw, tilt, roll.
Eigen::Matrix<double, 6, 1> Channels(const Trajectory& tr, double t_s) {
  const DevicePose p = tr.At(t_s);
  Eigen::Matrix<double, 6, 1> c;
  c << p.position_world_m.x(), p.position_world_m.y(), p.position_world_m.z(), p.yaw_deg,
      p.tilt_deg, p.roll_deg;
  return c;
}

// Irregularly spaced keyframes with every channel moving, some of them back and forth.
Trajectory Wiggly() {
  Trajectory tr;
  tr.keyframes = {{0.0, {0, 0}, 1.0, 0, 10, 0},
                  {1.5, {0.5, 1}, 1.2, 20, 60, 15},
                  {2.0, {0.7, 2}, 0.9, 10, 20, -10},
                  {4.5, {0.2, 3}, 1.1, 40, 50, 5},
                  {5.0, {0.2, 4}, 1.3, 45, 30, 0}};
  return tr;
}

TEST(Trajectory, PassesThroughTheKeyframes) {
  const Trajectory tr = Wiggly();
  for (const DeviceKeyframe& k : tr.keyframes) {
    const DevicePose p = tr.At(k.t_s);
    EXPECT_TRUE(p.position_world_m.isApprox(
        Eigen::Vector3d(k.position_m.x(), k.position_m.y(), k.height_m), 1e-12));
    EXPECT_NEAR(p.yaw_deg, k.yaw_deg, 1e-12);
    EXPECT_NEAR(p.tilt_deg, k.tilt_deg, 1e-12);
    EXPECT_NEAR(p.roll_deg, k.roll_deg, 1e-12);
  }
}

TEST(Trajectory, StaysBetweenNeighbouringKeyframes) {
  const Trajectory tr = Wiggly();
  // a monotone interpolant never leaves the range of the two keyframes around t
  for (std::size_t i = 0; i + 1 < tr.keyframes.size(); ++i) {
    const auto a = Channels(tr, tr.keyframes[i].t_s), b = Channels(tr, tr.keyframes[i + 1].t_s);
    for (double s = 0; s <= 1.0; s += 0.01) {
      const double t = tr.keyframes[i].t_s + s * (tr.keyframes[i + 1].t_s - tr.keyframes[i].t_s);
      const auto c = Channels(tr, t);
      for (int j = 0; j < 6; ++j) {
        EXPECT_GE(c[j], std::min(a[j], b[j]) - 1e-12) << "channel " << j << " t " << t;
        EXPECT_LE(c[j], std::max(a[j], b[j]) + 1e-12) << "channel " << j << " t " << t;
      }
    }
  }
}

TEST(Trajectory, IsSmoothAcrossKeyframes) {
  const Trajectory tr = Wiggly();
  // C1: the one-sided finite differences agree at every keyframe and along each segment
  const double h = 1e-6;
  std::vector<double> times;
  for (const DeviceKeyframe& k : tr.keyframes) times.push_back(k.t_s);
  for (double t = 0.05; t < 5.0; t += 0.1) times.push_back(t);
  for (double t : times) {
    const Eigen::Matrix<double, 6, 1> left = (Channels(tr, t) - Channels(tr, t - h)) / h;
    const Eigen::Matrix<double, 6, 1> right = (Channels(tr, t + h) - Channels(tr, t)) / h;
    // a kink would jump by a velocity (tens of units/s); curvature adds only h * f'' < 1e-2
    EXPECT_LT((left - right).cwiseAbs().maxCoeff(), 1e-2) << "t " << t;
  }
}

TEST(Trajectory, HoldsTheEndKeyframesOutsideTheirSpan) {
  const Trajectory tr = Wiggly();
  EXPECT_TRUE(Channels(tr, -3.0).isApprox(Channels(tr, 0.0)));
  EXPECT_TRUE(Channels(tr, 9.0).isApprox(Channels(tr, 5.0)));
  // one keyframe is a device held still
  Trajectory still;
  still.keyframes = {{2.0, {1, 2}, 1.1, 30, 35, 5}};
  EXPECT_TRUE(Channels(still, 0.0).isApprox(Channels(still, 7.0)));
}

TEST(RotationWorldCamera, TiltZeroLooksHorizontalTiltNinetyStraightDown) {
  for (HoldOrientation o : {HoldOrientation::kPortrait, HoldOrientation::kLandscape}) {
    // the optical axis is z_C, the third column; yaw 0 faces +y (trajectory.h)
    const Eigen::Vector3d level = RotationWorldCamera(0, 0, 0, o).col(2);
    EXPECT_TRUE(level.isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
    const Eigen::Vector3d down = RotationWorldCamera(0, 90, 0, o).col(2);
    EXPECT_TRUE(down.isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
    // yaw 90 (counter-clockwise from +y) faces -x
    const Eigen::Vector3d left = RotationWorldCamera(90, 0, 0, o).col(2);
    EXPECT_TRUE(left.isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12));
  }
}

TEST(RotationWorldCamera, IsARotation) {
  const Eigen::Matrix3d R = RotationWorldCamera(37, 41, 17, HoldOrientation::kPortrait);
  EXPECT_TRUE((R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

TEST(RotationWorldCamera, GravityInTheCameraFrameGivesBackTheTilt) {
  // what the phone's accelerometer sees: the pipeline recovers tilt = asin(g_C . z_C)
  const Eigen::Vector3d gravity_world(0, 0, -1);
  for (double tilt : {0.0, 15.0, 35.0, 60.0, 80.0})
    for (double roll : {0.0, 20.0, -15.0}) {
      const Eigen::Matrix3d R = RotationWorldCamera(25, tilt, roll, HoldOrientation::kPortrait);
      const Eigen::Vector3d g_camera = R.transpose() * gravity_world;
      EXPECT_NEAR(std::asin(g_camera.z()) * kRadToDeg, tilt, 1e-9);
    }
}

TEST(RotationWorldCamera, PortraitAndLandscapeAxesAsInFrames) {
  // held level facing +y, display right = +x and display down = -z
  const Eigen::Matrix3d P = RotationWorldCamera(0, 0, 0, HoldOrientation::kPortrait);
  // portrait: the native image lies on its side, x_C = down, y_C = left (core/frames.h)
  EXPECT_TRUE(P.col(0).isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
  EXPECT_TRUE(P.col(1).isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12));
  // landscape: the native image is upright, x_C = right, y_C = down
  const Eigen::Matrix3d L = RotationWorldCamera(0, 0, 0, HoldOrientation::kLandscape);
  EXPECT_TRUE(L.col(0).isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));
  EXPECT_TRUE(L.col(1).isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
}

TEST(RotationWorldCamera, PositiveRollTurnsDisplayRightDownwards) {
  // trajectory.h: roll is about the optical axis, positive turns right towards down
  const Eigen::Matrix3d L = RotationWorldCamera(0, 0, 20, HoldOrientation::kLandscape);
  EXPECT_NEAR(L.col(0).z(), -std::sin(20 / kRadToDeg), 1e-12);
}

TEST(Trajectory, PortraitDeviceTopPointsUpAndDisplayTurns90) {
  Trajectory tr;
  tr.keyframes = {{0, {0, 0}, 1.1, 0, 0, 0}};
  const DevicePose portrait = tr.At(0);
  // y_D points to the phone's top edge (core/frames.h): up when held upright in portrait
  EXPECT_TRUE(portrait.T_world_device.linear().col(1).isApprox(Eigen::Vector3d(0, 0, 1), 1e-12));
  // z_D comes out of the screen towards the user, against the optical axis
  EXPECT_TRUE(portrait.T_world_device.linear().col(2).isApprox(Eigen::Vector3d(0, -1, 0), 1e-12));
  EXPECT_EQ(portrait.display_rotation, core::DisplayRotation::kRot90);  // §4.4.1
  tr.orientation = HoldOrientation::kLandscape;
  EXPECT_EQ(tr.At(0).display_rotation, core::DisplayRotation::kRot0);
  // the camera sits at the keyframe's position and holding height
  EXPECT_TRUE(portrait.T_world_camera.translation().isApprox(Eigen::Vector3d(0, 0, 1.1)));
}

TEST(Trajectory, WalkingBobHasItsAmplitudeWhileWalkingAndNoneStanding) {
  Trajectory tr;
  // 1 m/s along +y; the inner keyframes make the middle exactly constant-speed
  tr.keyframes = {{0, {0, 0}, 1.1}, {1, {0, 1}, 1.1}, {9, {0, 9}, 1.1}, {10, {0, 10}, 1.1}};
  tr.walking = {0.015, 0.0, 1.8};
  double lo = 1e9, hi = -1e9;
  for (double t = 2.0; t < 8.0; t += 0.001) {
    const double z = tr.At(t).position_world_m.z();
    lo = std::min(lo, z);
    hi = std::max(hi, z);
  }
  // the bob swings +-bob_amplitude_m about the holding height
  EXPECT_NEAR(hi - 1.1, 0.015, 1e-5);
  EXPECT_NEAR(1.1 - lo, 0.015, 1e-5);
  // standing still there is no bob (trajectory.h)
  Trajectory still = tr;
  still.keyframes = {{0, {0, 0}, 1.1}};
  for (double t = 0; t < 3; t += 0.05) EXPECT_DOUBLE_EQ(still.At(t).position_world_m.z(), 1.1);
}

TEST(Trajectory, SwayIsLateralToTheHeading) {
  Trajectory tr;
  tr.keyframes = {{0, {0, 0}, 1.1}, {1, {0, 1}, 1.1}, {9, {0, 9}, 1.1}, {10, {0, 10}, 1.1}};
  tr.walking = {0.0, 0.02, 1.8};
  double max_x = 0;
  for (double t = 2.0; t < 8.0; t += 0.001)
    max_x = std::max(max_x, std::abs(tr.At(t).position_world_m.x()));
  // walking along +y, the sway moves the device along x by sway_amplitude_m
  EXPECT_NEAR(max_x, 0.02, 1e-5);
}

// A path at a speed becomes keyframes at time = distance / speed (scenes/FORMAT.md).
TEST(Trajectory, PathAtSpeedTakesDistanceOverSpeed) {
  const Scene scene = ParseScene(R"(
duration_s: 20
objects: []
trajectory:
  path: {points_m: [[0, 0], [0, 3], [4, 3]], speed_m_s: 0.5, start_s: 1, height_m: 1.1, tilt_deg: 35}
)",
                                 "path.yaml");
  const Trajectory& tr = scene.trajectory;
  // 3 m at 0.5 m/s after the 1 s start: at (0, 3) at t = 7 s
  EXPECT_TRUE(tr.At(7.0).position_world_m.head<2>().isApprox(Eigen::Vector2d(0, 3), 1e-12));
  // turning right by 90 degrees at 90 deg/s takes 1 s, then 4 m at 0.5 m/s: 8 s
  EXPECT_TRUE(tr.At(16.0).position_world_m.head<2>().isApprox(Eigen::Vector2d(4, 3), 1e-12));
  EXPECT_TRUE(tr.At(0.5).position_world_m.head<2>().isApprox(Eigen::Vector2d(0, 0), 1e-12));
  // yaw follows the path: 0 along +y, -90 along +x (0 = +y, counter-clockwise positive)
  EXPECT_NEAR(tr.At(4.0).yaw_deg, 0.0, 1e-9);
  EXPECT_NEAR(tr.At(12.0).yaw_deg, -90.0, 1e-9);
  EXPECT_TRUE(tr.At(12.0).T_world_camera.linear().col(2).head<2>().normalized().isApprox(
      Eigen::Vector2d(1, 0), 1e-9));
  // constant holding height and tilt from the path
  EXPECT_NEAR(tr.At(12.0).position_world_m.z(), 1.1, 1e-12);
  EXPECT_NEAR(tr.At(12.0).tilt_deg, 35.0, 1e-12);
}

}  // namespace
}  // namespace vwc::scenes
