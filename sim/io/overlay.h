// Pictures of the pipeline's intermediate results, in the thesis's colours (§5.1): floor green,
// obstacles red, pixels without a return left uncoloured (dark); and the v-disparity map with the
// accepted window and the chosen line (Fig. 5.8, 5.10).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/ground_detection.h"

namespace vwc::sim {

// An 8-bit RGB image, row-major, top row first (what the PNGs below and the window's textures
// are made of).
struct RgbImage {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> rgb;  // width_px * height_px * 3
};

// The pictures below before encoding, at their native size.
RgbImage OverlayRgb(const core::GroundDetectionResult& result);
RgbImage ErrorOverlayRgb(const core::OrganizedCloud& image,
                         const std::vector<core::PointLabel>& labels,
                         const std::vector<bool>& floor_truth);
// The v-disparity counts as grey levels on a log scale (1 -> 64, 255 -> 255), no lines.
RgbImage VDisparityGreyRgb(const core::VDisparityMap& map);

// The labelled organized image (display orientation) as a PNG, `scale` times enlarged.
std::string OverlayPng(const core::GroundDetectionResult& result, int scale = 2);

// The v-disparity map (x = disparity index, y = row) with every Hough line (grey), the accepted
// window (blue: the theta range through the border-crossing bounds) and the chosen line (green).
std::string VDisparityPng(const core::GroundDetectionResult& result, int scale = 2);

// The error view of floor labels against a floor truth (per input point): correct floor green,
// false floor magenta, missed floor yellow, every other point grey; no return dark.
std::string ErrorOverlayPng(const core::OrganizedCloud& image,
                            const std::vector<core::PointLabel>& labels,
                            const std::vector<bool>& floor_truth, int scale = 1);

}  // namespace vwc::sim
