#include "core/polar_histogram.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/units.h"

namespace vwc::core {

namespace {

void CheckParams(const PolarHistogramParams& params) {
  if (params.angle_bins <= 0 || params.angle_bins % 4 != 0)
    throw std::invalid_argument(
        "PolarHistogramParams.angle_bins must be a positive multiple of 4, got " +
        std::to_string(params.angle_bins));
  if (params.disparity_bins < 2)
    throw std::invalid_argument("PolarHistogramParams.disparity_bins must be at least 2, got " +
                                std::to_string(params.disparity_bins));
  if (!(params.focal_baseline_m > 0))
    throw std::invalid_argument("PolarHistogramParams.focal_baseline_m must be positive");
}

// The sectors k = floor(beta / 5), beta = atan2(z, x) in [0, 360), without calling atan2 per
// point (§3.3.1, Eq. 2.8). Exact quarter turns fold (x, z) into the first quadrant; there the
// "diamond angle" t = v / (u + v), which grows with beta, looks up the lowest sector a point of
// its table cell can be in (a cell never holds two boundaries), and one half-plane test against
// the next boundary decides. A point on a boundary passes the test: floor's convention.
class SectorTable {
 public:
  explicit SectorTable(int angle_bins) : per_quadrant_(angle_bins / 4), cells_(angle_bins) {
    const double sector_rad = 2.0 * M_PI / angle_bins;
    // boundary m of the quadrant at m * 5 deg, m = 0 .. per_quadrant_ (the last one is 90 deg),
    // and its diamond angle
    std::vector<double> t;
    for (int m = 0; m <= per_quadrant_; ++m) {
      const bool last = m == per_quadrant_;
      const double c = last ? 0.0 : std::cos(m * sector_rad),
                   s = last ? 1.0 : std::sin(m * sector_rad);
      cos_.push_back(static_cast<float>(c));
      sin_.push_back(static_cast<float>(s));
      t.push_back(s / (c + s));
    }
    // per cell of t: the boundaries safely below the cell's start are passed by all its points
    constexpr double kSlack = 1e-4;  // >> float rounding of t, << spacing of the boundaries
    int passed = 0;
    for (int c = 0; c < cells_; ++c) {
      while (passed + 1 < per_quadrant_ && t[passed + 1] < static_cast<double>(c) / cells_ - kSlack)
        ++passed;
      first_.push_back(passed);
    }
  }

  int Sector(float x, float z) const {
    // half turn: [180, 360) onto [0, 180)
    const bool lower = z < 0.0f || (z == 0.0f && x < 0.0f);
    const float a = lower ? -x : x, b = lower ? -z : z;
    // quarter turn: [90, 180) onto [0, 90)
    const bool second = a <= 0.0f && b > 0.0f;
    const float u = second ? b : a, v = second ? -a : b;
    // the origin has no direction: atan2(0, 0) = 0
    const float sum = u + v;
    if (!(sum > 0.0f)) return 0;
    // candidate from the diamond angle, then the exact test against the next boundary
    const int cell = std::min(static_cast<int>(v / sum * cells_), cells_ - 1);
    int j = first_[cell];
    j += cos_[j + 1] * v - sin_[j + 1] * u >= 0.0f;
    return (2 * lower + second) * per_quadrant_ + j;
  }

