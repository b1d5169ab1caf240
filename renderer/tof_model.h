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
// Per-pixel arithmetic is in float (the depth noise is millimetres). P(return), sigma(a) and C
// depend on the amplitude alone: ToFModel tabulates them at 32 amplitudes per octave
// (2^-24 .. 2^6, clamped outside) and interpolates linearly, so a pixel costs a table lookup
// instead of log, exp and sqrt (relative error < 1e-4).
// Randomness: CounterRng(seed, frame_index) gives every pixel two 64-bit blocks of random bits
// (CounterRng::Bits, keyed by the pixel index), each split into two independent 32-bit streams,
// one stream per effect:
//   block 0, High32  dropout: the pixel returns when the stream's top 24 bits, over 2^24, are
//                    below P(return)
//   block 0, Low32   axial noise N: its top bit picks the side of the mean, its other 31 bits a
//                    lower-tail probability p uniform in (0, 1/2], and |N| = -Q(p), Q the
//                    standard normal quantile, tabulated at 32 values of p per octave
//                    (2^-33 .. 2^-1) and linear in p between them: the CDF of N is exact at the
//                    nodes and within 2e-5 of the normal's between them; |N| <= 6.34
//   block 1, High32  flying chance: an edge pixel mixes when the stream is below
//                    flying_probability * 2^32
//   block 1, Low32   flying mix: UnitUniform, the fraction of the way from the pixel's clean
//                    depth to the neighbour's (the axial noise adds on top)
// Block 1 is only hashed at edge pixels. So the output does not depend on the order of the work,
// and one effect off leaves the others' numbers alone.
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
// the distorted camera and the response tables (computed once); applying it works row by row, a
// pass over the row's pixels (amplitude, dropout), then passes over the pixels that survive
// (noise, flying pixels, range limits). Apply is const and keeps no state: one model may serve
// several threads.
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
    float sigma_m = 0;  // axial sigma, along the ray
    float confidence = 0;
  };
  // A node of the normal quantile table: -Q(p) at the node's p and its rise to the next node.
  struct QuantileNode {
    float magnitude = 0;
    float rise = 0;
  };
  // The effects one call applies (noise_on and the profile's switches).
  struct Effects {
    bool noise = false;
    bool dropout = false;
    bool flying = false;
    bool axial = false;
  };
  // The working arrays of one call, reused row after row: per pixel of the row; per survivor, a
  // pixel that sends light back and passed dropout, in row order; per return, a survivor whose
  // measured depth is in range (the survivors' arrays compacted).
  struct RowScratch {
    explicit RowScratch(std::size_t width);
    std::vector<float> amplitude;           // per pixel
    std::vector<float> return_threshold;    // per pixel: P(return) * 2^24
    std::vector<std::int32_t> sends_light;  // per pixel: 1 where light comes back
    std::vector<std::int32_t> maybe_edge;   // per pixel: 0 where no jump can make it fly
    std::size_t survivors = 0;
    std::size_t returns = 0;
    std::vector<std::uint32_t> pixel;  // per survivor, then return: its index in the image
    std::vector<float> survivor_amplitude;
    std::vector<std::uint32_t> axial_bits;  // its axial-noise stream (block 0, Low32)
    std::vector<float> z_m;                 // its measured depth
    std::vector<float> confidence;
    std::vector<std::int32_t> flying;    // per survivor, then return: 1 where the depth is mixed
    std::vector<core::PointXYZC> point;  // per return
  };
  Effects EffectsOf(bool noise_on) const;
  float NormalDeviate(std::uint32_t bits) const;
  bool SendsLightBack(const DepthImage& clean, std::size_t i) const;
  template <bool kNoise>
  void RowAmplitudes(const DepthImage& clean, int v, RowScratch& row) const;
  template <bool kNoise, bool kDropout>
  void RowSurvivors(const DepthImage& clean, int v, const CounterRng& rng, RowScratch& row) const;
  template <bool kAxial>
  void SurvivorResponses(const DepthImage& clean, RowScratch& row) const;
  void RowEdges(const DepthImage& clean, int v, RowScratch& row) const;
  bool FlyingPartner(const DepthImage& clean, int u, int v, float& partner_z_m) const;
  void SurvivorFlying(const DepthImage& clean, int v, const CounterRng& rng, RowScratch& row) const;
  void RowReturns(RowScratch& row) const;
  void CheckImage(const DepthImage& clean) const;
  // emit_row(row) for every row of the image, top to bottom, with the row's returns in order
  template <typename EmitRow>
  void ForEachRow(const DepthImage& clean, bool noise_on, std::uint64_t seed,
                  std::uint64_t frame_index, EmitRow&& emit_row) const;

  SensorProfile profile_;
  // by object id
  std::vector<float> light_reflectivity_;  // NaN: no surface, or a specular hole
  std::vector<PointTruth> truth_;          // id, class and walkable; pixel and flying per point
  // per native pixel, row-major
  std::vector<Eigen::Vector3f> rays_;      // PixelRay of the distorted camera
  std::vector<float> inverse_ray_length_;  // 1 / |ray|: depth = range / |ray|
  std::vector<float> amplitude_scale_;     // cos^n off axis / |ray|^2: a = refl * cos * it / z^2
  // at 32 amplitudes per octave, 2^-24 .. 2^6 (the last one repeated)
  std::vector<float> return_probability_;
  std::vector<Response> response_;
  // at 32 probabilities per octave, 2^-33 .. 2^-1 (NormalDeviate)
  std::vector<QuantileNode> normal_quantile_;
  float near_limit_m_ = 0;             // min_range_m rounded up to a float (range_limits off: 0)
  float far_limit_m_ = 0;              // max_range_m rounded down (range_limits off: infinity)
  std::int64_t flying_threshold_ = 0;  // flying_probability * 2^32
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
