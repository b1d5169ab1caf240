// Ground detection (§3.2, PIPELINE.md steps 1-8) on clouds built in the test.
#include "core/ground_detection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/units.h"
#include "tests/core/floor_frame.h"

namespace vwc::core {
namespace {

Intrinsics Undistorted() {
  Intrinsics K;
  K.k1 = K.k2 = K.k3 = K.p1 = K.p2 = 0;
  return K;
}

GroundDetectionParams Geometric(Method m = MethodNamed("combined")) {
  GroundDetectionParams p;
  p.method = m;
  p.line.mode = WindowMode::kGeometric;
  return p;
}

TEST(Organize, PointsLandOnTheirPixelInDisplayOrientation) {
  const Intrinsics K;  // Phab 2 Pro, with distortion
  SensorFrame f = EmptyFrame(30);
  const Eigen::Vector3d p = 2.0 * PixelRay(K, {40, 100});  // native pixel (40, 100)
  f.points.push_back({float(p.x()), float(p.y()), float(p.z()), 1});
  const OrganizedCloud o = Organize(f.points, K, DisplayRotation::kRot90);
  EXPECT_EQ(o.width_px, 172);   // portrait: 172 columns (§4.4.1)
  EXPECT_EQ(o.height_px, 224);  // x 224 rows
  // clockwise rotation: display (col, row) = (H - 1 - v, u) = (171 - 100, 40)
  const std::size_t px = static_cast<std::size_t>(40) * 172 + 71;
  EXPECT_EQ(o.point[px], 0);
  EXPECT_NEAR(o.z_m[px], 2.0, 1e-6);
}

// Organize as Eq. 4.1-4.3 read, one point at a time: the reference for the vectorised pass.
OrganizedCloud OrganizePointByPoint(const std::vector<PointXYZC>& points, const Intrinsics& K) {
  OrganizedCloud out;
  out.width_px = K.width_px, out.height_px = K.height_px;  // no display rotation
  out.z_m.assign(static_cast<std::size_t>(K.width_px) * K.height_px, NAN);
  out.point.assign(out.z_m.size(), -1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const PointXYZC& p = points[i];
    if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m) || !std::isfinite(p.z_m) || !(p.z_m > 0))
      continue;
    const Eigen::Vector2d d = Distort(K, {p.x_m / p.z_m, p.y_m / p.z_m});
    const double u = std::floor(K.fx_px * d.x() + K.cx_px + 0.5);
    const double v = std::floor(K.fy_px * d.y() + K.cy_px + 0.5);
    // on the image (a NaN projection is not)
    if (!(u >= 0 && v >= 0 && u < K.width_px && v < K.height_px)) continue;
    const std::size_t px = static_cast<std::size_t>(v) * K.width_px + static_cast<std::size_t>(u);
    if (out.point[px] < 0 || p.z_m < out.z_m[px]) {
      out.z_m[px] = p.z_m;
      out.point[px] = static_cast<std::int32_t>(i);
    }
  }
  return out;
}

TEST(Organize, MatchesThePointByPointReprojectionExactly) {
  const Intrinsics K;  // Phab 2 Pro, with distortion
  std::mt19937 rng(3);
  // points in and well beyond the field of view, near and far, and some without a return
  std::uniform_real_distribution<float> lateral(-1.5f, 1.5f), depth(-0.5f, 6.0f);
  std::vector<PointXYZC> points;
  for (int i = 0; i < 20000; ++i) points.push_back({lateral(rng), lateral(rng), depth(rng), 1});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  points.push_back({nan, 0, 1, 1});
  points.push_back({0, inf, 1, 1});
  points.push_back({0, 0, inf, 1});
  points.push_back({0, 0, 0, 1});
  points.push_back({1e30f, 0, 1e-30f, 1});
  // and points on half-pixel borders, where floor(x + 0.5) turns over (up to the round trip)
  for (int u : {0, 1, 111, 223}) {
    const Eigen::Vector3d ray = PixelRay(K, {u - 0.5, 85.5});
    points.push_back({float(ray.x()), float(ray.y()), float(ray.z()), 1});
  }
  const OrganizedCloud fast = Organize(points, K, DisplayRotation::kRot0);
  const OrganizedCloud reference = OrganizePointByPoint(points, K);
  EXPECT_EQ(fast.point, reference.point);
  // the same depths, NaN where no point landed
  ASSERT_EQ(fast.z_m.size(), reference.z_m.size());
  for (std::size_t px = 0; px < fast.z_m.size(); ++px)
    ASSERT_TRUE(fast.z_m[px] == reference.z_m[px] ||
                (std::isnan(fast.z_m[px]) && std::isnan(reference.z_m[px])))
        << "pixel " << px;
}

