#include "core/hazard.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>

namespace vwc::core {
namespace {

constexpr double kHeightM = 1.1;  // the library's holding height (scenes/library/stairs_down.yaml)
constexpr double kTiltDeg = 35;   // and tilt

// A pinhole camera of the Phab 2 Pro's size without distortion.
Intrinsics Pinhole() {
  Intrinsics K;
  K.k1 = K.k2 = K.k3 = K.p1 = K.p2 = 0;
  return K;
}

// R_gl_camera of a camera looking along -z_G, tilted down by tilt_deg: columns x_C (right),
// y_C (down), z_C (forward) in the OpenGL world (core/frames.h).
Eigen::Matrix3d Tilted(double tilt_deg) {
  const double t = tilt_deg * std::numbers::pi / 180;
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(1, 0, 0);
  R.col(1) = Eigen::Vector3d(0, -std::cos(t), std::sin(t));
  R.col(2) = Eigen::Vector3d(0, -std::sin(t), -std::cos(t));
  return R;
}

// A world that varies only ahead of the device: the ground's height (relative to the floor, NaN
// where nothing is) at a forward distance, and whether a pixel's return there comes back.
struct Corridor {
  std::function<double(double)> ground_m;  // height of the surface at forward distance f
  std::function<bool(double, int)> returns = [](double, int) { return true; };  // f, pixel index
  bool dithered = false;  // each pixel's march starts up to one step later (no 1 cm aliasing)
};

// A fixed pseudo-random fraction in [0, 1) per pixel: Knuth's multiplicative hash of the pixel
// index, in thousandths.
double Dither(int pixel) { return (static_cast<std::uint32_t>(pixel) * 2654435761u) % 1000u / 1e3; }

// Whether a pixel returns when a surface returns only at `rate`: a fixed pseudo-random choice.
bool Sparse(int pixel, double rate) { return Dither(pixel) < rate; }

// Every pixel's return, marched along its ray in 1 cm steps until it passes under the ground.
SensorFrame Render(const Corridor& world, double tilt_deg = kTiltDeg) {
  SensorFrame frame;
  frame.intrinsics = Pinhole();
  const Eigen::Matrix3d R = Tilted(tilt_deg);
  for (int v = 0; v < frame.intrinsics.height_px; ++v)
    for (int u = 0; u < frame.intrinsics.width_px; ++u) {
      const Eigen::Vector3d ray = PixelRay(frame.intrinsics, Eigen::Vector2d(u, v));
      const Eigen::Vector3d dir = R * ray;  // p_G = t dir, p_C = t ray
      if (dir.y() >= 0) continue;
      const int pixel = v * frame.intrinsics.width_px + u;
      const double start = world.dithered ? 0.01 * Dither(pixel) : 0.0;
      for (double t = 0.05 + start; t < 6; t += 0.01) {
        const double f = -t * dir.z(), y = kHeightM + t * dir.y();  // above the floor
        const double g = world.ground_m(f);
        if (std::isnan(g) ? y < -10 : y > g) continue;
        if (!std::isnan(g) && world.returns(f, pixel)) {
          const Eigen::Vector3d p = t * ray;
          frame.points.push_back({float(p.x()), float(p.y()), float(p.z()), 1.0f});
        }
        break;
      }
    }
  return frame;
}

// What a method found: the floor plane kHeightM below the device, accepted.
GroundDetectionResult FloorFound(double tilt_deg = kTiltDeg) {
  GroundDetectionResult g;
  g.R_gl_camera = Tilted(tilt_deg);
  g.plane.verdict = PlaneVerdict::kAccepted;
  g.plane.coefficients = Eigen::Vector4f(0, 1, 0, static_cast<float>(kHeightM));
  return g;
}

TEST(HazardDetection, FlatFloorIsNoHazard) {
  const SensorFrame frame = Render({[](double) { return 0.0; }});
  EXPECT_FALSE(DetectHazard(frame, FloorFound()).Present());
}

TEST(HazardDetection, ReportsTheDropWhereTheFloorEnds) {
  // the floor ends 2.0 m ahead; beyond, a level 0.5 m lower
  const SensorFrame frame = Render({[](double f) { return f < 2.0 ? 0.0 : -0.5; }});
  const Hazard h = DetectHazard(frame, FloorFound());
  EXPECT_EQ(h.kind, HazardKind::kDrop);
  EXPECT_NEAR(h.distance_m, 2.0, 0.1);  // the edge, to one 0.1 m bin (HazardParams::bin_m)
  EXPECT_NEAR(h.drop_m, 0.5, 0.1);      // the returns beyond lie 0.5 m below the plane
  EXPECT_NEAR(h.bearing_deg, 0, 2);     // straight ahead: the corridor is the same across
  EXPECT_GE(h.confidence, HazardParams{}.min_confidence);
  // the sound's place: on the floor plane (y = -1.1 m), 2 m ahead (-z)
  EXPECT_NEAR(h.position_gl.y(), -kHeightM, 1e-4);
  EXPECT_NEAR(h.position_gl.z(), -h.distance_m, 1e-3);
}

TEST(HazardDetection, FloorLabelledWithoutAPlaneGetsItsOwn) {
  // a method that labels floor and fits no plane (v-disparity alone): the floor ending 2.0 m
  // ahead, a level 0.5 m lower beyond. Its floor labels include low clutter (every 5th floor
  // return lifted 0.3 m, which would lift a plain least-squares plane by 6 cm) and returns that are
  // no points at all (NaN): the trimmed fit follows neither
  SensorFrame frame = Render({[](double f) { return f < 2.0 ? 0.0 : -0.5; }});
  GroundDetectionResult ground = FloorFound();
  ground.plane.coefficients = std::nullopt;  // no plane of its own
  const Eigen::Matrix3d R = ground.R_gl_camera;
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    PointXYZC& q = frame.points[i];
    const double height_m = kHeightM + (R * Eigen::Vector3d(q.x_m, q.y_m, q.z_m)).y();
    ground.labels.push_back(std::abs(height_m) < 0.05 ? PointLabel::kFloor : PointLabel::kObstacle);
    if (ground.labels.back() != PointLabel::kFloor || i % 5 != 0) continue;
    const Eigen::Vector3d lifted = R.transpose() * Eigen::Vector3d(0, 0.3, 0);
    q.x_m += float(lifted.x()), q.y_m += float(lifted.y()), q.z_m += float(lifted.z());
  }
  for (int i = 0; i < 50; ++i) {
    frame.points.push_back({NAN, NAN, NAN, 1.0f});
    ground.labels.push_back(PointLabel::kFloor);
  }
  const Hazard h = DetectHazard(frame, ground);
  EXPECT_EQ(h.kind, HazardKind::kDrop);
  EXPECT_NEAR(h.distance_m, 2.0, 0.1);  // as with the floor plane given (the test above)
  // the sound's place on the fitted plane: within a centimetre of the floor 1.1 m below
  EXPECT_NEAR(h.position_gl.y(), -kHeightM, 0.01);
}

TEST(HazardDetection, ReportsAGapWhenNothingReturnsBeyondTheEdge) {
  // a platform's edge 2.0 m ahead over nothing in range
  const SensorFrame frame = Render({[](double f) { return f < 2.0 ? 0.0 : NAN; }});
  const Hazard h = DetectHazard(frame, FloorFound());
  EXPECT_EQ(h.kind, HazardKind::kUnknownGap);
  EXPECT_NEAR(h.distance_m, 2.0, 0.1);  // to one bin
}

TEST(HazardDetection, DarkPatchTheFloorResumesAfterIsNoHazard) {
  // no returns from 1.5 to 2.0 m (a black rug), the floor again beyond
  Corridor rug{[](double) { return 0.0; }, [](double f, int) { return f < 1.5 || f > 2.0; }};
  EXPECT_FALSE(DetectHazard(Render(rug), FloorFound()).Present());
}

TEST(HazardDetection, StairsUpAreAStepUp) {
  // steps of 0.17 x 0.28 m (the library's stairs) from 2.0 m ahead
  const SensorFrame frame = Render({[](double f) {
    if (f < 2.0) return 0.0;
    return 0.17 * std::min(8.0, 1 + std::floor((f - 2.0) / 0.28));
  }});
  const Hazard h = DetectHazard(frame, FloorFound());
  EXPECT_EQ(h.kind, HazardKind::kStepUp);
  EXPECT_NEAR(h.distance_m, 2.0, 0.05);  // the first riser: the nearest return of the first tread
}

TEST(HazardDetection, StairsUpFarAheadAreAStepUpByTheirRisers) {
  // the library's steps (0.17 x 0.28 m) from 2.3 m ahead, seen as from afar: the risers face the
  // sensor and return, the treads' grazing light not at all. The returns then spread evenly over
  // the heights of the flight, without the valleys between levels that the level search needs
  const auto height = [](double f) {
    return f < 2.3 ? 0.0 : 0.17 * std::min(6.0, 1 + std::floor((f - 2.3) / 0.28));
  };
  const auto riser = [](double f) {  // within one march step (< 1 cm) beyond a step's edge
    return f >= 2.3 && std::fmod(f - 2.3, 0.28) < 0.01;
  };
  Corridor stairs{height, [&](double f, int) { return f < 2.3 || riser(f); }, true};
  const Hazard h = DetectHazard(Render(stairs), FloorFound());
  EXPECT_EQ(h.kind, HazardKind::kStepUp);
  EXPECT_NEAR(h.distance_m, 2.3, 0.05);  // the first riser, to one riser column (riser_bin_m)
}

TEST(HazardDetection, ClutterBehindClutterIsNoStairs) {
  // a flat box 0.11 m high at 1.4-1.9 m, floor, and a crate 0.25 m high from 2.15 m: two raised
  // levels a stair's rise apart, but the second begins 0.75 m beyond the first, farther than
  // any stair's going (HazardParams::max_going_m; cluttered_floor's flat_box_1 and crate_2)
  const SensorFrame frame = Render({[](double f) {
    if (f >= 1.4 && f < 1.9) return 0.11;
    if (f >= 2.15 && f < 2.6) return 0.25;
    return 0.0;
  }});
  const Hazard h = DetectHazard(frame, FloorFound());
  EXPECT_NE(h.kind, HazardKind::kStepUp) << "at " << h.distance_m;
}

TEST(HazardDetection, DarkRugWithAFaintFloorBeyondIsNoHazard) {
  // a dark rug from 1.4 m that returns one pixel in 30, and the light floor beyond it from
  // 2.4 m, too far to return more than one in 12: the floor comes back beyond the silent
  // stretch, and the stretch is judged once, where it starts, not again at the end of the range
  Corridor rug{
      [](double) { return 0.0; },
      [](double f, int pixel) { return f < 1.4 || Sparse(pixel, f < 2.4 ? 1.0 / 30 : 1.0 / 12); }};
  const Hazard h = DetectHazard(Render(rug), FloorFound());
  EXPECT_FALSE(h.Present()) << HazardKindName(h.kind) << " at " << h.distance_m;
}

TEST(HazardDetection, RampIsNoHazard) {
  // rising 0.25 m over 3 m from 1.5 m ahead (the library's ramp), level beyond
  const SensorFrame frame =
      Render({[](double f) { return std::clamp((f - 1.5) / 3.0, 0.0, 1.0) * 0.25; }});
  const Hazard h = DetectHazard(frame, FloorFound());
  EXPECT_FALSE(h.Present()) << HazardKindName(h.kind) << " at " << h.distance_m;
}

TEST(HazardDetection, NeedsAnAcceptedPlane) {
  const SensorFrame frame = Render({[](double f) { return f < 2.0 ? 0.0 : -0.5; }});
  GroundDetectionResult none = FloorFound();
  none.plane.verdict = PlaneVerdict::kNoLine;  // no floor line: everything is an obstacle
  EXPECT_FALSE(DetectHazard(frame, none).Present());
}

TEST(HazardDetection, ProfileCountsThePixelsThatShouldSeeTheFloor) {
  const SensorFrame frame = Render({[](double) { return 0.0; }});
  FloorProfile profile;
  DetectHazard(frame, FloorFound(), {}, &profile);
  ASSERT_EQ(profile.expected.size(), 30u);  // 3 m in 0.1 m bins (HazardParams)
  // a flat floor returns everywhere it is expected: floor and expected agree to the ray grid's
  // sampling (every 2nd pixel stands for 4), and nothing lies below or above it
  double expected = 0, floor = 0, other = 0;
  for (std::size_t b = 0; b < profile.expected.size(); ++b)
    expected += profile.expected[b], floor += profile.floor[b],
        other += profile.below[b] + profile.above[b];
  EXPECT_NEAR(floor / expected, 1.0, 0.05);
  EXPECT_EQ(other, 0);
}

TEST(HazardDetection, ExpectedPixelsAreEveryGridRayThatMeetsTheFloorInTheSector) {
  // a camera rolled and turned, a 25-degree sector whose sides cut across the image: its expected
  // profile against every ray of the grid, counted here one by one
  const double roll = 12 * std::numbers::pi / 180;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                            Tilted(40) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  GroundDetectionResult ground = FloorFound();
  ground.R_gl_camera = R;
  HazardParams params;
  params.sector_half_width_deg = 25;
  SensorFrame frame;  // no returns: only the rays
  frame.intrinsics = Pinhole();
  FloorProfile profile;
  DetectHazard(frame, ground, params, &profile);
  // by hand: every 2nd pixel from (1, 1) (ray_stride_px 2) stands for 4; in the sector about the
  // optical axis's heading, meeting the floor kHeightM below within 3 m ahead and 4 m of slant
  const Eigen::Vector2d ahead = Eigen::Vector2d(R(0, 2), R(2, 2)).normalized();
  std::vector<double> expected(30, 0.0);  // 3 m in 0.1 m bins
  for (int v = 1; v < frame.intrinsics.height_px; v += 2)
    for (int u = 1; u < frame.intrinsics.width_px; u += 2) {
      const Eigen::Vector3d g = R * PixelRay(frame.intrinsics, Eigen::Vector2d(u, v));
      const double ground_m = std::hypot(g.x(), g.z()),
                   along = g.x() * ahead.x() + g.z() * ahead.y();
      if (along < std::cos(params.sector_half_width_deg * std::numbers::pi / 180) * ground_m)
        continue;
      if (g.y() >= 0) continue;  // level or rising: it never meets the floor
      const double scale = kHeightM / -g.y(), meet_m = ground_m * scale;
      if (meet_m >= 3 || g.norm() * scale > 4) continue;
      expected[static_cast<int>(meet_m / 0.1)] += 4;
    }
  ASSERT_EQ(profile.expected.size(), expected.size());
  double total = 0;
  for (std::size_t b = 0; b < expected.size(); ++b) {
    // to within two rays of float rounding at a bin's edges (the detector bins in float)
    EXPECT_NEAR(profile.expected[b], expected[b], 8) << "bin " << b;
    total += expected[b];
  }
  EXPECT_GT(total, 1000);  // the sector sees the floor: hundreds of rays
}

}  // namespace
}  // namespace vwc::core
