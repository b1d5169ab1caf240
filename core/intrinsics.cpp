#include "core/intrinsics.h"

#include <Eigen/Dense>
#include <cmath>

#include "core/input/input_limits.h"

namespace vwc::core {

namespace {

// Jacobian of Distort, for the Newton steps of Undistort.
Eigen::Matrix2d DistortJacobian(const Intrinsics& K, const Eigen::Vector2d& u) {
  const double x = u.x(), y = u.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (K.k1 + r2 * (K.k2 + r2 * K.k3));
  const double dradial_dr2 = K.k1 + r2 * (2.0 * K.k2 + 3.0 * r2 * K.k3);
  Eigen::Matrix2d J;
  J(0, 0) = radial + 2.0 * x * x * dradial_dr2 + 2.0 * K.p1 * y + 6.0 * K.p2 * x;
  J(0, 1) = 2.0 * x * y * dradial_dr2 + 2.0 * K.p1 * x + 2.0 * K.p2 * y;
  J(1, 0) = 2.0 * x * y * dradial_dr2 + 2.0 * K.p1 * x + 2.0 * K.p2 * y;
  J(1, 1) = radial + 2.0 * y * y * dradial_dr2 + 6.0 * K.p1 * y + 2.0 * K.p2 * x;
  return J;
}

}  // namespace

Eigen::Vector2d Undistort(const Intrinsics& K, const Eigen::Vector2d& d) {
  Eigen::Vector2d u = d;
  for (int i = 0; i < 20; ++i) {
    // Newton step on Distort(u) - d = 0
    const Eigen::Vector2d residual = Distort(K, u) - d;
    if (residual.squaredNorm() < 1e-26) break;
    u -= DistortJacobian(K, u).inverse() * residual;
  }
  return u;
}

std::optional<Eigen::Vector2d> Project(const Intrinsics& K, const Eigen::Vector3d& p) {
  if (!(p.z() > 0.0)) return std::nullopt;
  // Eq. 4.2: normalised undistorted coordinates
  const Eigen::Vector2d normalised(p.x() / p.z(), p.y() / p.z());
  // Eq. 4.3 and the tangential terms
  const Eigen::Vector2d distorted = Distort(K, normalised);
  // Eq. 4.1
  return Eigen::Vector2d(K.fx_px * distorted.x() + K.cx_px, K.fy_px * distorted.y() + K.cy_px);
}

Eigen::Vector3d PixelRay(const Intrinsics& K, const Eigen::Vector2d& pixel) {
  const Eigen::Vector2d distorted((pixel.x() - K.cx_px) / K.fx_px, (pixel.y() - K.cy_px) / K.fy_px);
  const Eigen::Vector2d u = Undistort(K, distorted);
  return {u.x(), u.y(), 1.0};
}

std::string IntrinsicsProblem(const Intrinsics& K) {
  // the limits of core/input/input_limits.h (core includes nothing from scenes)
  constexpr double kMaxDistortion = 1e3;
  if (K.width_px < 1 || K.height_px < 1 || K.width_px > input::kMaxImageSidePx ||
      K.height_px > input::kMaxImageSidePx)
    return "the image size must be 1 to " + std::to_string(input::kMaxImageSidePx) +
           " pixels a side";
  if (!std::isfinite(K.fx_px) || !std::isfinite(K.fy_px) || !(K.fx_px > 0) || !(K.fy_px > 0))
    return "focal lengths must be positive finite numbers";
  if (!(K.cx_px >= 0 && K.cx_px <= K.width_px) || !(K.cy_px >= 0 && K.cy_px <= K.height_px))
    return "the principal point must lie inside the image";
  for (double k : {K.k1, K.k2, K.p1, K.p2, K.k3})
    if (!(std::abs(k) <= kMaxDistortion))
      return "distortion coefficients must be finite, |k| <= 1000";
  return "";
}

std::string GravityProblem(const Eigen::Vector3d& g) {
  if (!g.allFinite()) return "must be finite";
  // the length as the pipeline computes it: it must neither overflow nor vanish
  const double norm = g.norm();
  if (!std::isfinite(norm) || !(norm > 0) || !std::isfinite(1.0 / norm))
    return "must be a non-zero vector of finite length";
  return "";
}

}  // namespace vwc::core
