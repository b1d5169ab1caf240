#include "eval/depth_png.h"

#include <png.h>

#include <limits>
#include <stdexcept>
#include <string>

#include "scenes/input_checks.h"
#include "scenes/input_limits.h"

namespace vwc::eval {

Gray16Image DecodeGray16Png(std::string_view bytes, const std::filesystem::path& name) {
  const std::string where = scenes::Printable(name.string(), 256) + ": ";
  // libpng's simplified reader; a 16-bit file without gamma chunks is read as linear, unchanged
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size()))
    throw scenes::InputError(where +
                             "cannot read the depth PNG: " + scenes::Printable(image.message));
  const bool gray16 =
      (image.format & PNG_FORMAT_FLAG_COLOR) == 0 && (image.format & PNG_FORMAT_FLAG_LINEAR) != 0;
  // the size within the limit before the pixels are allocated
  const auto max_side = static_cast<png_uint_32>(scenes::kMaxImageSidePx);
  if (!gray16 || image.width == 0 || image.height == 0 || image.width > max_side ||
      image.height > max_side) {
    png_image_free(&image);
    throw scenes::InputError(
        where + (gray16 ? "image sides must be 1 to " + std::to_string(max_side) + " pixels"
                        : std::string("not a 16-bit grey PNG")));
  }
  // at most the pixels the pipeline takes (scenes/input_limits.h), whatever the file declares
  if (const std::string why = scenes::ImageSizeProblem(image.width, image.height); !why.empty()) {
    png_image_free(&image);
    throw scenes::InputError(where + why);
  }
  Gray16Image out{static_cast<int>(image.width), static_cast<int>(image.height), {}};
  image.format = PNG_FORMAT_LINEAR_Y;
  out.values.resize(static_cast<std::size_t>(out.width_px) * out.height_px);
  if (!png_image_finish_read(&image, nullptr, out.values.data(), 0, nullptr))
    throw scenes::InputError(where +
                             "cannot decode the depth PNG: " + scenes::Printable(image.message));
  return out;
}

Gray16Image ReadGray16Png(const std::filesystem::path& png) {
  return DecodeGray16Png(scenes::ReadBoundedFile(png, scenes::kMaxImageFileBytes), png);
}

DepthGrid DepthGridOf(const Gray16Image& image, const core::Intrinsics& intrinsics,
                      double metres_per_unit) {
  DepthGrid grid{intrinsics, {}};
  grid.intrinsics.width_px = image.width_px, grid.intrinsics.height_px = image.height_px;
  grid.z_m.reserve(image.values.size());
  for (std::uint16_t x : image.values)
    grid.z_m.push_back(x == 0 ? std::numeric_limits<float>::quiet_NaN()
                              : static_cast<float>(x * metres_per_unit));
  return grid;
}

DepthGrid ReadDepthPng(const std::filesystem::path& png, const core::Intrinsics& intrinsics,
                       double metres_per_unit) {
  const Gray16Image image = ReadGray16Png(png);
  if (image.width_px != intrinsics.width_px || image.height_px != intrinsics.height_px)
    throw std::runtime_error(png.string() + ": size " + std::to_string(image.width_px) + "x" +
                             std::to_string(image.height_px) + " is not the camera's " +
                             std::to_string(intrinsics.width_px) + "x" +
                             std::to_string(intrinsics.height_px));
  return DepthGridOf(image, intrinsics, metres_per_unit);
}

core::SensorFrame FrameOfDepthGrid(const DepthGrid& grid, const Eigen::Vector3d& gravity_camera) {
  const core::Intrinsics& K = grid.intrinsics;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  core::SensorFrame frame;
  frame.has_pose = false;
  frame.gravity_camera = gravity_camera;
  frame.display_rotation = core::DisplayRotation::kRot0;  // a recording is upright as stored
  frame.intrinsics = K;
  frame.grid_width_px = K.width_px, frame.grid_height_px = K.height_px;
  frame.points.resize(grid.z_m.size(), {nan, nan, nan, 0.0f});
  // every pixel with a reading: its ray to the depth (Eq. 4.1-4.3 inverted), confidence 1
  for (int row = 0; row < K.height_px; ++row)
    for (int col = 0; col < K.width_px; ++col) {
      const std::size_t px = static_cast<std::size_t>(row) * K.width_px + col;
      const float z = grid.z_m[px];
      if (!(z > 0)) continue;
      const Eigen::Vector3d p = core::PixelRay(K, Eigen::Vector2d(col, row)) * z;
      frame.points[px] = {static_cast<float>(p.x()), static_cast<float>(p.y()), z, 1.0f};
    }
  return frame;
}

}  // namespace vwc::eval