TEST(VDisparity, IndexFollowsListing4_2) {
  const VDisparityParams vd;
  EXPECT_EQ(DisparityIndex(0.2f, vd), 255);  // d = 0.2 / 0.2 = 1 -> 255
  EXPECT_EQ(DisparityIndex(1.0f, vd), 51);   // floor(0.2 * 255) = 51
  EXPECT_EQ(DisparityIndex(0.19f, vd), -1);  // closer than 0.2 m is skipped (§4.4.1)
  EXPECT_EQ(DisparityIndex(std::numeric_limits<float>::quiet_NaN(), vd), -1);
}

// The map's per-pixel index (computed in a vectorised pass) is DisparityIndex of every pixel,
// over a sweep of depths and the values that are skipped.
TEST(VDisparity, MapIndexIsDisparityIndexOfEveryPixel) {
  const VDisparityParams vd;
  OrganizedCloud o;
  o.height_px = 1;
  for (float z = 0.0f; z < 12.0f; z += 0.0137f) o.z_m.push_back(z);
  for (float z : {0.19999999f, 0.2f, 0.20000001f, -1.0f, std::numeric_limits<float>::infinity(),
                  std::numeric_limits<float>::quiet_NaN()})
    o.z_m.push_back(z);
  o.width_px = static_cast<int>(o.z_m.size());
  o.point.assign(o.z_m.size(), 0);
  const VDisparityMap map = ComputeVDisparity(o, vd);
  for (std::size_t px = 0; px < o.z_m.size(); ++px)
    EXPECT_EQ(map.index[px], DisparityIndex(o.z_m[px], vd)) << o.z_m[px];
}

TEST(VDisparity, CountsSaturateInsteadOfWrapping) {
  OrganizedCloud o;
  o.width_px = 300;  // 300 equal depths in one row: more than a uchar holds
  o.height_px = 1;
  o.z_m.assign(300, 1.0f);
  o.point.assign(300, 0);
  const VDisparityMap map = ComputeVDisparity(o, {});
  EXPECT_EQ(map.At(0, 51), 255);  // saturated at 255 (PIPELINE.md step 2), not 300 % 256 = 44
}

// The log scaling (LineSearchParams::scaling): 255 ln(1 + c) / ln(1 + c_max), so that a sparse
// floor's counts of a few reach Canny; raw leaves the counts as they are.
TEST(VDisparity, LogScalingStretchesSmallCountsToTheImageMaximum) {
  VDisparityMap map;
  map.rows = 1, map.bins = 4;
  map.counts = {0, 1, 4, 13};  // 13: carpet_far's largest cell before calibration (issue 11)
  EXPECT_EQ(ScaledCounts(map, CountScaling::kRaw), map.counts);
  const std::vector<std::uint8_t> log = ScaledCounts(map, CountScaling::kLog);
  EXPECT_EQ(log[0], 0);    // empty stays empty
  EXPECT_EQ(log[1], 67);   // 255 ln 2 / ln 14 = 66.97
  EXPECT_EQ(log[2], 156);  // 255 ln 5 / ln 14 = 155.51
  EXPECT_EQ(log[3], 255);  // the maximum
  VDisparityMap empty = map;
  empty.counts.assign(4, 0);
  EXPECT_EQ(ScaledCounts(empty, CountScaling::kLog), empty.counts);  // no division by ln 1
  EXPECT_EQ(CountScalingFromName("log"), CountScaling::kLog);
  EXPECT_EQ(CountScalingName(CountScaling::kRaw), "raw");
  EXPECT_FALSE(CountScalingFromName("sqrt").has_value());
}

