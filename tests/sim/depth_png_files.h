// Depth PNGs as other tools write them, for the tests of the depth PNG reader: colour chunks,
// an alpha channel, a header that declares more than the file holds. Written with libpng here.
#pragma once

#include <gtest/gtest.h>
#include <png.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sim/io/png_io.h"

namespace vwc::sim {

// The CRC-32 of PNG chunks (ISO 3309, polynomial 0xedb88320), computed here as an oracle apart
// from libpng.
inline std::uint32_t Crc32(const std::string& bytes) {
  std::uint32_t crc = 0xffffffffu;
  for (unsigned char b : bytes) {
    crc ^= b;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xffffffffu;
}

inline std::string BigEndian32(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
          static_cast<char>(v)};
}

// A PNG whose header (IHDR) says `width` x `height` and whose data is that of a 1 x 1 image:
// what a reader allocates from the header alone.
inline std::string PngDeclaring(std::uint32_t width, std::uint32_t height) {
  std::string png = EncodePngGray16(1, 1, {1000});
  // the signature (8 bytes), IHDR's length (4) and type (4), then width and height
  const std::string ihdr_data = BigEndian32(width) + BigEndian32(height) + png.substr(24, 5);
  png.replace(16, 13, ihdr_data);
  png.replace(29, 4, BigEndian32(Crc32("IHDR" + ihdr_data)));
  return png;
}

// What a colour tool adds to a 16-bit grey depth PNG: the chunks set by `extras`, and an alpha
// channel when `alpha` is given (one sample per pixel).
inline std::string Gray16PngWith(int width, int height, const std::vector<std::uint16_t>& gray,
                                 const std::vector<std::uint16_t>* alpha,
                                 const std::function<void(png_structp, png_infop)>& extras) {
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    ADD_FAILURE() << "libpng could not write the test image";
    return "";
  }
  png_set_write_fn(
      png, &out,
      [](png_structp p, png_bytep data, png_size_t n) {
        static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<char*>(data), n);
      },
      nullptr);
  png_set_IHDR(png, info, width, height, 16,
               alpha ? PNG_COLOR_TYPE_GRAY_ALPHA : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  extras(png, info);
  png_write_info(png, info);
  // samples big-endian, grey then alpha
  const int channels = alpha ? 2 : 1;
  std::vector<std::uint8_t> bytes;
  for (std::size_t i = 0; i < gray.size(); ++i)
    for (int c = 0; c < channels; ++c) {
      const std::uint16_t v = c == 0 ? gray[i] : (*alpha)[i];
      bytes.push_back(static_cast<std::uint8_t>(v >> 8));
      bytes.push_back(static_cast<std::uint8_t>(v & 0xff));
    }
  // every row, in as many passes as the interlacing asks
  std::vector<png_bytep> rows(height);
  for (int v = 0; v < height; ++v)
    rows[v] = bytes.data() + static_cast<std::size_t>(v) * width * channels * 2;
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace vwc::sim
