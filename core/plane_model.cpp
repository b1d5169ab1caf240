#include "core/plane_model.h"

#include <cmath>

namespace vwc::core {

namespace {

// The largest float f with double(f) < threshold: |s| < threshold  <=>  |s| <= f.
float LargestFloatBelow(double threshold) {
  const float f = static_cast<float>(threshold);
  return static_cast<double>(f) < threshold ? f : std::nextafter(f, -HUGE_VALF);
}

}  // namespace

// No fused multiply-adds (a build for a CPU with FMA would otherwise contract a x + c z and
// round differently from PCL's library).
__attribute__((optimize("fp-contract=off"))) std::size_t PlaneModel::countWithinDistance(
    const Eigen::VectorXf& coefficients, double threshold) const {
  // a model of the wrong size counts nothing, as in PCL
  if (!isModelValid(coefficients)) return 0;
  // PCL's own count when the model looks at a subset of the cloud
  if (indices_->size() != input_->size())
    return SampleConsensusModelPlane::countWithinDistance(coefficients, threshold);
  const float a = coefficients[0], b = coefficients[1], c = coefficients[2], d = coefficients[3];
  const float limit = LargestFloatBelow(threshold);
  const pcl::PointXYZ* p = input_->points.data();
  const std::size_t n = input_->size();
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float s = (a * p[i].x + c * p[i].z) + (b * p[i].y + d);
    count += std::abs(s) <= limit;
  }
  return count;
}

__attribute__((optimize("fp-contract=off"))) void PlaneModel::Distances(
    const Eigen::VectorXf& coefficients, std::vector<float>& out) const {
  const float a = coefficients[0], b = coefficients[1], c = coefficients[2], d = coefficients[3];
  const pcl::PointXYZ* p = input_->points.data();
  out.resize(input_->size());
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = std::abs((a * p[i].x + c * p[i].z) + (b * p[i].y + d));
}

void PlaneModel::selectWithinDistance(const Eigen::VectorXf& coefficients, double threshold,
                                      pcl::Indices& inliers) {
  // PCL's own selection for a wrong-size model or a subset of the cloud
  if (!isModelValid(coefficients) || indices_->size() != input_->size()) {
    SampleConsensusModelPlane::selectWithinDistance(coefficients, threshold, inliers);
    return;
  }
  // every point's distance at once, then the points within the threshold, in order
  std::vector<float> distance;
  Distances(coefficients, distance);
  const float limit = LargestFloatBelow(threshold);
  inliers.clear();
  error_sqr_dists_.clear();
  for (std::size_t i = 0; i < distance.size(); ++i) {
    if (!(distance[i] <= limit)) continue;
    inliers.push_back(static_cast<pcl::index_t>(i));
    error_sqr_dists_.push_back(static_cast<double>(distance[i]));
  }
}

}  // namespace vwc::core
