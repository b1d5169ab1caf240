#include "eval/depth_png.h"

#include <png.h>

#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>

#include "core/input/input_checks.h"
#include "core/input/input_limits.h"

namespace vwc::eval {

namespace {

// libpng's state for one decode and everything it fills. It lives on the heap, reached through
// one pointer set before setjmp: a longjmp out of libpng skips no destructor of a local.
struct PngReader {
  std::string_view bytes;
  std::size_t offset = 0;
  std::string error;  // libpng's message when it fails
  png_structp png = nullptr;
  png_infop info = nullptr;
  std::vector<std::uint8_t> scanlines;  // raw, big-endian as PNG stores its samples
  std::vector<png_bytep> rows;
  Gray16Image image;
  ~PngReader() { png_destroy_read_struct(&png, &info, nullptr); }
};

void ReadFromMemory(png_structp png, png_bytep data, png_size_t length) {
  auto* reader = static_cast<PngReader*>(png_get_io_ptr(png));
  if (length > reader->bytes.size() - reader->offset) png_error(png, "the file ends early");
  std::memcpy(data, reader->bytes.data() + reader->offset, length);
  reader->offset += length;
}

[[noreturn]] void OnError(png_structp png, png_const_charp message) {
  static_cast<PngReader*>(png_get_error_ptr(png))->error = message ? message : "";
  png_longjmp(png, 1);
}

// libpng's warnings (an unknown chunk, a bad CRC of an ancillary one) are not the user's business.
void OnWarning(png_structp, png_const_charp) {}

// The header's size and sample layout, checked before any pixel memory is allocated: 16-bit grey,
// with or without alpha, each side within input::kMaxImageSidePx. Returns the samples per pixel.
int CheckHeader(png_structp png, png_infop info, const std::string& where) {
  const png_uint_32 width = png_get_image_width(png, info);
  const png_uint_32 height = png_get_image_height(png, info);
  const int color_type = png_get_color_type(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  const bool gray = color_type == PNG_COLOR_TYPE_GRAY || color_type == PNG_COLOR_TYPE_GRAY_ALPHA;
  if (!gray || bit_depth != 16) throw input::InputError(where + "not a 16-bit grey PNG");
  const auto max_side = static_cast<png_uint_32>(input::kMaxImageSidePx);
  if (width == 0 || height == 0 || width > max_side || height > max_side)
    throw input::InputError(where + "image sides must be 1 to " + std::to_string(max_side) +
                            " pixels, the header says " + std::to_string(width) + "x" +
                            std::to_string(height));
  // at most the pixels the pipeline takes (core/input/input_limits.h), whatever the file declares
  if (const std::string why = input::ImageSizeProblem(width, height); !why.empty())
    throw input::InputError(where + why);
  return color_type == PNG_COLOR_TYPE_GRAY ? 1 : 2;
}

// The header, then the raw scanlines (interlaced or not), then each pixel's grey sample.
void Decode(PngReader& r, const std::string& where) {
  png_set_read_fn(r.png, &r, ReadFromMemory);
  png_read_info(r.png, r.info);
  const int samples = CheckHeader(r.png, r.info, where);
  png_set_interlace_handling(r.png);
  png_read_update_info(r.png, r.info);
  Gray16Image& out = r.image;
  out.width_px = static_cast<int>(png_get_image_width(r.png, r.info));
  out.height_px = static_cast<int>(png_get_image_height(r.png, r.info));
  const std::size_t row_bytes = static_cast<std::size_t>(out.width_px) * samples * 2;
  r.scanlines.resize(row_bytes * out.height_px);
  r.rows.resize(out.height_px);
  for (std::size_t v = 0; v < r.rows.size(); ++v) r.rows[v] = r.scanlines.data() + v * row_bytes;
  png_read_image(r.png, r.rows.data());
  png_read_end(r.png, nullptr);
  // the grey sample of each pixel; an alpha sample after it is not depth and is skipped
  out.values.resize(static_cast<std::size_t>(out.width_px) * out.height_px);
  const std::uint8_t* sample = r.scanlines.data();
  for (std::uint16_t& value : out.values) {
    value = static_cast<std::uint16_t>(sample[0] << 8 | sample[1]);
    sample += samples * 2;
  }
}

}  // namespace

Gray16Image DecodeGray16Png(std::string_view bytes, const std::filesystem::path& name) {
  const std::string where = input::Printable(name.string(), 256) + ": ";
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0)
    throw input::InputError(where + "cannot read the depth PNG: not a PNG file");
  // libpng's low-level reader without transformations: depth is not colour, so gAMA, sRGB, iCCP,
  // cHRM and tRNS never change a sample, and an alpha channel is dropped, not composited
  const auto reader = std::make_unique<PngReader>();
  PngReader* const r = reader.get();
  r->bytes = bytes;
  r->png = png_create_read_struct(PNG_LIBPNG_VER_STRING, r, OnError, OnWarning);
  r->info = r->png ? png_create_info_struct(r->png) : nullptr;
  if (!r->info) throw std::bad_alloc();
  if (setjmp(png_jmpbuf(r->png)))
    throw input::InputError(where +
                            "cannot decode the depth PNG: " + input::Printable(r->error, 200));
  Decode(*r, where);
  return std::move(r->image);
}

Gray16Image ReadGray16Png(const std::filesystem::path& png) {
  return DecodeGray16Png(input::ReadBoundedFile(png, input::kMaxImageFileBytes), png);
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
