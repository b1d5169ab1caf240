// The adaptive floor detector (core/adaptive_ground.h) on clouds built in the test: horizontal
// patches seen by a ray per pixel of an undistorted Phab 2 Pro camera.
#include "core/adaptive_ground.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/ground_detection.h"
#include "core/units.h"

namespace vwc::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A horizontal rectangle `depth_m` below the camera, over x (right) and y (ahead) in metres.
struct Patch {
  double depth_m = 1.0;
  double x_min = -kInf, x_max = kInf, y_min = -kInf, y_max = kInf;
};

// Camera axes in the z-up world for a device in portrait facing +y, pitched down by tilt and
// turned by roll about the optical axis (core/frames.h: x_C = down, y_C = left when upright).
Eigen::Matrix3d Camera(double tilt_deg, double roll_deg) {
  const double p = tilt_deg * kDegToRad, q = roll_deg * kDegToRad;
  const Eigen::Vector3d forward(0, std::cos(p), -std::sin(p)), right(1, 0, 0);
  const Eigen::Vector3d down = forward.cross(right);
  const Eigen::Vector3d down_r = std::cos(q) * down + std::sin(q) * right;
  const Eigen::Vector3d right_r = std::cos(q) * right - std::sin(q) * down;
  Eigen::Matrix3d R;
  R << down_r, -right_r, forward;
  return R;
}

Intrinsics Undistorted() {
  Intrinsics K;
  K.k1 = K.k2 = K.k3 = K.p1 = K.p2 = 0;
  return K;
}

// The frame of a device at `height_up_m` in the world (pose), every pixel's ray on the nearest
// patch within 6 m (the range of the simulated sensor).
SensorFrame Frame(const std::vector<Patch>& patches, double tilt_deg, double roll_deg = 0,
                  double height_up_m = 0) {
  const Intrinsics K = Undistorted();
  const Eigen::Matrix3d R = Camera(tilt_deg, roll_deg);
  SensorFrame f;
  f.intrinsics = K;
  f.display_rotation = DisplayRotation::kRot90;
  f.T_world_device.topLeftCorner<3, 3>() = R * RotationDeviceCamera().transpose();
  f.T_world_device(2, 3) = height_up_m;
  f.gravity_camera = R.transpose() * Eigen::Vector3d(0, 0, -9.81);
  for (int v = 0; v < K.height_px; ++v)
    for (int u = 0; u < K.width_px; ++u) {
      const Eigen::Vector3d ray = PixelRay(K, {u, v});
      const Eigen::Vector3d w = R * ray;
      double best = kInf;
      for (const Patch& patch : patches) {
        if (w.z() >= 0) continue;
        const double s = patch.depth_m / -w.z();
        const Eigen::Vector3d hit = s * w;
        if (hit.x() < patch.x_min || hit.x() > patch.x_max || hit.y() < patch.y_min ||
            hit.y() > patch.y_max || hit.norm() > 6.0)
          continue;
        best = std::min(best, s);
      }
      if (best == kInf) continue;
      const Eigen::Vector3d p = best * ray;
      f.points.push_back({float(p.x()), float(p.y()), float(p.z()), 1.0f});
    }
  return f;
}

GroundDetectionParams Adaptive() {
  GroundDetectionParams p;
  p.method = MethodNamed("adaptive");
  return p;
}

// Points labelled floor whose height below the camera is `depth_m` (within 1 cm), and all of
// the points at that height, in the gravity frame of the result.
std::pair<int, int> FloorAt(const SensorFrame& f, const GroundDetectionResult& r, double depth_m) {
  int labelled = 0, total = 0;
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    const Eigen::Vector3d q =
        r.R_gl_camera * Eigen::Vector3d(f.points[i].x_m, f.points[i].y_m, f.points[i].z_m);
    if (std::abs(q.y() + depth_m) > 0.01) continue;
    ++total;
    labelled += r.labels[i] == PointLabel::kFloor;
  }
  return {labelled, total};
}

TEST(AdaptiveGround, NameRoundTrips) {
  EXPECT_EQ(MethodName(MethodNamed("adaptive")), "adaptive");
  EXPECT_EQ(MethodFromName("adaptive"), MethodNamed("adaptive"));
}

