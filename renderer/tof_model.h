// The time-of-flight sensor model: from a clean depth image to the unordered XYZC cloud the phone
// delivers, with per-point ground truth. Each effect of ToFNoiseParams is switchable and seeded.
// Per pixel with a surface, r = z * |ray| being the range the light travels along its ray:
//
//   amplitude   a = reflectivity * cos(incidence) * cos^n(off axis) / (r / 1 m)^2
//   ambient     b = reflectivity * ambient_klux * ambient_amplitude_per_klux: the ambient light
//               the surface reflects into the pixel; it adds shot noise, not signal
//   effective   a_eff = a / (1 + (a_read + b) / a): the amplitude of a shot-noise-limited camera
//   amplitude   with the same noise, a_read the read noise as an amplitude (Lange & Seitz 2001:
//               sigma_phase ~ sqrt(a + b + a_read) / a); a_eff = a without read noise and ambient
//   saturation  no return where a + b > saturation_amplitude (close, bright surfaces)
//   specular    no return from specular materials (the light is mirrored away)
//   dropout     P(return) = logistic((ln a_eff - ln dropout_amplitude) / dropout_softness): the
//               device's confidence filter; dark, far, grazing and sunlit surfaces drop out more;
//               a = 0 never returns (with noise on)
//   multipath   the range of every pixel is pulled long by the light that bounced off a second
//               visible surface first (renderer/multipath.h)
//   motion      with a second image of the end of the exposure: the four raw phase images
//               k = 0..3 are taken at k/3 of the exposure, each seeing its depth r_k and
//               amplitude a_k (the surface moved linearly, or the nearer image's surface where
//               the two differ); the phase is the 4-bucket estimate
//               atan2(a_1 sin psi_1 + a_3 sin psi_3, a_0 cos psi_0 + a_2 cos psi_2), psi_k the
//               round-trip phase of r_k - r_0 (Lange 2000, Eq. 2.12): pixels that change surface
//               during the exposure get mixed depths and are flagged flying
//   flying      a pixel whose 4-neighbour's clean depth differs by more than flying_threshold_m
//               returns, with flying_probability, the phasor sum of both returns: a fraction w
//               (uniform) of its footprint on the neighbour, (1 - w) a_own e^{i phi_own} +
//               w a_nb e^{i phi_nb} at the modulation frequency (mixed_pixels; off: the depth
//               mixed uniformly, w of the way); it stays labelled with its own surface and is
//               flagged flying. A neighbour that sends no light back cannot mix into it.
//   axial noise r += N(0, sigma^2) along the ray, i.e. z += N(0, sigma^2) / |ray|, with
//               sigma = sqrt(sigma_floor^2 + sigma_ref^2 * sigma_ref_amplitude / a_eff)
//               (shot noise in quadrature with a floor; without read noise a constant fraction
//               of the depth, ~ r^2 where read noise dominates)
//   wrapping    the measured range wraps at unambiguous_range_m: r - U * floor(r / U)
//   range       no return when the measured z is below min_range_m (saturation, §4.4.1) or
//               beyond max_range_m; a measured z <= 0 never returns
//   confidence  C = 1 - exp(-a_eff / confidence_amplitude), in [0, 1)
//   point       (X, Y, Z) = z_measured * ray (depth-camera frame: x right, y down, z forward)
//
// Noise off: the clean depth of every pixel that sends light back, within the range limits.
// Per-pixel arithmetic is in float (the depth noise is millimetres). P(return), sigma(a_eff) and
// C depend on the effective amplitude alone: ToFModel tabulates them at 32 amplitudes per octave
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
//   block 1, Low32   flying mix: UnitUniform, the fraction w of the footprint on the neighbour
// Block 1 is only hashed at edge pixels. So the output does not depend on the order of the work,
// and one effect off leaves the others' numbers alone.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <future>
#include <optional>
#include <vector>

#include "core/sensor_frame.h"
#include "renderer/depth_image.h"
#include "renderer/multipath.h"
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
// What a frame's exposure holds besides the clean image at its start.
struct Exposure {
  const DepthImage* late = nullptr;  // the clean image at its end, for motion (null: none)
  // MultipathShiftM of the start, under way on another thread (not valid: computed here)
  std::shared_future<std::vector<float>> multipath_shift_m;
};

class ToFModel {
 public:
  // Throws std::invalid_argument on an impossible parameter (naming the field).
  ToFModel(const SensorProfile& profile, std::vector<Surface> surfaces);

