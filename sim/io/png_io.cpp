#include "sim/io/png_io.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vwc::sim {

namespace {

void AppendToString(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}

// One PNG through libpng into memory; `rows` are the raw scanlines in PNG byte order.
std::string Encode(int width, int height, int bit_depth, int color_type,
                   const std::vector<png_bytep>& rows, const std::vector<Rgb>* palette) {
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) throw std::runtime_error("libpng: out of memory");
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng: encoding failed");
  }
  png_set_write_fn(png, &out, AppendToString, nullptr);
  png_set_compression_level(png, 6);
  png_set_IHDR(png, info, width, height, bit_depth, color_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  std::vector<png_color> colors;
  if (palette) {
    for (const Rgb& c : *palette) colors.push_back({c[0], c[1], c[2]});
    png_set_PLTE(png, info, colors.data(), static_cast<int>(colors.size()));
  }
  png_write_info(png, info);
  png_write_image(png, const_cast<png_bytepp>(rows.data()));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace

std::string EncodePngGray16(int width, int height, const std::vector<std::uint16_t>& pixels) {
  // PNG stores 16-bit samples big-endian
  std::vector<std::uint8_t> bytes(pixels.size() * 2);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    bytes[2 * i] = static_cast<std::uint8_t>(pixels[i] >> 8);
    bytes[2 * i + 1] = static_cast<std::uint8_t>(pixels[i] & 0xff);
  }
  std::vector<png_bytep> rows(height);
  for (int v = 0; v < height; ++v) rows[v] = bytes.data() + static_cast<std::size_t>(v) * width * 2;
  return Encode(width, height, 16, PNG_COLOR_TYPE_GRAY, rows, nullptr);
}

std::string EncodePngIndexed(int width, int height, const std::vector<std::uint8_t>& indices,
                             const std::vector<Rgb>& palette) {
  std::vector<png_bytep> rows(height);
  auto* base = const_cast<std::uint8_t*>(indices.data());
  for (int v = 0; v < height; ++v) rows[v] = base + static_cast<std::size_t>(v) * width;
  return Encode(width, height, 8, PNG_COLOR_TYPE_PALETTE, rows, &palette);
}

std::string EncodePngRgb(int width, int height, const std::vector<std::uint8_t>& rgb) {
  std::vector<png_bytep> rows(height);
  auto* base = const_cast<std::uint8_t*>(rgb.data());
  for (int v = 0; v < height; ++v) rows[v] = base + static_cast<std::size_t>(v) * width * 3;
  return Encode(width, height, 8, PNG_COLOR_TYPE_RGB, rows, nullptr);
}

std::vector<std::uint16_t> DepthToMillimetres(const std::vector<float>& z_m) {
  std::vector<std::uint16_t> mm(z_m.size(), 0);
  for (std::size_t i = 0; i < z_m.size(); ++i)
    if (std::isfinite(z_m[i]) && z_m[i] > 0)
      mm[i] = static_cast<std::uint16_t>(std::min(65535.0, std::round(z_m[i] * 1000.0)));
  return mm;
}

const std::vector<Rgb>& ClassPalette() {
  // none, floor, wall, furniture, clutter, stairs_up, stairs_down, ramp, person, door, ceiling,
  // pole
  static const std::vector<Rgb> kPalette = {{0, 0, 0},      {60, 180, 75},   {200, 200, 200},
                                            {170, 110, 40}, {245, 130, 48},  {0, 130, 200},
                                            {145, 30, 180}, {210, 245, 60},  {230, 25, 75},
                                            {128, 128, 0},  {250, 190, 212}, {255, 225, 25}};
  return kPalette;
}

}  // namespace vwc::sim
