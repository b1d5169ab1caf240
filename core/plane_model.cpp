#include "core/plane_model.h"

#include <cmath>

namespace vwc::core {

namespace {

// The largest float f with double(f) < threshold: |s| < threshold  <=>  |s| <= f.
float LargestFloatBelow(double threshold) {
  const float f = static_cast<float>(threshold);
  return static_cast<double>(f) < threshold ? f : std::nextafter(f, -HUGE_VALF);
}

// |a x + b y + c z + d| summed in the order of PCL's Eigen dot product, ((a x + c z) + (b y + d)).
// This file is compiled with -ffp-contract=off (CMakeLists.txt): a build for a CPU with FMA would
// otherwise fuse a x + c z and round differently from PCL's library.
struct PlaneDistance {
  float a, b, c, d;
  explicit PlaneDistance(const Eigen::VectorXf& k) : a(k[0]), b(k[1]), c(k[2]), d(k[3]) {}
  float operator()(const pcl::PointXYZ& p) const {
    return std::abs((a * p.x + c * p.z) + (b * p.y + d));
  }
};

}  // namespace

std::size_t PlaneModel::countWithinDistance(const Eigen::VectorXf& coefficients,
                                            double threshold) const {
  // PCL's own count when the model looks at a subset of the cloud
  if (indices_->size() != input_->size())
    return SampleConsensusModelPlane::countWithinDistance(coefficients, threshold);
  // a model of the wrong size counts nothing, as in PCL
  if (!isModelValid(coefficients)) return 0;
  const PlaneDistance distance(coefficients);
  const float limit = LargestFloatBelow(threshold);
  const pcl::PointXYZ* p = input_->points.data();
  std::size_t count = 0;
  for (std::size_t i = 0; i < input_->size(); ++i) count += distance(p[i]) <= limit;
  return count;
}

void PlaneModel::selectWithinDistance(const Eigen::VectorXf& coefficients, double threshold,
                                      pcl::Indices& inliers) {
  // PCL's own selection when the model looks at a subset of the cloud
  if (indices_->size() != input_->size()) {
    SampleConsensusModelPlane::selectWithinDistance(coefficients, threshold, inliers);
    return;
  }
  // a model of the wrong size selects nothing and leaves `inliers` as it is, as in PCL
  if (!isModelValid(coefficients)) return;
  // every point's distance at once (a loop the compiler vectorises), then the points within
  // the threshold, in order
  const PlaneDistance distance(coefficients);
  const pcl::PointXYZ* p = input_->points.data();
  std::vector<float> d(input_->size());
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = distance(p[i]);
  const float limit = LargestFloatBelow(threshold);
  inliers.clear();
  error_sqr_dists_.clear();
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (!(d[i] <= limit)) continue;
    inliers.push_back(static_cast<pcl::index_t>(i));
    error_sqr_dists_.push_back(static_cast<double>(d[i]));
  }
}

}  // namespace vwc::core