  // `noise_on` false gives the clean returns: no axial noise, dropout or flying pixels, but the
  // range limits and specular holes still apply, so that a hole stays a hole.
  // Same inputs and seed -> identical output. Points come in row-major pixel order. Throws
  // std::invalid_argument when the image does not match the intrinsics or holds an object id
  // beyond the surface table.
  // `exposure`: what else the frame's exposure holds (the end-of-exposure image for motion, the
  // multipath shift computed ahead).
  ToFOutput Apply(DepthImage clean, bool noise_on, std::uint64_t seed, std::uint64_t frame_index,
                  const Exposure& exposure = {}) const;
  // The same points without their ground truth (what a pipeline run with nothing to score needs).
  std::vector<core::PointXYZC> Points(const DepthImage& clean, bool noise_on, std::uint64_t seed,
                                      std::uint64_t frame_index,
                                      const Exposure& exposure = {}) const;
  // Whether the model wants the end-of-exposure image (the motion effect is on).
  bool WantsLateImage() const { return profile_.motion.enabled; }
  // Whether multipath acts with noise on, and its range shift of the clean image at the start of
  // the exposure (Multipath::RangeShiftM), for a caller that computes it ahead, e.g. on another
  // core while it renders the end of the exposure.
  bool HasMultipath() const { return multipath_.has_value(); }
  std::vector<float> MultipathShiftM(const DepthImage& clean) const;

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
    bool wrapping = false;
    bool multipath = false;
  };
  // Per pixel, what comes before the rows: the depth the light measures before the noise
  // (multipath and motion), and whether motion mixed two surfaces.
  struct FramePrepass {
    std::vector<float> z_m;
    std::vector<std::int32_t> motion_mixed;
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
  void SurvivorResponses(const float* base_z_m, const std::int32_t* mixed, RowScratch& row) const;
  void RowEdges(const DepthImage& clean, int v, RowScratch& row) const;
  bool FlyingPartner(const DepthImage& clean, int u, int v, std::size_t& partner) const;
  float RawAmplitude(const DepthImage& clean, std::size_t i) const;
  void SurvivorFlying(const DepthImage& clean, const float* base_z_m, int v, const CounterRng& rng,
                      RowScratch& row) const;
  template <bool kWrap>
  void RowReturns(RowScratch& row) const;
  FramePrepass Prepass(const DepthImage& clean, const Exposure& exposure, const Effects& e) const;
  void MotionDepths(const DepthImage& early, const DepthImage& late, FramePrepass& out) const;
  void CheckImage(const DepthImage& clean) const;
  // emit_row(row) for every row of the image, top to bottom, with the row's returns in order
  template <typename EmitRow>
  void ForEachRow(const DepthImage& clean, bool noise_on, std::uint64_t seed,
                  std::uint64_t frame_index, const Exposure& exposure, EmitRow&& emit_row) const;

  SensorProfile profile_;
  // by object id
  std::vector<float> light_reflectivity_;  // NaN: no surface, or a specular hole
  std::vector<PointTruth> truth_;          // id, class and walkable; pixel and flying per point
  // per native pixel, row-major
  std::vector<Eigen::Vector3f> rays_;      // PixelRay of the distorted camera
  std::vector<float> inverse_ray_length_;  // 1 / |ray|: depth = range / |ray|
  std::vector<float> amplitude_scale_;     // cos^n off axis / |ray|^2: a = refl * cos * it / z^2
  std::optional<Multipath> multipath_;     // with the multipath switch on
  // at 32 amplitudes per octave, 2^-24 .. 2^6 (the last one repeated)
  std::vector<float> return_probability_;
  std::vector<Response> response_;
  // at 32 probabilities per octave, 2^-33 .. 2^-1 (NormalDeviate)
  std::vector<QuantileNode> normal_quantile_;
  float near_limit_m_ = 0;              // min_range_m rounded up to a float (range_limits off: 0)
  float far_limit_m_ = 0;               // max_range_m rounded down (range_limits off: infinity)
  std::int64_t flying_threshold_ = 0;   // flying_probability * 2^32
  float read_amplitude_ = 0;            // a_read (read_noise off: 0)
  float ambient_per_reflectivity_ = 0;  // b / reflectivity (ambient_light off: 0)
  float saturation_amplitude_ = 0;      // a + b beyond this saturates (saturation off: infinity)
  float wrap_range_m_ = 0;              // unambiguous range
  float round_trip_turns_per_m_ = 0;    // 2 f / c: phase turns per metre of range
};

// The model's axial sigma (along the ray) at an amplitude; infinite at a <= 0.
double AxialSigmaM(const ToFNoiseParams& noise, double amplitude);
// The model's return probability at an amplitude (dropout only); 0 at a <= 0.
double ReturnProbability(const ToFNoiseParams& noise, double amplitude);
// a = reflectivity * cos(incidence) / range^2, range in metres along the ray (z * |ray|).
double Amplitude(double reflectivity, double cos_incidence, double range_m);
// C = 1 - exp(-a / confidence_amplitude).
double Confidence(const ToFNoiseParams& noise, double amplitude);
// a_eff = a / (1 + (a_read + b) / a), b the ambient of a surface of this reflectivity.
double EffectiveAmplitude(const ToFNoiseParams& noise, double amplitude, double reflectivity);

}  // namespace vwc::renderer
