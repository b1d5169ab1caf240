// The Conservative Polar Histogram (§3.3.1, §4.4.2, Listings 3.1, 4.4, 4.5): the nearest obstacle
// in every 5 degree direction around the device.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace vwc::core {

struct PolarHistogramParams {
  int angle_bins = 72;       // 5 degree sectors (§3.3.1, Eq. 2.8 with alpha = 5); a multiple of 4
  int disparity_bins = 256;  // pseudo-disparity histogram per sector (§4.4.2)
  double focal_baseline_m = 0.2;  // f * B of the pseudo-disparity i = 0.2 / r (Eq. 3.3, Eq. 4.4)
  int min_count = 3;  // cells below this count are cleared (outlier filter, §3.3.1; the thesis
                      // gives no number)
  float obstacle_height = 1.0f;  // metres: every centroid is placed at Y = 1 (Eq. 3.6)
};

// The histogram of one frame, and what it says.
struct PolarHistogram {
  int angle_bins = 72;
  int disparity_bins = 256;
  std::vector<std::uint32_t> counts;       // angle_bins x disparity_bins, row k = sector k
  std::vector<std::uint32_t> thresholded;  // counts with cells below min_count cleared
  std::vector<int> nearest_index;  // per sector the largest remaining index >= 1, -1 if none
  std::vector<Eigen::Vector4f> centroids;  // (X, Y, Z, k) per occupied sector, k ascending
                                           // (Eq. 3.4-3.6)

  std::uint32_t Count(int k, int i) const {
    return counts[static_cast<std::size_t>(k) * disparity_bins + i];
  }
  // Distance of the nearest obstacle in sector k in metres (Eq. 3.5), or +inf if none.
  double NearestDistanceM(int k, const PolarHistogramParams& params = {}) const;
};

// Sector k of a point of the translated OpenGL world frame (x right, y up, z towards the viewer,
// device at the origin): k = floor(beta / 5) with beta = atan2(z, x) in [0, 360) (Listing 4.4).
// Evaluated exactly against the sector boundaries, without atan2's rounding: a point on a
// boundary (straight ahead at -z is beta = 270) belongs to the sector that starts there.
// The origin (no direction) is in sector 0, as atan2(0, 0) = 0.
int SectorOf(const Eigen::Vector3f& p_gl, const PolarHistogramParams& params);

// Pseudo-disparity index of a ground range r = |(x, z)| (Listing 4.4 takes the root Eq. 3.2
// omits): i = floor(clamp(0.2 / r, 0, 1) * 255) (Eq. 3.3), in single precision as the device.
// r <= 0.2 m gives 255, r >= 51 m gives 0 ("too far": Eq. 3.5 would give infinity), NaN -1.
int DisparityIndexOfRange(double r_m, const PolarHistogramParams& params);

// Bins the obstacle points (translated OpenGL world frame) and extracts the centroids. One pass
// over the points; NaN and infinite points are skipped; index 0 counts but is never an obstacle.
// Throws std::invalid_argument for impossible parameters.
PolarHistogram ComputePolarHistogram(const std::vector<Eigen::Vector3f>& obstacles_gl,
                                     const PolarHistogramParams& params = {});

// Back to metres (Eq. 3.4-3.6): theta = (k * 5 + 2.5) deg, r = 0.2 / (i / 255), X = r cos theta,
// Z = r sin theta, Y = 1; the fourth component is k. Needs i >= 1.
Eigen::Vector4f CentroidOf(int k, int i, const PolarHistogramParams& params);

}  // namespace vwc::core
