// The time-of-flight sensor model: from a clean depth image to the unordered XYZC cloud the phone
// delivers, with per-point ground truth. Each effect of ToFNoiseParams is switchable and seeded.
// Per pixel with a surface, r = z * |ray| being the range the light travels along its ray:
//
//   amplitude   a = reflectivity * cos(incidence) / (r / 1 m)^2
//   specular    no return from specular materials (the light is mirrored away)
//   dropout     P(return) = logistic((ln a - ln dropout_amplitude) / dropout_softness): dark, far
//               and grazing surfaces drop out more; a = 0 never returns (with noise on)
//   flying      a pixel whose 4-neighbour's clean depth differs by more than flying_threshold_m
//               returns, with flying_probability, a depth mixed uniformly between its own surface
//               and that neighbour's (the one with the largest jump); it stays labelled with its
//               own surface and is flagged flying. A neighbour that sends no light back (nothing
//               hit, or a specular hole) cannot mix into it: the pixel keeps its own depth.
//   axial noise r += N(0, sigma(a)^2) along the ray, i.e. z += N(0, sigma(a)^2) / |ray|, with
//               sigma(a) = sqrt(sigma_floor^2 + sigma_ref^2 * sigma_ref_amplitude / a)
//               (shot noise in quadrature with a floor; as a ~ 1/r^2 it is a constant fraction
//               of the depth: sigma_ref at sigma_ref_amplitude)
//   range       no return when the measured z is below min_range_m (saturation, §4.4.1) or
//               beyond max_range_m; a measured z <= 0 never returns
//   confidence  C = 1 - exp(-a / confidence_amplitude), in [0, 1)
//   point       (X, Y, Z) = z_measured * ray (depth-camera frame: x right, y down, z forward)
//
// Noise off: the clean depth of every pixel that sends light back, within the range limits.
// P(return), sigma(a) and C depend on the amplitude alone: ToFModel tabulates them at 32
// amplitudes per octave (2^-24 .. 2^6, clamped outside) and interpolates linearly, so a pixel
// costs a table lookup instead of log, exp and sqrt (relative error < 1e-4).
// Randomness: CounterRng(seed, frame_index), one stream per effect keyed by the pixel index, so
// the output does not depend on the order of the work and one effect off leaves the others alone.
#pragma once

#include <Eigen/Core>
#include <cstdint>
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
  std::vector<PointTruth> points;      // parallel to SensorFrame::points
  DepthImage clean;                    // per pixel clean depth, incidence and object id
  std::vector<std::uint8_t> semantic;  // per pixel class (scenes::SemanticClass values)
};

struct ToFOutput {
  std::vector<core::PointXYZC> points;
  GroundTruth truth;
};

// The sensor: the profile's noise applied to clean depth images. Holds the per-pixel rays of
// the distorted camera (computed once), so applying it costs one pass over the pixels. Apply is
// const and keeps no state: one model may serve several threads.
class ToFModel {
 public:
  // Throws std::invalid_argument on an impossible parameter (naming the field).
  ToFModel(const SensorProfile& profile, std::vector<Surface> surfaces);

  // `noise_on` false gives the clean returns: no axial noise, dropout or flying pixels, but the
  // range limits and specular holes still apply, so that a hole stays a hole.
  // Same inputs and seed -> identical output. Points come in row-major pixel order. Throws
  // std::invalid_argument when the image does not match the intrinsics or holds an object id
  // beyond the surface table.
  ToFOutput Apply(DepthImage clean, bool noise_on, std::uint64_t seed,
                  std::uint64_t frame_index) const;
  // The same points without their ground truth (what a pipeline run with nothing to score needs).
  std::vector<core::PointXYZC> Points(const DepthImage& clean, bool noise_on, std::uint64_t seed,
                                      std::uint64_t frame_index) const;

  const SensorProfile& Profile() const { return profile_; }

 private:
  // The sensor's response to an amplitude, tabulated once from the functions below.
  struct Response {
    float return_probability = 0;
    float sigma_m = 0;  // axial sigma, along the ray
    float confidence = 0;
  };
  // What the per-pixel pass needs of an object id, derived once from the surface table.
  struct ObjectResponse {
    float reflectivity = 0;
    bool sends_light = false;  // a surface, and not a specular hole
    PointTruth truth;          // id, class and walkable; pixel and flying are set per point
  };
  struct Measurement {
    float z_m = 0;        // measured depth along the optical axis
    float amplitude = 0;  // a of the pixel's own surface
    Response response;
    bool flying = false;
  };
  Response ResponseAt(float amplitude) const;
  bool SendsLightBack(const DepthImage& clean, std::size_t i) const;
  bool FlyingPartner(const DepthImage& clean, int u, int v, float& partner_z_m) const;
  bool ApplyNoise(const DepthImage& clean, int u, int v, const CounterRng& rng,
                  Measurement& m) const;
  bool Measure(const DepthImage& clean, int u, int v, bool noise_on, const CounterRng& rng,
               Measurement& m) const;
  void CheckImage(const DepthImage& clean) const;
  // emit(pixel, point, flying) for every pixel that returns, in row-major order
  template <typename Emit>
  void ForEachReturn(const DepthImage& clean, bool noise_on, std::uint64_t seed,
                     std::uint64_t frame_index, Emit&& emit) const;

  SensorProfile profile_;
  std::vector<ObjectResponse> objects_;    // by object id
  std::vector<Eigen::Vector3f> rays_;      // PixelRay of every native pixel, row-major
  std::vector<float> ray_length_;          // |ray|: range = z * |ray|
  std::vector<float> inverse_ray_length_;  // 1 / |ray|: depth = range / |ray|
  std::vector<float> illumination_;        // cos^n of the ray's angle off the optical axis
  std::vector<Response> response_;         // at 32 amplitudes per octave (ResponseAt)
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
