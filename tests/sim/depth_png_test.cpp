// 16-bit depth PNGs of other cameras (eval/depth_png.h): the stored values, 0 = no reading, the
// scale, and the back-projection into an organized frame; written in the test with sim/io/png_io.h.
#include "eval/depth_png.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "sim/io/png_io.h"
#include "tests/input_error_message.h"
#include "tests/sim/depth_png_files.h"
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

// The stored values of a 3 x 2 image, whatever colour chunk a tool added (issue 24: libpng's
// colour handling gamma-decoded them or made them "no reading").
const std::vector<std::uint16_t> kStored = {0, 5000, 10000, 2500, 1, 65535};

Gray16Image Decoded(const std::string& png) { return DecodeGray16Png(png, "test.png"); }

TEST(DepthPng, GammaAndSrgbChunksChangeNoValue) {
  // ImageMagick adds gAMA 1/2.2 on re-saving a TUM depth PNG
  const std::string gama = sim::Gray16PngWith(
      3, 2, kStored, nullptr, [](png_structp p, png_infop i) { png_set_gAMA(p, i, 1 / 2.2); });
  EXPECT_EQ(Decoded(gama).values, kStored);  // as written
  const std::string srgb =
      sim::Gray16PngWith(3, 2, kStored, nullptr, [](png_structp p, png_infop i) {
        png_set_sRGB_gAMA_and_cHRM(p, i, PNG_sRGB_INTENT_PERCEPTUAL);
      });
  EXPECT_EQ(Decoded(srgb).values, kStored);  // as written
}

TEST(DepthPng, TransparencyIsNotNoReading) {
  // tRNS naming the grey 5000 (1 m at TUM's scale): the pixels of that depth stay 5000
  const std::string trns =
      sim::Gray16PngWith(3, 2, kStored, nullptr, [](png_structp p, png_infop i) {
        png_color_16 grey{};
        grey.gray = 5000;
        png_set_tRNS(p, i, nullptr, 0, &grey);
      });
  EXPECT_EQ(Decoded(trns).values, kStored);  // as written
  // grey + alpha: the grey sample is the depth, a zero or partial alpha changes nothing
  const std::vector<std::uint16_t> alpha = {0, 0, 65535, 1, 30000, 0};
  const std::string ga = sim::Gray16PngWith(3, 2, kStored, &alpha, [](png_structp, png_infop) {});
  const Gray16Image image = Decoded(ga);
  EXPECT_EQ(image.width_px, 3);
  EXPECT_EQ(image.height_px, 2);
  EXPECT_EQ(image.values, kStored);  // the grey samples as written
}

TEST(DepthPng, AnInterlacedImageGivesTheSameValues) {
  // Adam7 stores the pixels in seven passes; the reader puts them back in place
  const std::string adam7 =
      sim::Gray16PngWith(3, 2, kStored, nullptr, [](png_structp p, png_infop i) {
        png_set_IHDR(p, i, 3, 2, 16, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_ADAM7,
                     PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
      });
  EXPECT_EQ(Decoded(adam7).values, kStored);  // as written
}

TEST(DepthPng, TheHeadersSizeIsCheckedBeforeDecoding) {
  // the header declares 8192 x 8192 and the data holds one pixel: refused for its size, not
  // for its data (nothing of 8192^2 is allocated); the limit is input::kMaxImageSidePx
  EXPECT_EQ(MessageOf([] { Decoded(sim::PngDeclaring(8192, 8192)); }),
            "test.png: image sides must be 1 to 4096 pixels, the header says 8192x8192");
  EXPECT_EQ(MessageOf([] { Decoded(sim::PngDeclaring(1, 4097)); }),
            "test.png: image sides must be 1 to 4096 pixels, the header says 1x4097");
  // at the limit the header passes, and the missing data is the error
  EXPECT_EQ(MessageOf([] {
              Decoded(sim::PngDeclaring(4096, 1));
            }).rfind("test.png: cannot decode the depth PNG: ", 0),
            0u);
}

TEST(DepthPng, ABrokenFileIsOneMessage) {
  const std::string png = sim::EncodePngGray16(3, 2, kStored);
  // cut inside the image data: libpng's error, with the file, never a crash or a warning line
  EXPECT_EQ(MessageOf([&] {
              Decoded(png.substr(0, png.size() - 20));
            }).rfind("test.png: cannot decode the depth PNG: ", 0),
            0u);
  EXPECT_EQ(MessageOf([] { Decoded("GIF89a"); }),
            "test.png: cannot read the depth PNG: not a PNG file");
}

}  // namespace
}  // namespace vwc::eval
