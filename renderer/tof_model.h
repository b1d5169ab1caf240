// The time-of-flight sensor model: from a clean depth image to the unordered XYZC cloud the phone
// delivers, with per-point ground truth. Each effect of ToFNoiseParams is switchable and seeded.
// Per pixel with a surface, with r = z * |ray| the range the light travels along the pixel's ray:
//
//   amplitude   a = reflectivity * cos(incidence) / (r / 1 m)^2
//   specular    no return from specular materials (the light is mirrored away)
//   dropout     P(return) = logistic((ln a - ln dropout_amplitude) / dropout_softness); a = 0
//               never returns (dark, far and grazing surfaces drop out more)
//   flying      a pixel whose 4-neighbour's clean depth jumps by more than flying_threshold_m
//               returns, with flying_probability, a depth mixed uniformly between its own surface
//               and that neighbour's (the neighbour with the largest jump). A neighbour that sends
//               no light back (no surface, or a specular hole) cannot mix into the pixel.
//   axial noise range += N(0, sigma(a)^2) along the ray, with
//               sigma(a) = sqrt(sigma_floor^2 + sigma_ref^2 * sigma_ref_amplitude / a)
//               (shot noise in quadrature with a floor: with a ~ 1/r^2 it is a constant fraction
//               of the depth, sigma_ref at sigma_ref_amplitude)
//   range       no return when the measured depth z is below min_range_m (saturation, §4.4.1) or
//               beyond max_range_m; a measured z <= 0 never returns
//   confidence  C = 1 - exp(-a / confidence_amplitude), in [0, 1)
//   point       (X, Y, Z) = z_measured * ray (depth-camera frame: x right, y down, z forward)
//
// Randomness: CounterRng(seed, frame_index), one stream per effect keyed by the pixel index.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/sensor_frame.h"
#include "renderer/depth_image.h"
#include "renderer/random.h"
#include "renderer/sensor_profile.h"
#include "scenes/scene.h"

namespace vwc::renderer {

// What the sensor needs to know of the surface behind an object id.
struct Surface {
  double reflectivity = 0.5;
  bool specular = false;
  scenes::SemanticClass semantic = scenes::SemanticClass::kNone;
};
// Indexed by object id; entry 0 and ids without an object: reflectivity 0, class kNone.
// Throws std::invalid_argument when an object names a material the scene does not have.
std::vector<Surface> SurfaceTable(const scenes::Scene& scene);

// Ground truth of one returned point.
struct PointTruth {
  std::uint32_t pixel = 0;      // v * width + u in the native image
  std::uint16_t object_id = 0;  // surface the pixel's ray hits in the clean geometry
  scenes::SemanticClass semantic = scenes::SemanticClass::kNone;
  bool walkable = false;  // the floor the user stands on (scenes::IsWalkable)
  bool flying = false;    // a mixed pixel: its depth lies between two surfaces
};

struct GroundTruth {
  std::vector<PointTruth> points;  // parallel to SensorFrame::points
  DepthImage clean;                // per pixel clean depth, incidence and object id
  std::vector<std::uint8_t> semantic;  // per pixel class (scenes::SemanticClass values)
};

struct ToFOutput {
  std::vector<core::PointXYZC> points;
  GroundTruth truth;
};

// The sensor: the profile's noise applied to clean depth images. Holds the per-pixel rays of
// the distorted camera (computed once), so applying it costs one pass over the pixels.
class ToFModel {
 public:
  // Throws std::invalid_argument on an impossible parameter (naming the field).
  ToFModel(const SensorProfile& profile, std::vector<Surface> surfaces);

  // `noise_on` false gives the clean returns: no axial noise, dropout or flying pixels, but the
  // range limits and specular holes still apply, so that a hole stays a hole.
  // Same inputs and seed -> identical output. Points come in row-major pixel order. Throws
  // std::invalid_argument when the image does not match the intrinsics or holds an object id
  // beyond the surface table.
  ToFOutput Apply(const DepthImage& clean, bool noise_on, std::uint64_t seed,
                  std::uint64_t frame_index) const;

  const SensorProfile& Profile() const { return profile_; }

 private:
  struct Measurement {
    float z_m = 0;          // measured depth along the optical axis
    double amplitude = 0;   // a of the pixel's own surface
    bool flying = false;
  };
  std::optional<Measurement> Measure(const DepthImage& clean, int u, int v, bool noise_on,
                                     const CounterRng& rng) const;
  bool ApplyNoise(const DepthImage& clean, int u, int v, const CounterRng& rng,
                  Measurement& m) const;
  std::optional<float> FlyingPartnerDepthM(const DepthImage& clean, int u, int v) const;
  bool SendsLightBack(const DepthImage& clean, std::size_t i) const;
  const Surface& SurfaceOf(std::uint16_t object_id) const;

  SensorProfile profile_;
  std::vector<Surface> surfaces_;
  std::vector<Eigen::Vector3f> rays_;  // PixelRay of every native pixel, row-major
  std::vector<float> ray_length_;      // |ray|: range = z * |ray|
};

// The model's axial sigma (along the ray) at an amplitude; infinite at a <= 0.
double AxialSigmaM(const ToFNoiseParams& noise, double amplitude);
// The model's return probability at an amplitude (dropout only); 0 at a <= 0.
double ReturnProbability(const ToFNoiseParams& noise, double amplitude);
// a = reflectivity * cos(incidence) / range^2, range in metres along the ray (z * |ray|).
double Amplitude(double reflectivity, double cos_incidence, double range_m);
// C = 1 - exp(-a / confidence_amplitude).
double Confidence(const ToFNoiseParams& noise, double amplitude);

}  // namespace vwc::renderer
