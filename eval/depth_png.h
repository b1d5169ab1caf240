// Depth images as 16-bit grey PNGs (DESIGN.md "Interfaces"), as real depth cameras write them:
// one unsigned value per pixel in a fixed unit, 0 where the camera had no reading (TUM RGB-D's
// convention: metres = value / 5000; Kinect tools: millimetres).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

#include "core/intrinsics.h"
#include "core/sensor_frame.h"

namespace vwc::eval {

// A 16-bit grey PNG as it is stored, row-major.
struct Gray16Image {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint16_t> values;
};

// The samples are read raw: depth is not colour, so gAMA, sRGB, iCCP, cHRM and tRNS change no
// value, and of 16-bit grey + alpha the grey sample is the depth (the alpha is ignored).
// Throws input::InputError naming the file when it is missing, cannot be decoded, is not 16-bit
// grey or its header's size is larger than core/input/input_limits.h allows (before decoding).
Gray16Image ReadGray16Png(const std::filesystem::path& png);
// The same from the file's bytes (`name` for the messages).
Gray16Image DecodeGray16Png(std::string_view bytes, const std::filesystem::path& name);

// An organized depth image: per pixel z along the optical axis in metres, NaN where invalid.
struct DepthGrid {
  core::Intrinsics intrinsics;  // the image's size, pinhole and distortion (core/intrinsics.h)
  std::vector<float> z_m;       // row-major, width_px * height_px
};

// A stored image in metres: each value times `metres_per_unit`, 0 -> NaN (no reading).
DepthGrid DepthGridOf(const Gray16Image& image, const core::Intrinsics& intrinsics,
                      double metres_per_unit);

// Reads a 16-bit grey PNG, multiplying each value by `metres_per_unit`. A value of 0 is invalid.
// Throws std::runtime_error naming the file on a missing file, a file that cannot be decoded, or
// a size that is not the intrinsics'.
DepthGrid ReadDepthPng(const std::filesystem::path& png, const core::Intrinsics& intrinsics,
                       double metres_per_unit);

// The frame a depth image delivers to the pipeline: every pixel back-projected along its ray
// (core::PixelRay) to its depth, an organized grid of the image's size (NaN points where no
// reading), upright as stored, gravity as given (camera frame, pointing down), no pose.
core::SensorFrame FrameOfDepthGrid(const DepthGrid& grid, const Eigen::Vector3d& gravity_camera);

}  // namespace vwc::eval