// PIPELINE.md step 5: the mask is drawn from every accepted line, so a point on either of two
// lines is a candidate; a point on neither is not.
TEST(DisparityMask, TakesThePointsOfEveryLine) {
  OrganizedCloud o;
  o.width_px = 3, o.height_px = 1;
  o.z_m = {1.0f, 0.5f, 0.25f};  // disparity indices 51, 102 and 204 (Listing 4.2)
  o.point = {0, 1, 2};
  const VDisparityMap map = ComputeVDisparity(o, {});
  // vertical lines x = rho at theta 0: one through index 51, one through 102
  const HoughLine at_51{51, 0, 10}, at_102{102, 0, 9};
  EXPECT_EQ(MaskCandidates(o, map, 3, {at_51}, {}), (std::vector<std::int32_t>{0}));
  EXPECT_EQ(MaskCandidates(o, map, 3, {at_51, at_102}, {}), (std::vector<std::int32_t>{0, 1}));
  EXPECT_TRUE(MaskCandidates(o, map, 3, {}, {}).empty());  // no line, no candidate
}

// Issue 24: the mask is one pass over the pixels with every line's band per row united; it must
// take exactly the points the per-pixel test of Listing 4.3 takes for any line (index within
// +-2 bins of the line's x on the pixel's row, compared in float), in the input's order, for
// random depths, holes and lines that cross, leave the map or sit exactly on a bin.
TEST(DisparityMask, OnePassEqualsTheUnionOfEveryLinesMask) {
  std::mt19937 rng(24);
  std::uniform_real_distribution<float> depth_m(0.2f, 6.0f), unit(0.0f, 1.0f);
  OrganizedCloud o;
  o.width_px = 40, o.height_px = 60;
  std::int32_t points = 0;
  for (int px = 0; px < o.width_px * o.height_px; ++px) {
    const bool hole = unit(rng) < 0.2f;  // a fifth of the pixels without a point
    o.z_m.push_back(hole ? NAN : depth_m(rng));
    o.point.push_back(hole ? -1 : points++);
  }
  const VDisparityMap map = ComputeVDisparity(o, {});
  std::uniform_real_distribution<double> rho(-50, 300), theta(150, 179.9);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<HoughLine> lines;
    for (int k = 0; k < 1 + trial % 16; ++k) lines.push_back({rho(rng), theta(rng), 1});
    lines.push_back({102.0, 0.0, 1});  // a vertical line exactly on bin 102
    std::vector<std::uint8_t> any(static_cast<std::size_t>(points), 0);
    for (const HoughLine& line : lines)
      for (int px = 0; px < o.width_px * o.height_px; ++px) {
        const double x = line.XAtRow(px / o.width_px);
        const int index = map.index[px];
        const bool in =
            index >= 0 && index >= static_cast<float>(x - 2) && index <= static_cast<float>(x + 2);
        if (in && o.point[px] >= 0) any[o.point[px]] = 1;
      }
    std::vector<std::int32_t> expected;
    for (std::int32_t i = 0; i < points; ++i)
      if (any[i]) expected.push_back(i);
    EXPECT_EQ(MaskCandidates(o, map, points, lines, {}), expected) << trial;
  }
}

