// The calibration of Eq. 3.1 (§3.1): the least-squares fit, the strongest Hough line of a
// synthetic floor at its predicted angle, and writing k, d into a profile file.
#include "eval/calibration.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vwc::eval {
namespace {

TEST(FitLine, ExactLineGivesItsSlopeOffsetAndR2One) {
  // theta = 0.1478 * tilt + 163.223, the thesis's Eq. 3.1 (§3.1)
  std::vector<double> tilt, theta;
  for (double t = 0; t <= 70; t += 10) tilt.push_back(t), theta.push_back(0.1478 * t + 163.223);
  const LinearFit fit = FitLine(tilt, theta);
  EXPECT_NEAR(fit.k, 0.1478, 1e-12);
  EXPECT_NEAR(fit.d_deg, 163.223, 1e-10);
  EXPECT_NEAR(fit.r2, 1.0, 1e-12);
  EXPECT_EQ(fit.samples, 8);
}

TEST(FitLine, HandComputedNoisyFit) {
  // x = 0, 1, 2, y = 0, 2, 1: slope 0.5, offset 0.5, SS_res = 1.5, SS_tot = 2, R^2 = 0.25
  const LinearFit fit = FitLine({0, 1, 2}, {0, 2, 1});
  EXPECT_NEAR(fit.k, 0.5, 1e-12);
  EXPECT_NEAR(fit.d_deg, 0.5, 1e-12);
  EXPECT_NEAR(fit.r2, 0.25, 1e-12);
  // one distinct x cannot be fitted
  EXPECT_EQ(FitLine({1, 1}, {2, 3}).samples, 0);
}

// A clean floor h below a pinhole camera (no distortion) pitched down by tilt: every pixel's ray
// until it meets the floor, within 4 m; upright image (no display rotation).
core::SensorFrame FloorFrame(double tilt_deg, double height_m) {
  core::SensorFrame f;
  f.intrinsics.k1 = f.intrinsics.k2 = f.intrinsics.k3 = f.intrinsics.p1 = f.intrinsics.p2 = 0;
  f.display_rotation = core::DisplayRotation::kRot0;
  f.has_pose = false;
  const double p = tilt_deg * M_PI / 180;
  const Eigen::Vector3d down(0, std::cos(p), std::sin(p));  // gravity in the camera frame
  f.gravity_camera = 9.81 * down;
  for (int v = 0; v < f.intrinsics.height_px; ++v)
    for (int u = 0; u < f.intrinsics.width_px; ++u) {
      const Eigen::Vector3d ray = core::PixelRay(f.intrinsics, Eigen::Vector2d(u, v));
      const double along = ray.dot(down);
      if (along <= 0) continue;
      const double z = height_m / along;
      if (z > 4.0) continue;
      f.points.push_back({static_cast<float>(z * ray.x()), static_cast<float>(z * ray.y()),
                          static_cast<float>(z), 1.0f});
    }
  return f;
}

TEST(StrongestFloorLine, SyntheticFloorAtItsPredictedAngle) {
  // PIPELINE.md step 3: 1/z = (cos p (v - c)/f + sin p)/h, a line x = a v + b over the
  // v-disparity image with a = 0.2 * 255 cos p / (f h), i.e. theta = 180 - atan(a)
  for (double tilt : {20.0, 35.0, 50.0}) {
    const core::SensorFrame f = FloorFrame(tilt, 1.0);
    const auto line = StrongestFloorLine(f, {});
    ASSERT_TRUE(line.has_value()) << tilt;
    const double a = 0.2 * 255 * std::cos(tilt * M_PI / 180) / (f.intrinsics.fy_px * 1.0);
    const double expected = 180 - std::atan(a) * 180 / M_PI;
    // within two steps of the Hough accumulator (0.25 deg) and the index rounding
    EXPECT_NEAR(line->theta_deg, expected, 0.5) << tilt;
  }
}

TEST(StrongestFloorLine, NothingWithoutAFloor) {
  core::SensorFrame empty;
  empty.display_rotation = core::DisplayRotation::kRot0;
  EXPECT_FALSE(StrongestFloorLine(empty, {}).has_value());
}

TEST(WithHoughCalibration, ReplacesOrAddsTheKeys) {
  // added after max_range_m, every other line kept
  const std::string added = WithHoughCalibration(
      "name: phab2pro\nmax_range_m: 4.0   # far\nnoise:\n  dropout: true\n", 0.15, 163.5);
  EXPECT_EQ(added.find("name: phab2pro\nmax_range_m: 4.0   # far\nhough_k: 0.15 "), 0u) << added;
  EXPECT_NE(added.find("hough_d_deg: 163.5 "), std::string::npos);
  EXPECT_NE(added.find("noise:\n  dropout: true\n"), std::string::npos);
  // replaced in place the second time, once each
  const std::string again = WithHoughCalibration(added, 0.2, 160);
  EXPECT_NE(again.find("hough_k: 0.2 "), std::string::npos);
  EXPECT_EQ(again.find("hough_k: 0.15"), std::string::npos);
  EXPECT_EQ(again.find("hough_k:"), again.rfind("hough_k:"));
  EXPECT_EQ(again.find("hough_d_deg:"), again.rfind("hough_d_deg:"));
}

TEST(CalibrationResult, JsonHasTheIssueKeys) {
  // issue 4 §4: {"k", "d", "r2", "thesis": {"k": 0.1478, "d": 163.223}}
  CalibrationResult r;
  r.fit = {0.15, 163.5, 0.99, 10};
  const nlohmann::json j = r.ToJson(false);
  EXPECT_DOUBLE_EQ(j["k"].get<double>(), 0.15);
  EXPECT_DOUBLE_EQ(j["d"].get<double>(), 163.5);
  EXPECT_DOUBLE_EQ(j["r2"].get<double>(), 0.99);
  EXPECT_DOUBLE_EQ(j["thesis"]["k"].get<double>(), 0.1478);
  EXPECT_DOUBLE_EQ(j["thesis"]["d"].get<double>(), 163.223);
}

}  // namespace
}  // namespace vwc::eval
