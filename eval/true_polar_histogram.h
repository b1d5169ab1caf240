// The ground-truth polar histogram (issue 4 §1): from the clean geometry of a frame, the nearest
// true obstacle in every 5 degree sector around the device, binned as the Conservative Polar
// Histogram bins (§3.3.1: translated OpenGL frame, beta = atan2(z, x), k = floor(beta / 5)).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/intrinsics.h"
#include "core/polar_histogram.h"
#include "core/warnings.h"
#include "renderer/depth_image.h"

namespace vwc::eval {

// The unit-z ray (X/Z, Y/Z, 1) of every native pixel (core::PixelRay), computed once per camera:
// a pixel with clean depth z sees the point z * ray in the depth-camera frame.
struct RayTable {
  int width_px = 0;
  int height_px = 0;
  std::vector<Eigen::Vector3f> rays;  // row-major, v * width + u
};
RayTable MakeRayTable(const core::Intrinsics& intrinsics);

// What the clean geometry says around the device in one frame.
struct TruePolarHistogram {
  std::vector<double> nearest_m;      // per sector, ground distance of the nearest true
                                      // obstacle, +inf where there is none
  std::vector<float> ground_range_m;  // per native pixel, ground distance |(x, z)| of its clean
                                      // hit in the translated OpenGL frame, NaN without a hit
};

// Every pixel whose clean ray hits a non-walkable surface (scenes::IsWalkable false, class not
// kNone) at depth z <= max_range_m, placed at z * ray, turned into the translated OpenGL frame
// by R_gl_camera, projected to the ground; per sector the smallest ground distance.
TruePolarHistogram ComputeTruePolarHistogram(const renderer::DepthImage& clean,
                                             const std::vector<std::uint8_t>& semantic,
                                             const RayTable& rays,
                                             const Eigen::Matrix3d& R_gl_camera, double max_range_m,
                                             const core::PolarHistogramParams& params);

// Sector k = floor(beta / (360 / bins)) of a translated OpenGL point, beta = atan2(z, x) wrapped
// to [0, 360) (Listing 4.4), in double precision.
int TrueSectorOf(double x_gl, double z_gl, int angle_bins);

// The true histogram as centroids (X, 1, Z, k) at each occupied sector's centre (Eq. 3.4, 3.6)
// and its true nearest distance, so that the tactile rule of core::TactileTriggered applies to
// the truth unchanged.
std::vector<Eigen::Vector4f> TrueCentroids(const TruePolarHistogram& truth,
                                           const core::PolarHistogramParams& params);

}  // namespace vwc::eval