 private:
  int per_quadrant_;
  int cells_;
  std::vector<float> cos_, sin_;
  std::vector<int> first_;
};

// Eq. 3.3 with the clamp of Listing 4.4: i = floor(clamp(0.2 / r, 0, 1) * 255), for r >= 0.
int DisparityIndex(float r_m, float focal_baseline_m, int max_index) {
  const float d = std::clamp(focal_baseline_m / r_m, 0.0f, 1.0f);
  return static_cast<int>(d * static_cast<float>(max_index));
}

// Listing 4.4 without its four passes: hist[k][i] += 1 for every finite point.
void BinPoints(const std::vector<Eigen::Vector3f>& points_gl, const PolarHistogramParams& params,
               std::vector<std::uint32_t>& counts) {
  const SectorTable sectors(params.angle_bins);
  const float focal_baseline_m = static_cast<float>(params.focal_baseline_m);
  const int max_index = params.disparity_bins - 1;
  for (const Eigen::Vector3f& p : points_gl) {
    // NaN and infinite points have no direction or range
    if (!(std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()))) continue;
    // project to the ground, p = (x, z), and take its sector (§3.3.1)
    const int k = sectors.Sector(p.x(), p.z());
    // Eq. 3.2 with the root, then the pseudo-disparity (Eq. 3.3)
    const float r_m = std::sqrt(p.x() * p.x() + p.z() * p.z());
    const int i = DisparityIndex(r_m, focal_baseline_m, max_index);
    ++counts[static_cast<std::size_t>(k) * params.disparity_bins + i];
  }
}

// §3.3.1: per sector, clear the outliers and keep the largest remaining index (index 0 is
// beyond 51 m: too far to be an obstacle), then back to metres (Eq. 3.4-3.6).
void ExtractNearest(const PolarHistogramParams& params, PolarHistogram& h) {
  const auto min_count = static_cast<std::uint32_t>(std::max(params.min_count, 0));
  for (int k = 0; k < h.angle_bins; ++k) {
    const std::size_t row = static_cast<std::size_t>(k) * h.disparity_bins;
    for (int i = 0; i < h.disparity_bins; ++i) {
      const std::uint32_t n = h.counts[row + i];
      h.thresholded[row + i] = n >= min_count ? n : 0;
    }
    int nearest = -1;
    for (int i = h.disparity_bins - 1; i >= 1 && nearest < 0; --i)
      if (h.thresholded[row + i] > 0) nearest = i;
    h.nearest_index[k] = nearest;
    if (nearest >= 1) h.centroids.push_back(CentroidOf(k, nearest, params));
  }
}

}  // namespace

double PolarHistogram::NearestDistanceM(int k, const PolarHistogramParams& params) const {
  const int i = nearest_index[k];
  if (i < 1) return std::numeric_limits<double>::infinity();
  // Eq. 3.5
  return params.focal_baseline_m / (static_cast<double>(i) / (disparity_bins - 1));
}

int SectorOf(const Eigen::Vector3f& p_gl, const PolarHistogramParams& params) {
  CheckParams(params);
  return SectorTable(params.angle_bins).Sector(p_gl.x(), p_gl.z());
}

int DisparityIndexOfRange(double r_m, const PolarHistogramParams& params) {
  if (!(r_m >= 0.0)) return -1;
  return DisparityIndex(static_cast<float>(r_m), static_cast<float>(params.focal_baseline_m),
                        params.disparity_bins - 1);
}

PolarHistogram ComputePolarHistogram(const std::vector<Eigen::Vector3f>& obstacles_gl,
                                     const PolarHistogramParams& params) {
  CheckParams(params);
  PolarHistogram h;
  h.angle_bins = params.angle_bins;
  h.disparity_bins = params.disparity_bins;
  const std::size_t cells = static_cast<std::size_t>(h.angle_bins) * h.disparity_bins;
  h.counts.assign(cells, 0);
  h.thresholded.assign(cells, 0);
  h.nearest_index.assign(h.angle_bins, -1);
  h.centroids.reserve(h.angle_bins);
  // the histogram of all obstacle points (Listing 3.1, Listing 4.4)
  BinPoints(obstacles_gl, params, h.counts);
  // the nearest obstacle per sector (§3.3.1)
  ExtractNearest(params, h);
  return h;
}

Eigen::Vector4f CentroidOf(int k, int i, const PolarHistogramParams& params) {
  const double sector_deg = 360.0 / params.angle_bins;
  // Eq. 3.4: the middle of the sector
  const double theta_rad = (k * sector_deg + sector_deg / 2.0) * kDegToRad;
  // Eq. 3.5
  const double r_m =
      params.focal_baseline_m / (static_cast<double>(i) / (params.disparity_bins - 1));
  // Eq. 3.6
  return {static_cast<float>(r_m * std::cos(theta_rad)), params.obstacle_height,
          static_cast<float>(r_m * std::sin(theta_rad)), static_cast<float>(k)};
}

}  // namespace vwc::core
