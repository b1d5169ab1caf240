#include "renderer/tof_model.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/intrinsics.h"
#include "core/ivdep.h"
#include "renderer/multipath.h"

namespace vwc::renderer {

namespace {

// The random blocks of a pixel (CounterRng::Bits): block 0 feeds dropout and axial noise, whose
// draws every returning pixel needs, block 1 the flying pixels, hashed at edge pixels only.
constexpr std::uint64_t kDropoutAxialBlock = 0;
constexpr std::uint64_t kFlyingBlock = 1;

// The response table: nodes at the floats 2^-24 .. 2^6 whose low 18 mantissa bits are zero,
// 32 per octave; between two nodes the float's bits are linear in the amplitude. The last node
// is repeated once, so that an amplitude clamped onto it still has a next node.
// Kept speed trick (issue 25): these tables and the normal quantile's below, read by the float's
// bits, against sigma(a), C(a), P(return) and Q(p) evaluated per pixel: `vwc render office_clutter
// --bench --frames 100`, 10 interleaved runs, load average 11 on 2 cores: 280 fps against 130
// (x2.1 pair by pair, the process's CPU time x1.46). They are also the sensor model's values: the
// functions evaluated directly would change the rendered bytes.
constexpr int kNodeShift = 23 - 5;
constexpr std::int32_t kNodeMask = (1 << kNodeShift) - 1;
constexpr float kNodeFraction = 1.0f / (1 << kNodeShift);  // of the low bits, per unit
constexpr std::uint32_t kFirstNodeBits = std::bit_cast<std::uint32_t>(0x1p-24f);
constexpr std::int32_t kLastNodeOffset =
    static_cast<std::int32_t>(std::bit_cast<std::uint32_t>(0x1p+6f) - kFirstNodeBits);
constexpr std::int32_t kLastNode = kLastNodeOffset >> kNodeShift;

// The normal quantile table: nodes at the same 32 floats per octave of p, from 2^-33 (the least
// p that 31 random bits give) to 1/2 (whose node has no rise).
constexpr std::uint32_t kFirstQuantileBits = std::bit_cast<std::uint32_t>(0x1p-33f);
constexpr std::uint32_t kLastQuantileNode =
    (std::bit_cast<std::uint32_t>(0x1p-1f) - kFirstQuantileBits) >> kNodeShift;

constexpr float kInfinity = std::numeric_limits<float>::infinity();
// The reflectivity of what sends no light back (no surface, a specular hole).
constexpr float kNoLight = std::numeric_limits<float>::quiet_NaN();

// The standard normal quantile, for the table: Acklam's rational approximation (relative error
// < 1.2e-9), refined by one Halley step on the exact CDF to double precision.
double NormalQuantile(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double kTail = 0.02425;
  double x = 0;
  if (p > kTail && p < 1 - kTail) {
    // central region: rational function of (p - 1/2)
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  } else {
    // tails: rational function of sqrt(-2 ln p), odd in p - 1/2
    const double q = std::sqrt(-2 * std::log(std::min(p, 1 - p)));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
    x = p < 0.5 ? x : -x;
  }
  // Halley's step on Phi(x) - p
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2 * M_PI) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

// The least float >= x, and the greatest <= x.
float RoundedUp(double x) {
  const float f = static_cast<float>(x);
  return f >= x ? f : std::nextafter(f, kInfinity);
}
float RoundedDown(double x) {
  const float f = static_cast<float>(x);
  return f <= x ? f : std::nextafter(f, -kInfinity);
}

// Linear interpolation from lo to hi.
float Lerp(float lo, float hi, float t) { return lo + t * (hi - lo); }

// Where an amplitude falls in the response table: node and fraction t of the way to the next.
struct TablePosition {
  std::int32_t node = 0;
  float t = 0;
};
TablePosition AmplitudePosition(float amplitude) {
  // the float's bits past the first node, clamped to the table: an amplitude below it onto the
  // first node, above it onto the last, which is repeated (a NaN or a < 0 onto either end:
  // callers mask those with a > 0)
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(amplitude);
  const std::int32_t offset =
      std::clamp(static_cast<std::int32_t>(bits - kFirstNodeBits), 0, kLastNodeOffset);
  return TablePosition{offset >> kNodeShift,
                       static_cast<float>(offset & kNodeMask) * kNodeFraction};
}

void Require(bool condition, const char* field, const char* rule) {
  if (!condition)
    throw std::invalid_argument(std::string("sensor profile: ") + field + " must be " + rule);
}

// The parameters the equations can work with (positive scales, a probability, an ordered range).
void CheckProfile(const SensorProfile& profile) {
  const ToFNoiseParams& n = profile.noise;
  Require(n.sigma_floor_m >= 0, "sigma_floor_m", ">= 0");
  Require(n.sigma_ref_m >= 0, "sigma_ref_m", ">= 0");
  Require(n.sigma_ref_amplitude > 0, "sigma_ref_amplitude", "> 0");
  Require(n.dropout_amplitude > 0, "dropout_amplitude", "> 0");
  Require(n.dropout_softness > 0, "dropout_softness", "> 0");
  Require(n.flying_threshold_m > 0, "flying_threshold_m", "> 0");
  Require(n.flying_probability >= 0 && n.flying_probability <= 1, "flying_probability",
          "in [0, 1]");
  Require(n.confidence_amplitude > 0, "confidence_amplitude", "> 0");
  Require(n.read_noise_amplitude >= 0, "read_noise_amplitude", ">= 0");
  Require(n.ambient_klux >= 0, "ambient_klux", ">= 0");
  Require(n.ambient_amplitude_per_klux >= 0, "ambient_amplitude_per_klux", ">= 0");
  Require(n.saturation_amplitude > 0, "saturation_amplitude", "> 0");
  Require(n.modulation_frequency_hz > 0, "modulation_frequency_hz", "> 0");
  Require(n.unambiguous_range_m > 0, "unambiguous_range_m", "> 0");
  Require(n.multipath_block_px >= 1, "multipath_block_px", ">= 1");
  Require(profile.motion.exposure_s >= 0, "motion.exposure_s", ">= 0");
  Require(profile.intrinsics.width_px > 0 && profile.intrinsics.height_px > 0, "intrinsics size",
          "> 0");
  Require(profile.min_range_m >= 0, "min_range_m", ">= 0");
  Require(profile.max_range_m > profile.min_range_m, "max_range_m", "> min_range_m");
}

// The noise budget's terms besides the signal, as amplitudes (tof_model.h): the read noise, and
// the ambient a surface reflects per unit of reflectivity; 0 where the effect is off.
double ReadNoiseAmplitude(const ToFNoiseParams& noise) {
  return noise.read_noise ? noise.read_noise_amplitude : 0.0;
}
double AmbientPerReflectivity(const ToFNoiseParams& noise) {
  return noise.ambient_light ? noise.ambient_klux * noise.ambient_amplitude_per_klux : 0.0;
}

bool HasSurface(const DepthImage& clean, std::size_t i) {
  const float z_m = clean.z_m[i];
  return clean.object_id[i] != 0 && z_m > 0 && z_m < std::numeric_limits<float>::infinity();
}

}  // namespace

double Amplitude(double reflectivity, double cos_incidence, double range_m) {
  // a = reflectivity * cos(incidence) / r^2
  return reflectivity * std::clamp(cos_incidence, 0.0, 1.0) / (range_m * range_m);
}

double AxialSigmaM(const ToFNoiseParams& noise, double amplitude) {
  if (!(amplitude > 0)) return std::numeric_limits<double>::infinity();
  // shot noise ~ 1/sqrt(a), sigma_ref at the reference amplitude
  const double shot_var =
      noise.sigma_ref_m * noise.sigma_ref_m * noise.sigma_ref_amplitude / amplitude;
  // in quadrature with the floor
  return std::sqrt(noise.sigma_floor_m * noise.sigma_floor_m + shot_var);
}

double ReturnProbability(const ToFNoiseParams& noise, double amplitude) {
  if (!(amplitude > 0)) return 0.0;
  // logistic in ln(a), one half at a50
  const double x = std::log(amplitude / noise.dropout_amplitude) / noise.dropout_softness;
  return 1.0 / (1.0 + std::exp(-x));
}

double EffectiveAmplitude(const ToFNoiseParams& noise, double amplitude, double reflectivity) {
  // the noise's amplitude terms besides the signal: read noise, the ambient's shot noise
  const double ambient = reflectivity * AmbientPerReflectivity(noise);
  return amplitude / (1 + (ReadNoiseAmplitude(noise) + ambient) / amplitude);
}

double Confidence(const ToFNoiseParams& noise, double amplitude) {
  // C = 1 - exp(-a / a_C), a >= 0
  return 1.0 - std::exp(-std::max(amplitude, 0.0) / noise.confidence_amplitude);
}

std::vector<Surface> SurfaceTable(const scenes::Scene& scene) {
  std::uint16_t max_id = 0;
  for (const scenes::SceneObject& o : scene.objects) max_id = std::max(max_id, o.id);
  // entry 0 and unused ids: no surface
  std::vector<Surface> table(max_id + 1, Surface{0.0, false, scenes::SemanticClass::kNone});
  for (const scenes::SceneObject& o : scene.objects) {
    if (o.material < 0 || o.material >= static_cast<int>(scene.materials.size()))
      throw std::invalid_argument("scene '" + scene.name + "': object '" + o.name +
                                  "' names material " + std::to_string(o.material) +
                                  ", the scene has " + std::to_string(scene.materials.size()));
    const scenes::Material& m = scene.materials[o.material];
    table[o.id] = Surface{m.reflectivity, m.specular, o.semantic};
  }
  return table;
}

ToFModel::ToFModel(const SensorProfile& profile, std::vector<Surface> surfaces)
    : profile_(profile) {
  CheckProfile(profile_);
  // per object id: the reflectivity of a surface that sends light back, and the truth of its points
  const std::size_t ids = std::max<std::size_t>(surfaces.size(), 1);
  light_reflectivity_.assign(ids, kNoLight);
  truth_.assign(ids, PointTruth{});
  for (std::size_t id = 1; id < surfaces.size(); ++id) {
    const Surface& s = surfaces[id];
    const bool specular_hole = profile_.noise.specular_holes && s.specular;
    light_reflectivity_[id] = specular_hole ? kNoLight : static_cast<float>(s.reflectivity);
    truth_[id] = PointTruth{0, static_cast<std::uint16_t>(id), s.semantic,
                            scenes::IsWalkable(s.semantic), false};
  }
  // the distorted camera's ray of every native pixel, row-major
  const core::Intrinsics& K = profile_.intrinsics;
  const std::size_t n = static_cast<std::size_t>(K.width_px) * K.height_px;
  rays_.reserve(n);
  inverse_ray_length_.reserve(n);
  amplitude_scale_.reserve(n);
  std::vector<float> illumination;  // cos^n off axis, for multipath
  illumination.reserve(n);
  for (int v = 0; v < K.height_px; ++v)
    for (int u = 0; u < K.width_px; ++u) {
      const Eigen::Vector3d ray = core::PixelRay(K, Eigen::Vector2d(u, v));
      rays_.push_back(ray.cast<float>());
      inverse_ray_length_.push_back(static_cast<float>(1 / ray.norm()));
      // cos of the angle off the axis is 1 / |ray| for a ray (x, y, 1); r^2 = z^2 |ray|^2
      const double falloff = std::pow(ray.norm(), -profile_.noise.illumination_falloff);
      amplitude_scale_.push_back(static_cast<float>(falloff / ray.squaredNorm()));
      illumination.push_back(static_cast<float>(falloff));
    }
  if (profile_.noise.multipath)
    multipath_.emplace(MultipathSetup{K.width_px, K.height_px, profile_.noise.multipath_block_px,
                                      profile_.noise.modulation_frequency_hz, K.fx_px, K.fy_px,
                                      rays_, std::move(illumination), light_reflectivity_});
  // the amplitude response at every table node, the last one twice
  for (std::int32_t k = 0; k <= kLastNode + 1; ++k) {
    const double a = std::bit_cast<float>(kFirstNodeBits + (std::min(k, kLastNode) << kNodeShift));
    return_probability_.push_back(static_cast<float>(ReturnProbability(profile_.noise, a)));
    response_.push_back(Response{static_cast<float>(AxialSigmaM(profile_.noise, a)),
                                 static_cast<float>(Confidence(profile_.noise, a))});
  }
  // -Q(p) at every quantile node, and its rise to the next
  for (std::uint32_t k = 0; k <= kLastQuantileNode; ++k) {
    const double p = std::bit_cast<float>(kFirstQuantileBits + (k << kNodeShift));
    normal_quantile_.push_back(QuantileNode{static_cast<float>(-NormalQuantile(p)), 0});
  }
  for (std::uint32_t k = 0; k < kLastQuantileNode; ++k)
    normal_quantile_[k].rise = normal_quantile_[k + 1].magnitude - normal_quantile_[k].magnitude;
  // the range limits as floats, rounded inwards: a float depth compares with them as with the
  // limits themselves (none: only z > 0 and finite)
  const bool limits = profile_.noise.range_limits;
  near_limit_m_ = limits ? RoundedUp(profile_.min_range_m) : 0.0f;
  far_limit_m_ = limits ? RoundedDown(profile_.max_range_m) : kInfinity;
  // the flying chance as a threshold on 32 random bits (2^32 at probability 1: always)
  flying_threshold_ = static_cast<std::int64_t>(profile_.noise.flying_probability * 0x1p32);
  // the noise terms, saturation and the phase
  const ToFNoiseParams& noise = profile_.noise;
  read_amplitude_ = static_cast<float>(ReadNoiseAmplitude(noise));
  ambient_per_reflectivity_ = static_cast<float>(AmbientPerReflectivity(noise));
  saturation_amplitude_ =
      noise.saturation ? static_cast<float>(noise.saturation_amplitude) : kInfinity;
  wrap_range_m_ = static_cast<float>(noise.unambiguous_range_m);
  round_trip_turns_per_m_ =
      static_cast<float>(2 * noise.modulation_frequency_hz / kSpeedOfLight_m_s);
}

ToFModel::RowScratch::RowScratch(std::size_t width)
    : amplitude(width),
      return_threshold(width),
      sends_light(width),
      maybe_edge(width),
      pixel(width),
      survivor_amplitude(width),
      axial_bits(width),
      z_m(width),
      confidence(width),
      flying(width),
      point(width) {}

inline ToFModel::Effects ToFModel::EffectsOf(bool noise_on) const {
  const ToFNoiseParams& noise = profile_.noise;
  return Effects{noise_on,
                 noise_on && noise.dropout,
                 noise_on && noise.flying_pixels,
                 noise_on && noise.axial_noise,
                 noise_on && noise.phase_wrapping,
                 noise_on && noise.multipath};
}

inline float ToFModel::NormalDeviate(std::uint32_t bits) const {
  // the low 31 bits: a lower-tail probability p, uniform in (0, 1/2]
  const float p =
      (static_cast<float>(static_cast<std::int32_t>(bits & 0x7fffffffu)) + 0.5f) * 0x1p-32f;
  // -Q(p) between the two nodes around p
  const std::uint32_t offset = std::bit_cast<std::uint32_t>(p) - kFirstQuantileBits;
  const QuantileNode& node = normal_quantile_[offset >> kNodeShift];
  const float t = static_cast<float>(static_cast<std::int32_t>(offset) & kNodeMask) * kNodeFraction;
  const float magnitude = node.magnitude + t * node.rise;
  // the top bit: which side of the mean
  return std::bit_cast<float>(std::bit_cast<std::uint32_t>(magnitude) ^ (bits & 0x80000000u));
}

inline bool ToFModel::SendsLightBack(const DepthImage& clean, std::size_t i) const {
  // a surface that is not a specular hole
  return HasSurface(clean, i) && !std::isnan(light_reflectivity_[clean.object_id[i]]);
}

// The per-pixel and per-survivor loops below are written for the vectoriser: selects instead of
// branches, and "ivdep": no pixel's result depends on another's. Kept speed trick (issue 25),
// with this file's float flags (CMakeLists.txt): without both, the same bytes but `vwc render
// office_clutter --sensor realistic --bench` x1.05-1.20 slower in fps (median of four
// interleaved runs of 8-16 pairs, x1.12; process CPU time x1.03-1.09), the default profile
// x1.02-1.04 (load average 11 on 2 cores): at the 10 % line, kept for the realistic sensor.
template <bool kNoise>
inline void ToFModel::RowAmplitudes(const DepthImage& clean, int v, RowScratch& row) const {
  const std::size_t first = clean.Index(0, v), width = row.amplitude.size();
  VWC_IVDEP
  for (std::size_t u = 0; u < width; ++u) {
    const std::size_t i = first + u;
    const float z_m = clean.z_m[i];
    // cos(incidence) clamped to [0, 1] (a NaN to 0)
    const float cos_raw = clean.cos_incidence[i];
    const float cos_positive = cos_raw > 0.0f ? cos_raw : 0.0f;
    const float cos_incidence = cos_positive < 1.0f ? cos_positive : 1.0f;
    // a = reflectivity * cos(incidence) * cos^n(off axis) / (z |ray|)^2
    const float reflectivity = light_reflectivity_[clean.object_id[i]];
    const float a = reflectivity * cos_incidence * amplitude_scale_[i] / (z_m * z_m);
    // the ambient it reflects, and the effective amplitude of the noise budget (a without
    // read noise and ambient; 0 at a = 0)
    const float b = reflectivity * ambient_per_reflectivity_;
    const float a_eff = kNoise ? a / (1 + (read_amplitude_ + b) / a) : a;
    row.amplitude[u] = a_eff;
    // P(return) between the table nodes around a_eff, in units of 2^-24
    const TablePosition at = AmplitudePosition(a_eff);
    row.return_threshold[u] =
        Lerp(return_probability_[at.node], return_probability_[at.node + 1], at.t) * 0x1p24f;
    // light comes back from a surface that is not a specular hole (kNoLight and a NaN depth
    // fail every comparison); with the noise on, only with some amplitude and unsaturated
    row.sends_light[u] = !std::isnan(reflectivity) & (z_m > 0) & (z_m < kInfinity) &
                         ((!kNoise) | ((a > 0) & (a + b <= saturation_amplitude_)));
  }
}

inline void ToFModel::RowEdges(const DepthImage& clean, int v, RowScratch& row) const {
  const std::size_t first = clean.Index(0, v), width = row.maybe_edge.size();
  // on the image's border every pixel may be an edge
  std::fill(row.maybe_edge.begin(), row.maybe_edge.end(), 1);
  if (v == 0 || v + 1 >= clean.height_px) return;
  // inside it, a pixel with a jump above the threshold to a 4-neighbour (a NaN is no "<=")
  const float threshold_m = static_cast<float>(profile_.noise.flying_threshold_m);
  VWC_IVDEP
  for (std::size_t u = 1; u + 1 < width; ++u) {
    const std::size_t i = first + u;
    const float z_m = clean.z_m[i];
    const bool smooth = (std::abs(clean.z_m[i - 1] - z_m) <= threshold_m) &
                        (std::abs(clean.z_m[i + 1] - z_m) <= threshold_m) &
                        (std::abs(clean.z_m[i - width] - z_m) <= threshold_m) &
                        (std::abs(clean.z_m[i + width] - z_m) <= threshold_m);
    row.maybe_edge[u] = !smooth;
  }
}

template <bool kNoise, bool kDropout>
inline void ToFModel::RowSurvivors(const DepthImage& clean, int v, const CounterRng& rng,
                                   RowScratch& row) const {
  const std::size_t first = clean.Index(0, v), width = row.amplitude.size();
  // every pixel is written at the end of the list, the survivors advance it: no branch
  std::size_t count = 0;
  for (std::size_t u = 0; u < width; ++u) {
    const std::size_t i = first + u;
    const std::uint64_t bits = kNoise ? rng.Bits(i, kDropoutAxialBlock) : 0;
    // dropout: returns when the stream's top 24 bits, over 2^24, are below P(return)
    const float draw = static_cast<float>(static_cast<std::int32_t>(High32(bits) >> 8));
    const bool returns = !kDropout | (draw < row.return_threshold[u]);
    row.pixel[count] = static_cast<std::uint32_t>(i);
    row.survivor_amplitude[count] = row.amplitude[u];
    row.axial_bits[count] = Low32(bits);
    count += row.sends_light[u] & returns;
  }
  row.survivors = count;
}

template <bool kAxial>
inline void ToFModel::SurvivorResponses(const float* base_z_m, const std::int32_t* mixed,
                                        RowScratch& row) const {
  const std::size_t survivors = row.survivors;
  VWC_IVDEP
  for (std::size_t k = 0; k < survivors; ++k) {
    // sigma(a) and C(a) between the table nodes around a
    const float a = row.survivor_amplitude[k];
    const TablePosition at = AmplitudePosition(a);
    const Response& lo = response_[at.node];
    const Response& hi = response_[at.node + 1];
    // no light, no confidence
    row.confidence[k] = static_cast<float>(a > 0) * Lerp(lo.confidence, hi.confidence, at.t);
    // the depth the light measures, plus the axial noise: Gaussian in range along the ray,
    // seen in depth
    const std::uint32_t i = row.pixel[k];
    if constexpr (kAxial)
      row.z_m[k] = base_z_m[i] + Lerp(lo.sigma_m, hi.sigma_m, at.t) *
                                     NormalDeviate(row.axial_bits[k]) * inverse_ray_length_[i];
    else
      row.z_m[k] = base_z_m[i];
    // mixed by motion over the exposure
    row.flying[k] = mixed ? mixed[i] : 0;
  }
}

inline bool ToFModel::FlyingPartner(const DepthImage& clean, int u, int v,
                                    std::size_t& partner) const {
  const std::size_t i = clean.Index(u, v);
  const float z_m = clean.z_m[i];
  const float threshold_m = static_cast<float>(profile_.noise.flying_threshold_m);
  const int w = clean.width_px;
  // the 4-neighbours inside the image
  std::size_t neighbours[4];
  int count = 0;
  if (u > 0) neighbours[count++] = i - 1;
  if (u + 1 < w) neighbours[count++] = i + 1;
  if (v > 0) neighbours[count++] = i - w;
  if (v + 1 < clean.height_px) neighbours[count++] = i + w;
  // the neighbour across the largest jump above the threshold that sends light back
  bool found = false;
  float largest_jump_m = threshold_m;
  for (int k = 0; k < count; ++k) {
    const std::size_t j = neighbours[k];
    const float jump_m = std::abs(clean.z_m[j] - z_m);
    if (jump_m > largest_jump_m && SendsLightBack(clean, j)) {
      largest_jump_m = jump_m;
      partner = j;
      found = true;
    }
  }
  return found;
}

inline float ToFModel::RawAmplitude(const DepthImage& clean, std::size_t i) const {
  // a = reflectivity * cos(incidence) * cos^n(off axis) / (z |ray|)^2
  const float z_m = clean.z_m[i];
  const float cos_incidence = std::clamp(clean.cos_incidence[i], 0.0f, 1.0f);
  return light_reflectivity_[clean.object_id[i]] * cos_incidence * amplitude_scale_[i] /
         (z_m * z_m);
}

inline void ToFModel::SurvivorFlying(const DepthImage& clean, const float* base_z_m, int v,
                                     const CounterRng& rng, RowScratch& row) const {
  const std::size_t first = clean.Index(0, v);
  for (std::size_t k = 0; k < row.survivors; ++k) {
    // an edge pixel, with the flying chance
    const std::size_t i = row.pixel[k];
    std::size_t j = 0;
    if (!row.maybe_edge[i - first] || !FlyingPartner(clean, static_cast<int>(i - first), v, j))
      continue;
    const std::uint64_t bits = rng.Bits(i, kFlyingBlock);
    if (!(High32(bits) < flying_threshold_)) continue;
    // a fraction w of its footprint on the neighbour's surface
    const float w = UnitUniform(Low32(bits));
    const float jump_m = clean.z_m[j] - base_z_m[i];
    row.flying[k] = 1;
    if (!profile_.noise.mixed_pixels) {
      // the depth mixed uniformly, w of the way (on top of its axial noise)
      row.z_m[k] += w * jump_m;
      continue;
    }
    // the phasor sum (1 - w) a_own e^{i phi_own} + w a_nb e^{i phi_nb}, relative to its own
    const double own = (1 - w) * RawAmplitude(clean, i), other = w * RawAmplitude(clean, j);
    const double psi = 2 * M_PI * round_trip_turns_per_m_ * jump_m / inverse_ray_length_[i];
    const double phase = std::atan2(other * std::sin(psi), own + other * std::cos(psi));
    row.z_m[k] +=
        static_cast<float>(phase / (2 * M_PI * round_trip_turns_per_m_) * inverse_ray_length_[i]);
  }
}

template <bool kWrap>
inline void ToFModel::RowReturns(RowScratch& row) const {
  // every survivor is written at the end of the returns, those in range advance it: no branch
  std::size_t count = 0;
  for (std::size_t k = 0; k < row.survivors; ++k) {
    // the phase wraps at the unambiguous range: r - U floor(r / U), in depth along the ray
    float z_m = row.z_m[k];
    const std::uint32_t i = row.pixel[k];
    if constexpr (kWrap) {
      const float wrap_z_m = wrap_range_m_ * inverse_ray_length_[i];
      z_m -= wrap_z_m * FloorSmall(z_m / wrap_z_m);
    }
    // range limits on the measured depth: saturation below min_range_m (§4.4.1), too far beyond
    // it; a depth at or behind the camera cannot be measured (a NaN fails every comparison)
    const bool in_range =
        (z_m >= near_limit_m_) & (z_m <= far_limit_m_) & (z_m > 0) & (z_m < kInfinity);
    // the point z * ray with its confidence
    const Eigen::Vector3f p = z_m * rays_[i];
    row.point[count] = core::PointXYZC{p.x(), p.y(), p.z(), row.confidence[k]};
    row.pixel[count] = i;
    row.flying[count] = row.flying[k];
    count += in_range;
  }
  row.returns = count;
}

void ToFModel::CheckImage(const DepthImage& clean) const {
  const core::Intrinsics& K = profile_.intrinsics;
  const std::size_t n = rays_.size();
  // the native size, every channel filled
  if (clean.width_px != K.width_px || clean.height_px != K.height_px || clean.z_m.size() != n ||
      clean.cos_incidence.size() != n || clean.object_id.size() != n)
    throw std::invalid_argument("ToFModel: depth image is not " + std::to_string(K.width_px) +
                                " x " + std::to_string(K.height_px) + " with every channel filled");
  // every object id in the surface table
  std::uint16_t max_id = 0;
  for (const std::uint16_t id : clean.object_id) max_id = std::max(max_id, id);
  if (max_id >= truth_.size())
    throw std::invalid_argument("ToFModel: object id " + std::to_string(max_id) +
                                " has no entry in the surface table");
}

std::vector<float> ToFModel::MultipathShiftM(const DepthImage& clean) const {
  if (!multipath_) throw std::logic_error("ToFModel: the profile has multipath off");
  CheckImage(clean);
  return multipath_->RangeShiftM(clean);
}

ToFModel::FramePrepass ToFModel::Prepass(const DepthImage& clean, const Exposure& exposure,
                                         const Effects& e) const {
  FramePrepass out;
  const bool motion = e.noise && exposure.late != nullptr && profile_.motion.enabled;
  if (!motion && !e.multipath) return out;
  // the depth over the exposure: the four raw phase images (motion), else the clean one
  out.z_m = clean.z_m;
  if (motion) MotionDepths(clean, *exposure.late, out);
  // pulled long by the indirect light (multipath), computed ahead or here
  if (e.multipath) {
    const std::vector<float> shift_m = exposure.multipath_shift_m.valid()
                                           ? exposure.multipath_shift_m.get()
                                           : multipath_->RangeShiftM(clean);
    if (shift_m.size() != clean.PixelCount())
      throw std::invalid_argument("ToFModel: the multipath shift has another size");
    for (std::size_t i = 0; i < shift_m.size(); ++i)
      out.z_m[i] += shift_m[i] * inverse_ray_length_[i];
  }
  return out;
}

void ToFModel::MotionDepths(const DepthImage& early, const DepthImage& late,
                            FramePrepass& out) const {
  if (late.PixelCount() != early.PixelCount())
    throw std::invalid_argument("ToFModel: the end-of-exposure image has another size");
  const std::size_t n = early.PixelCount();
  // the lookups by object id first, so that the arithmetic below is one vectorised loop: the
  // reflectivity at the start and the end, and whether light comes back from the same surface
  std::vector<float> rho0(n), rho1(n);
  std::vector<std::int32_t> lit0(n), lit1(n), same(n);
  for (std::size_t i = 0; i < n; ++i) {
    lit0[i] = SendsLightBack(early, i);
    lit1[i] = late.object_id[i] < truth_.size() && SendsLightBack(late, i);
    same[i] = lit1[i] && late.object_id[i] == early.object_id[i];
    rho0[i] = lit0[i] ? light_reflectivity_[early.object_id[i]] : 0.0f;
    rho1[i] = lit1[i] ? light_reflectivity_[late.object_id[i]] : 0.0f;
  }
  out.motion_mixed.assign(n, 0);
  const float* inverse_length = inverse_ray_length_.data();
  const float* scale = amplitude_scale_.data();
  const float k = round_trip_turns_per_m_;
  VWC_IVDEP
  for (std::size_t i = 0; i < n; ++i) {
    // the start and end of the exposure: range and amplitude (RawAmplitude), the end's those
    // of the start where it sees nothing (selects: unlit pixels compute and are discarded)
    const float z0_m = early.z_m[i], z1_m = late.z_m[i];
    const float r0_m = z0_m / inverse_length[i], end_r_m = z1_m / inverse_length[i];
    const float a0 =
        rho0[i] * std::clamp(early.cos_incidence[i], 0.0f, 1.0f) * scale[i] / (z0_m * z0_m);
    const float end_a =
        rho1[i] * std::clamp(late.cos_incidence[i], 0.0f, 1.0f) * scale[i] / (z1_m * z1_m);
    const float r1_m = lit1[i] ? end_r_m : r0_m;
    const float a1 = lit1[i] ? end_a : 0.0f;
    // raw image k at k/3 of the exposure: linear along one surface, else the nearer image
    // (images 0, 1 the start's surface, 2, 3 the end's); psi_k the round-trip phase of
    // r_k - r_0, and bucket k samples cos(psi_k + k pi / 2): psi_0 = 0
    const bool one_surface = same[i] != 0;
    auto at = [&](int image, float start, float end) {
      return one_surface ? start + (image / 3.0f) * (end - start) : (image < 2 ? start : end);
    };
    // one sine and cosine: along one surface psi_k = k theta (multiple angles), else psi_1 = 0
    // and psi_2 = psi_3 = theta
    float sin_t = 0, cos_t = 0;
    SinCosTurns(k * (r1_m - r0_m) / (one_surface ? 3.0f : 1.0f), sin_t, cos_t);
    const float sin1 = one_surface ? sin_t : 0.0f;
    const float cos2 = one_surface ? 1 - 2 * sin_t * sin_t : cos_t;
    const float sin3 = one_surface ? sin_t * (3 - 4 * sin_t * sin_t) : sin_t;
    const float re = a0 + at(2, a0, a1) * cos2;
    const float im = at(1, a0, a1) * sin1 + at(3, a0, a1) * sin3;
    // the 4-bucket phase back to a range (Lange 2000, Eq. 2.12); unlit pixels keep their depth
    const float delta_m = Atan2(im, re) / (2 * static_cast<float>(M_PI)) / k;
    out.z_m[i] = lit0[i] ? (r0_m + delta_m) * inverse_length[i] : out.z_m[i];
    out.motion_mixed[i] = lit0[i] & !one_surface & lit1[i];
  }
}

template <typename EmitRow>
void ToFModel::ForEachRow(const DepthImage& clean, bool noise_on, std::uint64_t seed,
                          std::uint64_t frame_index, const Exposure& exposure,
                          EmitRow&& emit_row) const {
  CheckImage(clean);
  const CounterRng rng(seed, frame_index);
  const Effects effects = EffectsOf(noise_on);
  // multipath and motion, on the whole image first
  const FramePrepass prepass = Prepass(clean, exposure, effects);
  const float* base_z_m = prepass.z_m.empty() ? clean.z_m.data() : prepass.z_m.data();
  const std::int32_t* mixed = prepass.motion_mixed.empty() ? nullptr : prepass.motion_mixed.data();
  RowScratch row(clean.width_px);
  for (int v = 0; v < clean.height_px; ++v) {
    // per pixel: amplitude, P(return), and whether light comes back
    if (effects.noise)
      RowAmplitudes<true>(clean, v, row);
    else
      RowAmplitudes<false>(clean, v, row);
    // the pixels that pass dropout
    if (effects.dropout)
      RowSurvivors<true, true>(clean, v, rng, row);
    else if (effects.noise)
      RowSurvivors<true, false>(clean, v, rng, row);
    else
      RowSurvivors<false, false>(clean, v, rng, row);
    // their confidence and depth with axial noise
    if (effects.axial)
      SurvivorResponses<true>(base_z_m, mixed, row);
    else
      SurvivorResponses<false>(base_z_m, mixed, row);
    // flying pixels at the edges
    if (effects.flying) {
      RowEdges(clean, v, row);
      SurvivorFlying(clean, base_z_m, v, rng, row);
    }
    // those in range, with their points
    if (effects.wrapping)
      RowReturns<true>(row);
    else
      RowReturns<false>(row);
    emit_row(row);
  }
}

ToFOutput ToFModel::Apply(DepthImage clean, bool noise_on, std::uint64_t seed,
                          std::uint64_t frame_index, const Exposure& exposure) const {
  ToFOutput out;
  const std::size_t n = clean.PixelCount();
  out.points.reserve(n);
  out.truth.points.reserve(n);
  // every return with its ground truth: the pixel's surface, flagged when flying
  const std::uint16_t* object_id = clean.object_id.data();
  const PointTruth* surface_truth = truth_.data();
  ForEachRow(clean, noise_on, seed, frame_index, exposure, [&](const RowScratch& row) {
    out.points.insert(out.points.end(), row.point.begin(), row.point.begin() + row.returns);
    const std::size_t first = out.truth.points.size();
    out.truth.points.resize(first + row.returns);
    PointTruth* truth = out.truth.points.data() + first;
    const std::uint32_t* pixel = row.pixel.data();
    const std::int32_t* flying = row.flying.data();
    for (std::size_t k = 0; k < row.returns; ++k) {
      truth[k] = surface_truth[object_id[pixel[k]]];
      truth[k].pixel = pixel[k];
      truth[k].flying = flying[k] != 0;
    }
  });
  // the class image (kNone where nothing is hit)
  out.truth.semantic.resize(n);
  std::uint8_t* semantic = out.truth.semantic.data();
  for (std::size_t i = 0; i < n; ++i)
    semantic[i] = static_cast<std::uint8_t>(surface_truth[object_id[i]].semantic);
  out.truth.clean = std::move(clean);
  return out;
}

std::vector<core::PointXYZC> ToFModel::Points(const DepthImage& clean, bool noise_on,
                                              std::uint64_t seed, std::uint64_t frame_index,
                                              const Exposure& exposure) const {
  std::vector<core::PointXYZC> points;
  points.reserve(clean.PixelCount());
  ForEachRow(clean, noise_on, seed, frame_index, exposure, [&](const RowScratch& row) {
    points.insert(points.end(), row.point.begin(), row.point.begin() + row.returns);
  });
  return points;
}

}  // namespace vwc::renderer
