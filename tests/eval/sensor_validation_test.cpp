// The sensor-validation estimator (eval/sensor_validation.h): known answers on synthetic planes,
// and the real frames decoded to the figures of their README (eval/data/tof/README.md, from the
// shared collection's tools/reproduce_stats.out).
#include "eval/sensor_validation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace vwc::eval {
namespace {

constexpr float kInvalid = std::numeric_limits<float>::quiet_NaN();

// A pinhole camera without distortion, 120 x 96 pixels.
core::Intrinsics Pinhole() {
  core::Intrinsics K;
  K.width_px = 120;
  K.height_px = 96;
  K.fx_px = K.fy_px = 100;
  K.cx_px = 59.5;
  K.cy_px = 47.5;
  K.k1 = K.k2 = K.k3 = K.p1 = K.p2 = 0;
  return K;
}

// A floor height_m below the camera, the optical axis tilt_deg below the horizontal: the depth z
// of each pixel whose ray meets it (camera frame: x right, y down, z forward).
DepthGrid Floor(double height_m, double tilt_deg) {
  DepthGrid g{Pinhole(), {}};
  const double t = tilt_deg * M_PI / 180;
  // the floor's normal, pointing down from the camera: (0, cos t, sin t)
  const Eigen::Vector3d n(0, std::cos(t), std::sin(t));
  for (int v = 0; v < g.intrinsics.height_px; ++v)
    for (int u = 0; u < g.intrinsics.width_px; ++u) {
      const Eigen::Vector3d ray = core::PixelRay(g.intrinsics, {u, v});
      const double along = n.dot(ray);
      g.z_m.push_back(along > 0 ? static_cast<float>(height_m / along) : kInvalid);
    }
  return g;
}

TEST(SensorValidation, PlaneWithKnownGaussianNoiseGivesItsSigmaBack) {
  // a wall head on at 1 m; the noise along z is the perpendicular residual (normal = z)
  const double sigma_m = 0.002;
  DepthGrid g{Pinhole(), {}};
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, sigma_m);
  for (int i = 0; i < 120 * 96; ++i) g.z_m.push_back(static_cast<float>(1.0 + noise(rng)));
  const PlaneMeasurement m = MeasurePlane(g, {0.5, 1.5}, {});
  const DistanceFigures f = FiguresAt(m, 1.0, 0.5);
  ASSERT_TRUE(f.sigma_mm);
  // tolerance: one window's std of n = 225 points has a relative standard error of
  // 1/sqrt(2 (n - 3)) = 0.047; the median of M independent windows, 1.2533 * 0.047 / sqrt(M); the
  // windows overlap (step 8 < 15), so M counts only the 8 x 6 disjoint ones: 0.0085; four
  // standard errors, 3.4 %, plus 0.1 % for the float depths
  const double tolerance = 4 * 1.2533 / std::sqrt(2.0 * (225 - 3)) / std::sqrt(48.0) + 0.001;
  EXPECT_NEAR(*f.sigma_mm / (sigma_m * 1000), 1.0, tolerance);
  // every window of the 120 x 96 image lies on the wall: 11 rows x 14 columns of windows
  EXPECT_EQ(f.patches, 11 * 14);
}

TEST(SensorValidation, FloorWithKnownHolesGivesTheKnownValidFraction) {
  // a floor 1 m below a camera tilted 30 deg down; every 4th pixel of each row is a hole
  DepthGrid g = Floor(1.0, 30.0);
  for (int v = 0; v < 96; ++v)
    for (int u = 0; u < 120; ++u)
      if ((u + v) % 4 == 0) g.z_m[static_cast<std::size_t>(v) * 120 + u] = kInvalid;
  // a box in the way: columns 40..79 of rows 20..49 return half the floor's depth, no holes
  const DepthGrid floor = Floor(1.0, 30.0);
  for (int v = 20; v < 50; ++v)
    for (int u = 40; u < 80; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * 120 + u;
      g.z_m[i] = 0.5f * floor.z_m[i];
    }
  // the box's pixels are out of the floor; each row keeps 1 hole in 4 (40 and 120 are multiples
  // of 4): valid 0.75 in every bin, for both regions
  for (PlaneRegion region : {PlaneRegion::kPlaneLessObstacles, PlaneRegion::kClosedOnPlane}) {
    PlaneEstimatorOptions o;
    o.region = region;
    const PlaneMeasurement m = MeasurePlane(g, {1.0, 1.5, 2.0, 3.0, 5.0}, o);
    ASSERT_TRUE(m.found);
    // the fitted floor is the one built: 1 m below, 30 deg tilt
    EXPECT_NEAR(CameraHeightM(m.plane), 1.0, 1e-4);
    EXPECT_NEAR(CameraTiltDeg(m.plane), 30.0, 1e-3);
    for (double r : {1.25, 1.75, 2.5}) {
      const DistanceFigures f = FiguresAt(m, r, r < 2 ? 0.25 : 0.5);
      ASSERT_TRUE(f.valid) << r;
      EXPECT_NEAR(*f.valid, 0.75, 1e-12) << r;  // 3 of every 4 pixels, built above
    }
  }
}

