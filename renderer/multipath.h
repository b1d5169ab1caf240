// Multipath interference of a continuous-wave ToF camera, in the first-bounce approximation on
// the visible surfaces (Fuchs, "Multipath interference compensation in time-of-flight camera
// images", ICPR 2010; Jimenez et al., "Modeling and correction of multipath interference in time
// of flight cameras", Image and Vision Computing 32, 2014): besides its direct return, a pixel's
// surface point P receives the camera's light that a second visible surface point Q reflected
// first. Both are Lambertian; the indirect light travels r_Q + d_QP + r_P instead of 2 r_P, so
// its phasor arrives late and pulls the measured range long.
//
//   per sender Q (a pixel):  flux  Phi_Q = rho_Q * illumination_Q / (fx * fy * |ray_Q|^3)
//                             (the light its solid angle intercepts: range and incidence cancel)
//   at P:                     E_ind = sum_Q Phi_Q cos(a_Q) cos(a_P) / (pi d^2) * e^{i k (r_Q + d)}
//   direct:                   E_dir = illumination_P cos(theta_P) / r_P^2 (what a = rho E_dir is)
//   q = E_ind e^{-i k r_P} / E_dir,   range shift = arg(1 + q) / (2 k),   k = 2 pi f / c
//
// Cheaper than secondary rays and justified by the physics: the indirect light is an integral
// over large areas, so it varies slowly across the image. Senders and receivers are blocks of
// n x n pixels (their mean point, normal and summed flux); the receivers' vector irradiance
// V = sum_Q ... (Q - P) / d is interpolated bilinearly to every pixel and dotted with the
// pixel's own normal, so a floor pixel and a wall pixel in one corner block each take the light
// that reaches their own surface. The per-pixel step runs on the even pixel of every 2 x 2 cell;
// the other three take its shift where they see the same object (and compute their own where
// they do not), a quarter of the work for a field that changes over blocks, not pixels. Not
// modelled: occlusion between P and Q, surfaces outside the field of view (e.g. a table's
// underside), specular bounces.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "renderer/depth_image.h"

namespace vwc::renderer {

inline constexpr double kSpeedOfLight_m_s = 299792458.0;

struct MultipathSetup {
  int width_px = 0, height_px = 0;  // the image, row-major
  int block_px = 12;                // sender/receiver block size
  double modulation_frequency_hz = 80.32e6;
  double fx_px = 1, fy_px = 1;        // focal lengths of the camera
  std::vector<Eigen::Vector3f> rays;  // per pixel PixelRay (x, y, 1)
  std::vector<float> illumination;    // per pixel cos^n off axis
  std::vector<float> reflectivity;    // per object id, NaN: sends no light
};

// The camera's multipath model: the setup, and what every frame's senders share (per pixel the
// flux per unit reflectivity, and the block of each pixel).
class Multipath {
 public:
  explicit Multipath(MultipathSetup setup);
  // Per pixel, the range shift (metres along the ray) that the indirect light causes; 0 where
  // the pixel sees no surface.
  std::vector<float> RangeShiftM(const DepthImage& clean) const;

 private:
  MultipathSetup s_;
  std::vector<float> flux_per_reflectivity_;  // illumination / (fx fy |ray|^3)
  std::vector<std::uint32_t> block_of_pixel_;
  int block_columns_ = 0, block_rows_ = 0;
};

// floor(x) for |x| < 2^31, branch-free.
inline float FloorSmall(float x) {
  const float truncated = static_cast<float>(static_cast<int>(x));
  return truncated - static_cast<float>(truncated > x);
}

// sin and cos of 2 pi * turns, branch-free and inline (for the vectoriser), absolute error
// < 2e-6 (the series' 5e-7 and float rounding), for |turns| < 2^31.
inline void SinCosTurns(float turns, float& sin_out, float& cos_out) {
  // into [-1/2, 1/2] turns, then [-1/4, 1/4] by sin(pi - x) = sin x, cos(pi - x) = -cos x
  float t = turns - FloorSmall(turns + 0.5f);
  const float half = t > 0 ? 0.5f : -0.5f;
  const bool outer = std::abs(t) > 0.25f;
  t = outer ? half - t : t;
  // Taylor series to x^11 and x^10 on [-pi/2, pi/2]
  const float x = 2 * std::numbers::pi_v<float> * t, x2 = x * x;
  sin_out =
      x * (1 + x2 * (-1.0f / 6 + x2 * (1.0f / 120 + x2 * (-1.0f / 5040 +
                                                          x2 * (1.0f / 362880 - x2 / 39916800)))));
  const float c =
      1 + x2 * (-0.5f + x2 * (1.0f / 24 + x2 * (-1.0f / 720 + x2 * (1.0f / 40320 - x2 / 3628800))));
  cos_out = outer ? -c : c;
}

// atan2(y, x), branch-free: a minimax polynomial for atan on [0, 1] (Abramowitz & Stegun 4.4.49
// form), absolute error < 1e-5 rad; 0 at (0, 0).
inline float Atan2(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float big = ax > ay ? ax : ay, small = ax > ay ? ay : ax;
  const float t = big > 0 ? small / big : 0.0f, t2 = t * t;
  float r =
      t * (0.99997726f +
           t2 * (-0.33262347f +
                 t2 * (0.19354346f + t2 * (-0.11643287f + t2 * (0.05265332f - t2 * 0.01172120f)))));
  r = ay > ax ? std::numbers::pi_v<float> / 2 - r : r;
  r = x < 0 ? std::numbers::pi_v<float> - r : r;
  return y < 0 ? -r : r;
}

}  // namespace vwc::renderer