// The v-disparity of a known floor gives its line at the angle predicted by the geometry.
TEST(FloorLine, SyntheticFloorGivesThePredictedTheta) {
  const Intrinsics K = Undistorted();
  for (double tilt : {20.0, 35.0, 50.0}) {
    const double h = 1.0;
    const GroundDetectionResult r = DetectGround(FloorFrame(h, tilt, K), Geometric());
    ASSERT_TRUE(r.line.chosen.has_value()) << tilt;
    // x = a y + b with a = 0.2 * 255 cos p / (f h); theta = 180 - atan(a) (PIPELINE.md step 3)
    const double a = 0.2 * 255 * std::cos(tilt * kDegToRad) / (K.fx_px * h);
    EXPECT_NEAR(r.line.chosen->theta_deg, 180.0 - std::atan(a) / kDegToRad, 0.75) << tilt;
  }
}

TEST(FloorLine, ThesisWindowFollowsEquation3_1) {
  LineSearchParams p;  // thesis mode, k = 0.1478, d = 163.223 (§3.1)
  const LineWindow w = ComputeLineWindow(30, Intrinsics{}, DisplayRotation::kRot90, 224, p, {});
  EXPECT_NEAR(w.theta_min_deg, 0.1478 * 30 + 163.223 - 1, 1e-9);  // Eq. 3.1 - 1 deg
  EXPECT_NEAR(w.theta_max_deg, 0.1478 * 30 + 163.223 + 1, 1e-9);  // Eq. 3.1 + 1 deg
}

TEST(GroundDetection, FloorsFrom0_8To1_3MetresAreAccepted) {
  for (double h : {0.8, 1.0, 1.3}) {
    const SensorFrame f = FloorFrame(h, 35);
    const GroundDetectionResult r = DetectGround(f, Geometric());
    EXPECT_EQ(r.plane.verdict, PlaneVerdict::kAccepted) << h << " " << VerdictName(r.plane.verdict);
    EXPECT_NEAR(r.plane.height_m, h, 0.01) << h;  // the plane found is the one built
    int floor = 0;
    for (PointLabel l : r.labels) floor += l == PointLabel::kFloor;
    EXPECT_EQ(floor, static_cast<int>(f.points.size())) << h;  // a bare floor is all floor
  }
}

TEST(GroundDetection, FloorsAt0_5And1_6MetresAreRejected) {
  for (double h : {0.5, 1.6}) {
    // the combined method: the line falls outside the 0.8-1.3 m border crossings
    const GroundDetectionResult combined = DetectGround(FloorFrame(h, 35), Geometric());
    EXPECT_NE(combined.plane.verdict, PlaneVerdict::kAccepted) << h;
    // RANSAC alone finds the plane and rejects it by its height (Y filter off for 0.5 m)
    GroundDetectionParams p = Geometric(MethodNamed("ransac"));
    p.ransac.y_filter_m = 0.0;
    const GroundDetectionResult ransac = DetectGround(FloorFrame(h, 35), p);
    EXPECT_EQ(ransac.plane.verdict, PlaneVerdict::kOutsideHeight) << h;
    for (PointLabel l : ransac.labels) ASSERT_EQ(l, PointLabel::kObstacle);  // no floor, Fig. 3.1
  }
}

TEST(GroundDetection, WallDominatedCloudFailsTheDominantYTest) {
  SensorFrame f = EmptyFrame(10);
  const Eigen::Matrix3d R = PortraitCamera(10);
  // a wall 1.5 m ahead (world y = 1.5), from the floor up, seen by RANSAC alone
  for (double x = -1.0; x <= 1.0; x += 0.02)
    for (double z = -1.2; z <= -0.55; z += 0.02) {
      const Eigen::Vector3d p = R.transpose() * Eigen::Vector3d(x, 1.5, z);
      f.points.push_back({float(p.x()), float(p.y()), float(p.z()), 1});
    }
  const GroundDetectionResult r = DetectGround(f, Geometric(MethodNamed("ransac")));
  EXPECT_EQ(r.plane.verdict, PlaneVerdict::kNotDominantY) << VerdictName(r.plane.verdict);
}

