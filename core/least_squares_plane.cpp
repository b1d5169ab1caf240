#include "core/least_squares_plane.h"

#include <Eigen/Eigenvalues>

namespace vwc::core {

PlaneFit PlaneMoments::Fit() const {
  // 1. the centroid
  const double n = static_cast<double>(n_);
  const Eigen::Vector3d mean = sum_ / n;
  PlaneFit fit;
  fit.centroid = origin_ + mean;
  // 2. the scatter about it: the sums about the first point, less the mean's part
  Eigen::Matrix3d scatter;
  scatter << xx_, xy_, xz_, xy_, yy_, yz_, xz_, yz_, zz_;
  scatter -= n * mean * mean.transpose();
  // 3. the normal: the direction of least spread
  fit.normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(0);
  return fit;
}

PlaneFit FitPlane(const std::vector<Eigen::Vector3d>& points) {
  PlaneMoments moments;
  for (const Eigen::Vector3d& p : points) moments.Add(p);
  return moments.Fit();
}

}  // namespace vwc::core
