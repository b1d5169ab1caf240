// The time-of-flight sensor model: from a clean depth image to the unordered XYZC cloud the phone
// delivers, with per-point ground truth. Each effect of ToFNoiseParams is switchable and seeded.
//
//   amplitude   a = reflectivity * cos(incidence) / (z / 1 m)^2
//   axial noise sigma(a) = sigma_floor + sigma_ref * sqrt(sigma_ref_amplitude / a)  (shot noise:
//               with a ~ 1/z^2 it grows linearly with distance and falls with amplitude)
//   dropout     P(return) = logistic((ln a - ln dropout_amplitude) / dropout_softness)
//   range       no return below min_range_m (saturation, §4.4.1) or beyond max_range_m
//   flying      a pixel whose 4-neighbour jumps by more than flying_threshold_m returns, with
//               flying_probability, a depth mixed uniformly between the two surfaces
//   specular    no return from specular materials
//   confidence  C = 1 - exp(-a / confidence_amplitude)
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/sensor_frame.h"
#include "renderer/depth_image.h"
#include "renderer/sensor_profile.h"
#include "scenes/scene.h"

namespace vwc::renderer {

// What the sensor needs to know of the surface behind an object id.
struct Surface {
  double reflectivity = 0.5;
  bool specular = false;
  scenes::SemanticClass semantic = scenes::SemanticClass::kNone;
};
// Indexed by object id (entry 0: no surface).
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
  ToFModel(const SensorProfile& profile, std::vector<Surface> surfaces);

  // `noise_on` false gives the clean returns: no axial noise, dropout or flying pixels, but the
  // range limits and specular holes still apply, so that a hole stays a hole.
  // Same inputs and seed -> identical output.
  ToFOutput Apply(const DepthImage& clean, bool noise_on, std::uint64_t seed,
                  std::uint64_t frame_index) const;

  const SensorProfile& Profile() const { return profile_; }

 private:
  SensorProfile profile_;
  std::vector<Surface> surfaces_;
  std::vector<Eigen::Vector3f> rays_;  // PixelRay of every native pixel, row-major
};

// The model's axial sigma at an amplitude (for tests and documentation).
double AxialSigmaM(const ToFNoiseParams& noise, double amplitude);
// The model's return probability at an amplitude.
double ReturnProbability(const ToFNoiseParams& noise, double amplitude);
// a = reflectivity * cos(incidence) / z^2
double Amplitude(double reflectivity, double cos_incidence, double z_m);

}  // namespace vwc::renderer
