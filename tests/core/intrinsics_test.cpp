#include "core/intrinsics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/sensor_frame.h"

namespace vwc::core {
namespace {

// Eq. 4.1-4.3: projecting the ray of a pixel gives the pixel back (issue 2: within 0.01 px).
TEST(Intrinsics, ProjectReprojectRoundTripOverTheWholeImage) {
  const Intrinsics K;  // Phab 2 Pro calibration
  double worst_px = 0;
  for (int v = 0; v < K.height_px; v += 3)
    for (int u = 0; u < K.width_px; u += 3) {
      const Eigen::Vector2d pixel(u, v);
      for (double depth_m : {0.3, 1.0, 3.7}) {
        const auto back = Project(K, depth_m * PixelRay(K, pixel));
        ASSERT_TRUE(back.has_value());
        worst_px = std::max(worst_px, (*back - pixel).norm());
      }
    }
  EXPECT_LT(worst_px, 0.01);  // issue 2 §5: intrinsics round trip within 0.01 px
}

// Without distortion Eq. 4.1 is the pinhole model: x = fx X/Z + cx.
TEST(Intrinsics, PinholeWithoutDistortion) {
  Intrinsics K;
  K.k1 = K.k2 = K.k3 = K.p1 = K.p2 = 0;
  const auto p = Project(K, {0.5, -0.25, 2.0});
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x(), K.fx_px * 0.25 + K.cx_px, 1e-12);   // 0.5 / 2.0 = 0.25
  EXPECT_NEAR(p->y(), K.fy_px * -0.125 + K.cy_px, 1e-12);  // -0.25 / 2.0 = -0.125
}

// Eq. 4.3 with the typo fixed: r_d = r_u + k1 r_u^3 + k2 r_u^5 + k3 r_u^7 (PIPELINE.md step 1).
TEST(Intrinsics, RadialDistortionFollowsEquation4_3) {
  Intrinsics K;
  K.p1 = K.p2 = 0;
  const double r_u = 0.4;
  const double r_d = r_u + K.k1 * std::pow(r_u, 3) + K.k2 * std::pow(r_u, 5) + K.k3 * std::pow(r_u, 7);
  const Eigen::Vector2d d = Distort(K, {r_u, 0.0});
  EXPECT_NEAR(d.x(), r_d, 1e-12);
  EXPECT_NEAR(d.y(), 0.0, 1e-12);
}

TEST(Intrinsics, PointsBehindTheCameraDoNotProject) {
  EXPECT_FALSE(Project(Intrinsics{}, {0, 0, -1}).has_value());
  EXPECT_FALSE(Project(Intrinsics{}, {0, 0, 0}).has_value());
}

// Tilt is the angle of the optical axis (z_C) below the horizontal, from gravity (§3.1).
TEST(SensorFrame, TiltFromGravity) {
  EXPECT_NEAR(TiltDeg({0, 9.81, 0}), 0.0, 1e-9);    // gravity along y_C (down): level
  EXPECT_NEAR(TiltDeg({0, 0, 9.81}), 90.0, 1e-9);   // gravity along the optical axis
  const double p = 30.0 * M_PI / 180.0;             // 30 degrees down
  EXPECT_NEAR(TiltDeg({0, 2.0 * std::cos(p), 2.0 * std::sin(p)}), 30.0, 1e-9);  // any length
}

}  // namespace
}  // namespace vwc::core