TEST(SensorValidation, WindowsOverAnEdgeAreSkipped) {
  // left half a wall at 1 m, right half a wall at 2 m: the RANSAC plane is one of them, and no
  // window may straddle the step (its sigma would be about 0.5 m)
  DepthGrid g{Pinhole(), {}};
  for (int v = 0; v < 96; ++v)
    for (int u = 0; u < 120; ++u) g.z_m.push_back(u < 64 ? 1.0f : 2.0f);
  const PlaneMeasurement m = MeasurePlane(g, {0.5, 2.5}, {});
  ASSERT_FALSE(m.patches.empty());
  for (const PatchSigma& p : m.patches) EXPECT_LT(p.sigma_m, 1e-5);  // clean planes
}

TEST(SensorValidation, TangoFrameDecodesToItsReadmeFigures) {
  const DepthGrid g =
      ReadDepthPng(RealFramesDir() / "tango_zenfone_ar_224x172/regridded_depth_0.1mm.png",
                   TangoZenfoneArIntrinsics(), 1e-4);
  std::size_t valid = 0;
  for (float z : g.z_m) valid += std::isfinite(z) ? 1 : 0;
  // README: "an XYZ point cloud (25,038 points)", each on its own pixel
  EXPECT_EQ(valid, 25038u);
  // README: "Tango Zenfone AR: 0.43-0.70 mm on a wall at 0.5 m" (15 x 15 windows)
  const PlaneMeasurement m = MeasurePlane(g, {0.4, 0.6}, {});
  const DistanceFigures f = FiguresAt(m, 0.5, 0.1);
  ASSERT_TRUE(f.sigma_mm);
  EXPECT_GE(*f.sigma_mm, 0.43);
  EXPECT_LE(*f.sigma_mm, 0.70);
}

TEST(SensorValidation, KinectFrameDecodesToItsReadmeFigures) {
  const DepthGrid g = ReadDepthPng(RealFramesDir() / "kinect2_native_512x424/0000_depth.png",
                                   Kinect2NativeIntrinsics(), 1e-3);
  std::size_t valid = 0;
  for (float z : g.z_m) valid += std::isfinite(z) ? 1 : 0;
  // README: Kinect v2 native 0000 valid 0.865 (of 512 x 424)
  EXPECT_NEAR(static_cast<double>(valid) / (512 * 424), 0.865, 0.0005);
  // the tools' region and bins (README: "Valid fraction vs distance on the floor")
  PlaneEstimatorOptions o;
  o.region = PlaneRegion::kClosedOnPlane;
  const PlaneMeasurement m = MeasurePlane(g, {0.8, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0}, o);
  // reproduce_stats.out: floor normal (-0.059, 0.986, 0.156), camera height 0.717 m, so a tilt
  // of asin(0.156) = 8.98 deg; our RANSAC draws other samples: within 5 mm and 0.3 deg
  EXPECT_NEAR(CameraHeightM(m.plane), 0.717, 0.005);
  EXPECT_NEAR(CameraTiltDeg(m.plane), 8.98, 0.3);
  // README valid fractions 0.99 (1.0-1.25), 0.98 (1.25-1.5), 0.97 (1.5-2.0), 0.87 (2.0-2.5),
  // 0.93 (2.5-3.0); within 0.02 for the other RANSAC plane
  const double expected[][3] = {{1.0, 1.25, 0.993},
                                {1.25, 1.5, 0.984},
                                {1.5, 2.0, 0.969},
                                {2.0, 2.5, 0.874},
                                {2.5, 3.0, 0.934}};
  for (const auto& [lo, hi, fraction] : expected) {
    const DistanceFigures f = FiguresAt(m, (lo + hi) / 2, (hi - lo) / 2);
    ASSERT_TRUE(f.valid) << lo;
    EXPECT_NEAR(*f.valid, fraction, 0.02) << lo;
  }
  // README floor noise: per-patch figures from 1.4 to 8.6 mm between 1 and 3 m
  const PlaneMeasurement ours = MeasurePlane(g, {0.0, 8.0}, {});
  for (double r : {1.0, 1.5, 2.0, 2.5, 3.0}) {
    const DistanceFigures f = FiguresAt(ours, r, 0.25);
    ASSERT_TRUE(f.sigma_mm) << r;
    EXPECT_GE(*f.sigma_mm, 1.4) << r;
    EXPECT_LE(*f.sigma_mm, 8.6) << r;
  }
}

TEST(SensorValidation, BadDepthFileIsNamed) {
  const std::filesystem::path missing = RealFramesDir() / "no_such_frame.png";
  try {
    ReadDepthPng(missing, TangoZenfoneArIntrinsics(), 1e-4);
    FAIL() << "a missing file must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_frame.png"), std::string::npos);
  }
  // the Tango frame is not the Kinect's size
  EXPECT_THROW(ReadDepthPng(RealFramesDir() / "tango_zenfone_ar_224x172/regridded_depth_0.1mm.png",
                            Kinect2NativeIntrinsics(), 1e-3),
               std::runtime_error);
}

}  // namespace
}  // namespace vwc::eval
