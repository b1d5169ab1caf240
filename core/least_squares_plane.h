// The least-squares plane of a set of points (total least squares): through their centroid, the
// normal along the smallest eigenvector of their scatter matrix. Used where a plane is refitted
// to the inliers of another (the hazard detector's trimmed floor plane, the sensor validation's
// plane estimator): every refit of the trimmed floor plane in one pass, no list of inliers.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace vwc::core {

struct PlaneFit {
  Eigen::Vector3d normal;    // unit; its sign is the caller's to choose
  Eigen::Vector3d centroid;  // a point of the plane: normal . (p - centroid) = 0
};

// The sums of a plane fit, taken one point at a time (no list of inliers to keep). The sums are
// taken about the first point, so points far from the origin lose no precision.
class PlaneMoments {
 public:
  void Add(const Eigen::Vector3d& p) {
    if (n_ == 0) origin_ = p;
    const Eigen::Vector3d r = p - origin_;
    ++n_, sum_ += r;
    xx_ += r.x() * r.x(), xy_ += r.x() * r.y(), xz_ += r.x() * r.z();
    yy_ += r.y() * r.y(), yz_ += r.y() * r.z(), zz_ += r.z() * r.z();
  }
  // The moments of `count` points whose offsets r from `origin` sum to `sum` and whose outer
  // products r r^T sum to `outer` (sums taken elsewhere, in one vectorised pass).
  static PlaneMoments FromSums(const Eigen::Vector3d& origin, std::size_t count,
                               const Eigen::Vector3d& sum, const Eigen::Matrix3d& outer) {
    PlaneMoments m;
    m.n_ = count, m.origin_ = origin, m.sum_ = sum;
    m.xx_ = outer(0, 0), m.xy_ = outer(0, 1), m.xz_ = outer(0, 2);
    m.yy_ = outer(1, 1), m.yz_ = outer(1, 2), m.zz_ = outer(2, 2);
    return m;
  }
  std::size_t Count() const { return n_; }
  PlaneFit Fit() const;  // of at least three points (fewer give no plane: the caller checks)

 private:
  std::size_t n_ = 0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero(), sum_ = Eigen::Vector3d::Zero();
  double xx_ = 0, xy_ = 0, xz_ = 0, yy_ = 0, yz_ = 0, zz_ = 0;  // symmetric: the upper triangle
};

// The plane of at least three points.
PlaneFit FitPlane(const std::vector<Eigen::Vector3d>& points);

}  // namespace vwc::core