// 0.4 m and 2.2 m are outside the thesis's 0.8-1.3 m gate (§3.1) and inside the 0.3-2.5.
TEST(AdaptiveGround, FindsAFloorOutsideTheThesisGate) {
  for (double h : {0.4, 2.2}) {
    const SensorFrame f = Frame({{h}}, 40);
    const GroundDetectionResult r = DetectGround(f, Adaptive());
    ASSERT_EQ(r.plane.verdict, PlaneVerdict::kAccepted) << h;
    EXPECT_NEAR(r.plane.height_m, h, 0.01) << h;  // exact cloud: the plane itself
    const auto [labelled, total] = FloorAt(f, r, h);
    EXPECT_EQ(labelled, total) << h;  // every floor point is floor
    EXPECT_GT(total, 1000) << h;      // and the floor fills much of the image
    // the thesis's combined method rejects the same floor (outside 0.8-1.3 m)
    GroundDetectionParams thesis;
    thesis.line.mode = WindowMode::kGeometric;
    EXPECT_NE(DetectGround(f, thesis).plane.verdict, PlaneVerdict::kAccepted) << h;
  }
}

// A device rolled by 25 deg: after the roll compensation the floor line is straight and found by
// the line search (not only by the fallback fit).
TEST(AdaptiveGround, FindsARolledDevicesFloorByItsLine) {
  const SensorFrame f = Frame({{1.0}}, 35, 25);
  const GroundDetectionResult r = DetectGround(f, Adaptive());
  ASSERT_EQ(r.plane.verdict, PlaneVerdict::kAccepted);
  EXPECT_TRUE(r.line.chosen.has_value());  // the de-rolled v-disparity holds the floor line
  EXPECT_GT(r.candidates.size(), f.points.size() / 2);  // most points are on that line
  EXPECT_NEAR(r.plane.height_m, 1.0, 0.01);             // the floor 1.0 m below
  const auto [labelled, total] = FloorAt(f, r, 1.0);
  EXPECT_EQ(labelled, total);
}

// A desk top 0.45 m below the camera in front of a floor 1.2 m below: the floor is chosen
// whether the desk covers more of the image than the floor or less (the lowest large plane).
TEST(AdaptiveGround, ChoosesTheFloorUnderADesk) {
  const Patch floor{1.2};
  const Patch large_desk{0.45, -1.5, 1.5, 0.3, 3.0};  // most of the view
  const Patch small_desk{0.45, -0.3, 0.3, 1.0, 1.6};  // a small table
  for (const Patch& desk : {large_desk, small_desk}) {
    const SensorFrame f = Frame({floor, desk}, 40);
    const GroundDetectionResult r = DetectGround(f, Adaptive());
    ASSERT_EQ(r.plane.verdict, PlaneVerdict::kAccepted);
    EXPECT_NEAR(r.plane.height_m, 1.2, 0.01);  // the floor, not the desk at 0.45 m
    const auto [desk_floor, desk_total] = FloorAt(f, r, 0.45);
    EXPECT_GT(desk_total, 100);  // the desk is seen
    EXPECT_EQ(desk_floor, 0);    // and none of it is floor
  }
  // the large desk really is the largest plane: more desk points than floor points
  const SensorFrame f = Frame({floor, large_desk}, 40);
  const GroundDetectionResult r = DetectGround(f, Adaptive());
  EXPECT_GT(FloorAt(f, r, 0.45).second, FloorAt(f, r, 1.2).second);
}

// The tracked plane moves with the pose: the device 0.3 m higher sees it 0.3 m further down.
TEST(FloorTracker, CarriesThePlaneWithThePose) {
  MethodState state;  // the sequence's: the adaptive method keeps its FloorTracker there
  const FloorTracker& tracker = state.Get<FloorTracker>();
  const SensorFrame f0 = Frame({{1.0}}, 40);
  DetectGround(f0, Adaptive(), &state);
  ASSERT_TRUE(tracker.HasPlane());
  const SensorFrame lifted = Frame({}, 40, 0, 0.3);  // no points; only the pose counts here
  const std::optional<Eigen::Vector4f> p = tracker.Predict(lifted);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->w(), 1.3, 1e-3);  // 1.0 m + 0.3 m of pose translation
}