TEST(GroundDetection, UnderThirtyPercentInliersIsRejected) {
  SensorFrame f = FloorFrame(1.0, 35, Intrinsics{}, 2.0);
  const int floor_points = static_cast<int>(f.points.size());
  // three scattered points for every floor point: the floor holds 25 % < 30 % (§3.2.2); they
  // lie between the floor and the Y filter, in the gravity frame, so RANSAC sees them all
  const Eigen::Matrix3d R_camera_gl = RotationGlCamera(f).transpose();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(-1.5, 1.5), y(-0.9, -0.6), z(-3.0, -0.8);
  for (int i = 0; i < 3 * floor_points; ++i) {
    const Eigen::Vector3d p = R_camera_gl * Eigen::Vector3d(x(rng), y(rng), z(rng));
    f.points.push_back({float(p.x()), float(p.y()), float(p.z()), 1});
  }
  const GroundDetectionResult r = DetectGround(f, Geometric(MethodNamed("ransac")));
  EXPECT_EQ(r.plane.verdict, PlaneVerdict::kTooFewInliers) << VerdictName(r.plane.verdict);
}

TEST(GroundDetection, NoLineMeansEveryPointIsAnObstacle) {
  SensorFrame f = EmptyFrame(35);
  // a few points straight ahead at one depth: no floor line in the window
  for (int i = 0; i < 50; ++i) f.points.push_back({0.01f * i, 0.0f, 2.0f, 1});
  const GroundDetectionResult r = DetectGround(f, Geometric());
  EXPECT_EQ(r.plane.verdict, PlaneVerdict::kNoLine);
  for (PointLabel l : r.labels) EXPECT_EQ(l, PointLabel::kObstacle);  // Fig. 3.1
  EXPECT_EQ(r.obstacles_gl.size(), f.points.size());
}

TEST(GroundDetection, DegenerateCloudsGiveAReasonAndNoCrash) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (Method m : {MethodNamed("combined"), MethodNamed("vdisparity"), MethodNamed("ransac")}) {
    SensorFrame empty = EmptyFrame(35);
    const GroundDetectionResult r0 = DetectGround(empty, Geometric(m));
    EXPECT_NE(r0.plane.verdict, PlaneVerdict::kAccepted) << MethodName(m);
    EXPECT_TRUE(r0.labels.empty());
    SensorFrame bad = EmptyFrame(35);
    bad.points = {{nan, 0, 1, 1}, {0, inf, 1, 1}, {0, 0, -1, 1}, {0.1f, 0.9f, 1.5f, 1}};
    const GroundDetectionResult r1 = DetectGround(bad, Geometric(m));
    EXPECT_NE(r1.plane.verdict, PlaneVerdict::kAccepted) << MethodName(m);
    ASSERT_EQ(r1.labels.size(), 4u);                 // one label per input point
    EXPECT_EQ(r1.labels[0], PointLabel::kNoReturn);  // NaN
    EXPECT_EQ(r1.labels[1], PointLabel::kNoReturn);  // inf
    EXPECT_EQ(r1.labels[2], PointLabel::kNoReturn);  // behind the camera
    EXPECT_EQ(r1.labels[3], PointLabel::kObstacle);  // the single valid point
  }
}

TEST(GroundDetection, MethodNamesRoundTrip) {
  for (Method m : {MethodNamed("combined"), MethodNamed("vdisparity"), MethodNamed("ransac")})
    EXPECT_EQ(MethodFromName(MethodName(m)), m);
  EXPECT_FALSE(MethodFromName("hough").has_value());
}

TEST(GroundDetection, GravityOnlyFrameMatchesThePosedFrame) {
  SensorFrame f = FloorFrame(1.1, 40);
  const Eigen::Matrix3d with_pose = RotationGlCamera(f);
  f.has_pose = false;
  const Eigen::Matrix3d from_gravity = RotationGlCamera(f);
  // facing world +y is facing -z_G: both frames agree when the heading is the camera's own
  EXPECT_LT((with_pose - from_gravity).norm(), 1e-9);
}

