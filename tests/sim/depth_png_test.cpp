// 16-bit depth PNGs of other cameras (eval/depth_png.h): the stored values, 0 = no reading, the
// scale, and the back-projection into an organized frame; written in the test with sim/png_io.h.
#include "eval/depth_png.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "sim/png_io.h"
#include "tests/sim/vwc_process.h"

namespace vwc::eval {
namespace {

namespace fs = std::filesystem;

// 3 x 2 pixels: no reading, 1 m, 2 m / 0.5 m, no reading, the largest value (TUM's scale 5000).
fs::path TinyDepthPng(const fs::path& dir) {
  const fs::path png = dir / "tiny.png";
  std::ofstream(png, std::ios::binary)
      << sim::EncodePngGray16(3, 2, {0, 5000, 10000, 2500, 0, 65535});
  return png;
}

TEST(DepthPng, ReadsTheStoredValuesAndTheirSize) {
  const Gray16Image image = ReadGray16Png(TinyDepthPng(sim::TempDir("depth_png_values")));
  EXPECT_EQ(image.width_px, 3);
  EXPECT_EQ(image.height_px, 2);
  const std::vector<std::uint16_t> expected = {0, 5000, 10000, 2500, 0, 65535};  // as written
  EXPECT_EQ(image.values, expected);
}

TEST(DepthPng, ScalesToMetresAndZeroIsNoReading) {
  const Gray16Image image = ReadGray16Png(TinyDepthPng(sim::TempDir("depth_png_scale")));
  const DepthGrid grid = DepthGridOf(image, {}, 1.0 / 5000);  // TUM: metres = value / 5000
  EXPECT_TRUE(std::isnan(grid.z_m[0]));                       // 0: no reading
  EXPECT_TRUE(std::isnan(grid.z_m[4]));
  EXPECT_FLOAT_EQ(grid.z_m[1], 1.0f);      // 5000 / 5000
  EXPECT_FLOAT_EQ(grid.z_m[2], 2.0f);      // 10000 / 5000
  EXPECT_FLOAT_EQ(grid.z_m[3], 0.5f);      // 2500 / 5000
  EXPECT_FLOAT_EQ(grid.z_m[5], 13.107f);   // 65535 / 5000
  EXPECT_EQ(grid.intrinsics.width_px, 3);  // the size is the image's
}

TEST(DepthPng, BackProjectsEveryPixelAlongItsRay) {
  core::Intrinsics K;
  K.fx_px = K.fy_px = 2, K.cx_px = 1, K.cy_px = 0;
  K.k1 = K.k2 = K.p1 = K.p2 = K.k3 = 0;
  const Gray16Image image = ReadGray16Png(TinyDepthPng(sim::TempDir("depth_png_frame")));
  const core::SensorFrame f = FrameOfDepthGrid(DepthGridOf(image, K, 1.0 / 5000), {0, 9.81, 0});
  ASSERT_EQ(f.points.size(), 6u);  // organized: one point per pixel
  EXPECT_EQ(f.grid_width_px, 3);
  EXPECT_EQ(f.grid_height_px, 2);
  EXPECT_FALSE(f.has_pose);                  // a recording carries gravity only
  EXPECT_TRUE(std::isnan(f.points[0].z_m));  // no reading: a NaN point
  // pixel (2, 0) at 2 m: x = (2 - cx) / fx * z = 1, y = (0 - cy) / fy * z = 0
  EXPECT_FLOAT_EQ(f.points[2].x_m, 1.0f);
  EXPECT_FLOAT_EQ(f.points[2].y_m, 0.0f);
  EXPECT_FLOAT_EQ(f.points[2].z_m, 2.0f);
  // pixel (0, 1) at 0.5 m: x = (0 - 1) / 2 * 0.5 = -0.25, y = (1 - 0) / 2 * 0.5 = 0.25
  EXPECT_FLOAT_EQ(f.points[3].x_m, -0.25f);
  EXPECT_FLOAT_EQ(f.points[3].y_m, 0.25f);
}

TEST(DepthPng, AnRgbPngIsRefusedByName) {
  const fs::path dir = sim::TempDir("depth_png_rgb");
  const fs::path png = dir / "rgb.png";
  std::ofstream(png, std::ios::binary) << sim::EncodePngRgb(1, 1, {1, 2, 3});
  try {
    ReadGray16Png(png);
    ADD_FAILURE() << "an RGB PNG was read as depth";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), png.string() + ": not a 16-bit grey PNG");
  }
}

}  // namespace
}  // namespace vwc::eval