// An empty frame keeps the tracked plane; a floor a stair riser lower replaces it; frames
// without support beyond max_coast_frames drop it.
TEST(FloorTracker, KeepsThePlaneThroughAnEmptyFrameAndDropsItOnAStep) {
  MethodState state;  // the sequence's: the adaptive method keeps its FloorTracker there
  const FloorTracker& tracker = state.Get<FloorTracker>();
  const GroundDetectionParams p = Adaptive();
  DetectGround(Frame({{1.0}}, 40), p, &state);
  // an empty frame: the plane is kept (coasted), and reported as the frame's floor
  const GroundDetectionResult empty = DetectGround(Frame({}, 40), p, &state);
  EXPECT_TRUE(tracker.HasPlane());
  EXPECT_EQ(tracker.CoastedFrames(), 1);
  EXPECT_EQ(empty.plane.verdict, PlaneVerdict::kAccepted);
  EXPECT_NEAR(empty.plane.height_m, 1.0, 0.01);
  // the floor steps down by a stair riser (0.17 m, a typical step): the new floor, not the old
  const SensorFrame stepped = Frame({{1.17}}, 40);
  const GroundDetectionResult r = DetectGround(stepped, p, &state);
  EXPECT_NEAR(r.plane.height_m, 1.17, 0.01);
  EXPECT_NEAR(tracker.Predict(stepped)->w(), 1.17, 0.01);
  EXPECT_EQ(tracker.CoastedFrames(), 0);
  // max_coast_frames empty frames keep it, one more drops it (no stale plane)
  for (int i = 0; i < p.adaptive.max_coast_frames; ++i) DetectGround(Frame({}, 40), p, &state);
  EXPECT_TRUE(tracker.HasPlane());
  DetectGround(Frame({}, 40), p, &state);
  EXPECT_FALSE(tracker.HasPlane());
}

// Standing before a flight of stairs up (stairs_up): the tracked floor is a strip before the
// first step, and the step's tread, a riser higher (0.17 m, a typical step), covers more of the
// view. The floor stays the floor, and none of the tread is (RANSAC alone takes a plane tilted
// between the two: 1.147 m, half the tread floor).
TEST(FloorTracker, KeepsTheFloorStripBeforeAStepUp) {
  MethodState state;  // the sequence's: the adaptive method keeps its FloorTracker there
  const GroundDetectionParams p = Adaptive();
  DetectGround(Frame({{1.1}}, 40), p, &state);  // the floor, seen whole
  const Patch floor{1.1};
  const Patch tread{0.93, -kInf, kInf, 1.05, kInf};  // from 1.05 m ahead
  const SensorFrame f = Frame({tread, floor}, 40);
  const GroundDetectionResult r = DetectGround(f, p, &state);
  ASSERT_EQ(r.plane.verdict, PlaneVerdict::kAccepted);
  EXPECT_NEAR(r.plane.height_m, 1.1, 0.01);  // the floor the user stands on
  const auto [tread_floor, tread_total] = FloorAt(f, r, 0.93);
  const auto [strip_floor, strip_total] = FloorAt(f, r, 1.1);
  EXPECT_GT(tread_total, strip_total);  // the tread is the largest plane
  EXPECT_GT(strip_total, 0);            // and the strip is seen
  EXPECT_EQ(tread_floor, 0);            // none of the tread is floor
  EXPECT_EQ(strip_floor, strip_total);  // all of the strip is
}

TEST(AdaptiveGround, SameFramesGiveTheSameResult) {
  const std::vector<SensorFrame> frames = {Frame({{1.2}, {0.45, -0.3, 0.3, 1.0, 1.6}}, 40, 10),
                                           Frame({}, 40), Frame({{1.1}}, 30, -15)};
  auto run = [&frames] {
    MethodState state;
    std::vector<GroundDetectionResult> out;
    for (const SensorFrame& f : frames) out.push_back(DetectGround(f, Adaptive(), &state));
    return out;
  };
  const std::vector<GroundDetectionResult> a = run(), b = run();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(a[i].labels, b[i].labels) << i;
    EXPECT_EQ(a[i].plane.coefficients, b[i].plane.coefficients) << i;
  }
}

}  // namespace
}  // namespace vwc::core