TEST(SharedStages, VerdictNamesTheFirstFailedCheckInTheOrderOf433) {
  // §4.3.3: level (dominant y), then the height, then the inliers
  EXPECT_EQ(VerdictOf(true, true, true), PlaneVerdict::kAccepted);
  EXPECT_EQ(VerdictOf(false, false, false), PlaneVerdict::kNotDominantY);
  EXPECT_EQ(VerdictOf(true, false, false), PlaneVerdict::kOutsideHeight);
  EXPECT_EQ(VerdictOf(true, true, false), PlaneVerdict::kTooFewInliers);
}

TEST(SharedStages, GravityFrameSampleStridesAndFiltersByHeight) {
  // ten points at heights y = 0, -0.1, ..., -0.9 m (the identity: camera = gravity frame)
  std::vector<PointXYZC> points;
  std::vector<std::int32_t> indices;
  for (int i = 0; i < 10; ++i) {
    points.push_back({0, static_cast<float>(-0.1 * i), 1});
    indices.push_back(i);
  }
  const Eigen::Matrix3f R = Eigen::Matrix3f::Identity();
  // at most 5 points: every second one (stride ceil(10 / 5) = 2); 0 or less: all ten
  EXPECT_EQ(GravityFrameSample(points, indices, R, 5).size(), 5u);
  EXPECT_EQ(GravityFrameSample(points, indices, R, 0).size(), 10u);
  // the Y filter keeps those lower than -0.5 m: -0.6 to -0.9 m, four points
  const std::vector<Eigen::Vector3f> low = GravityFrameSample(points, indices, R, 0, -0.5);
  ASSERT_EQ(low.size(), 4u);
  EXPECT_FLOAT_EQ(low.front().y(), -0.6f);  // the first of them, point 6
}

TEST(SharedStages, FitUpPlaneTurnsTheNormalUpAndNeedsThreePoints) {
  // a level floor 1.2 m below the device, its points in a 1 m grid
  std::vector<Eigen::Vector3f> floor;
  for (int i = 0; i < 10; ++i)
    for (int k = 0; k < 10; ++k) floor.emplace_back(0.1f * i, -1.2f, 0.1f * k);
  const std::optional<UpPlane> fit = FitUpPlane(floor, 0.03, 200);
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(fit->coefficients.y(), 1.0, 1e-5);  // the unit normal, pointing up
  EXPECT_NEAR(fit->coefficients.w(), 1.2, 1e-5);  // n.p + d = 0: d is the height below
  EXPECT_EQ(fit->inliers, 100);                   // every point lies on it
  EXPECT_FALSE(FitUpPlane({floor[0], floor[1]}, 0.03, 200).has_value());  // two points: none
}

TEST(SharedStages, InsideWindowChecksTheAngleAndBothBorderCrossings) {
  // a vertical line x = 100 over 100 rows (theta 0: x cos 0 + y sin 0 = rho)
  const HoughLine line{100, 0, 50};
  LineWindow w;
  w.theta_min_deg = -1;
  w.theta_max_deg = 1;
  w.top_min = 90;
  w.top_max = 110;
  w.bottom_min = 90;
  w.bottom_max = 110;
  EXPECT_TRUE(InsideWindow(line, w, 100));  // crosses the top and bottom rows at 100
  LineWindow steep = w;
  steep.theta_min_deg = 10, steep.theta_max_deg = 20;
  EXPECT_FALSE(InsideWindow(line, steep, 100));  // the angle is outside 10-20 deg
  LineWindow low = w;
  low.bottom_min = 120, low.bottom_max = 130;
  EXPECT_FALSE(InsideWindow(line, low, 100));  // the bottom crossing is outside 120-130
}

}  // namespace
}  // namespace vwc::core
