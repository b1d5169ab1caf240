// Pinhole camera with Brown distortion: the projection of Eq. 4.1-4.3 (§4.2.3).
//
// The thesis prints Eq. 4.1 and 4.3 with typos (PIPELINE.md, step 1); the intended model is
//   x = fx * (X/Z) * (r_d/r_u) + cx,   y = fy * (Y/Z) * (r_d/r_u) + cy,
//   r_u = sqrt((X^2 + Y^2) / Z^2),     r_d = r_u + k1 r_u^3 + k2 r_u^5 + k3 r_u^7.
// The tangential terms p1, p2 of Brown's model are kept as well (zero reduces this to Eq. 4.3),
// because the Tango calibration of the Phab 2 Pro carries them.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

namespace vwc::core {

struct Intrinsics {
  int width_px = 224;      // native image width (§4.4.1)
  int height_px = 172;     // native image height (§4.4.1)
  double fx_px = 216.026;  // focal length x, Phab 2 Pro Tango calibration
  double fy_px = 216.026;  // focal length y
  double cx_px = 111.951;  // principal point x
  double cy_px = 85.5796;  // principal point y
  double k1 = -0.155455;   // radial, Eq. 4.3
  double k2 = -1.28213;    // radial, Eq. 4.3
  double p1 = 8.59888e-4;  // tangential (Brown)
  double p2 = 0.00116285;  // tangential (Brown)
  double k3 = 2.74844;     // radial, Eq. 4.3

  bool HasDistortion() const { return k1 != 0 || k2 != 0 || k3 != 0 || p1 != 0 || p2 != 0; }
};

// Why a camera cannot be used, or "" if it can: a size within 1..input::kMaxImageSidePx, finite
// positive focal lengths, the principal point inside the image, finite distortion of a sane size.
std::string IntrinsicsProblem(const Intrinsics& K);

// Why a gravity vector (any unit, pointing down) cannot be used, or "" if it can: finite
// components, a finite non-zero length (1e200 in each component overflows it).
std::string GravityProblem(const Eigen::Vector3d& gravity);

// Normalised undistorted image coordinates (X/Z, Y/Z) -> distorted normalised coordinates.
// Inline: it runs for every point of every frame.
inline Eigen::Vector2d Distort(const Intrinsics& K, const Eigen::Vector2d& u) {
  const double x = u.x(), y = u.y();
  const double r2 = x * x + y * y;
  // Eq. 4.3 divided by r_u: r_d / r_u = 1 + k1 r^2 + k2 r^4 + k3 r^6
  const double radial = 1.0 + r2 * (K.k1 + r2 * (K.k2 + r2 * K.k3));
  // Brown's tangential terms
  const double dx = 2.0 * K.p1 * x * y + K.p2 * (r2 + 2.0 * x * x);
  const double dy = K.p1 * (r2 + 2.0 * y * y) + 2.0 * K.p2 * x * y;
  return {x * radial + dx, y * radial + dy};
}

// Inverse of Distort by fixed-point iteration with a Newton polish; accurate to 1e-12.
Eigen::Vector2d Undistort(const Intrinsics& K, const Eigen::Vector2d& distorted);

// Eq. 4.1-4.3: a point in the depth-camera frame to continuous pixel coordinates (pixel centres
// at integers). Empty when the point is not in front of the camera.
std::optional<Eigen::Vector2d> Project(const Intrinsics& K, const Eigen::Vector3d& p_camera);

// The unit-z ray (X/Z, Y/Z, 1) of a pixel position: the inverse of Project up to depth.
Eigen::Vector3d PixelRay(const Intrinsics& K, const Eigen::Vector2d& pixel);

}  // namespace vwc::core
