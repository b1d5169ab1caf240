#include "renderer/tof_model.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/intrinsics.h"

namespace vwc::renderer {

namespace {

// One random stream per effect (CounterRng keys streams 0..7 per pixel): switching one effect
// off leaves the others' numbers as they were.
constexpr std::uint64_t kAxialStream = 0;
constexpr std::uint64_t kDropoutStream = 1;
constexpr std::uint64_t kFlyingChanceStream = 2;
constexpr std::uint64_t kFlyingMixStream = 3;

// The response table: nodes at the floats 2^-24 .. 2^6 whose low 18 mantissa bits are zero,
// 32 per octave; between two nodes the float's bits are linear in the amplitude.
constexpr float kFirstNodeAmplitude = 0x1p-24f;
constexpr float kLastNodeAmplitude = 0x1p+6f;
constexpr int kNodeShift = 23 - 5;
constexpr std::uint32_t kFirstNodeBits = std::bit_cast<std::uint32_t>(kFirstNodeAmplitude);
constexpr std::uint32_t kLastNode =
    (std::bit_cast<std::uint32_t>(kLastNodeAmplitude) - kFirstNodeBits) >> kNodeShift;

// A standard normal deviate from a uniform one in (0, 1): the normal quantile by Acklam's
// rational approximation (relative error < 1.2e-9), one uniform per deviate.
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
  // central region: rational function of (p - 1/2)
  if (p > kTail && p < 1 - kTail) {
    const double q = p - 0.5, r = q * q;
    return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
           (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  // tails: rational function of sqrt(-2 ln p), odd in p - 1/2
  const double q = std::sqrt(-2 * std::log(std::min(p, 1 - p)));
  const double x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
                   ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  return p < 0.5 ? x : -x;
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
  Require(profile.intrinsics.width_px > 0 && profile.intrinsics.height_px > 0, "intrinsics size",
          "> 0");
  Require(profile.min_range_m >= 0, "min_range_m", ">= 0");
  Require(profile.max_range_m > profile.min_range_m, "max_range_m", "> min_range_m");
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
  // per object id: reflectivity, whether light comes back, and the truth of its points
  objects_.resize(std::max<std::size_t>(surfaces.size(), 1));
  for (std::size_t id = 1; id < surfaces.size(); ++id) {
    const Surface& s = surfaces[id];
    ObjectResponse& o = objects_[id];
    o.reflectivity = static_cast<float>(s.reflectivity);
    o.sends_light = !(profile_.noise.specular_holes && s.specular);
    o.truth = PointTruth{0, static_cast<std::uint16_t>(id), s.semantic,
                         scenes::IsWalkable(s.semantic), false};
  }
  // the distorted camera's ray of every native pixel, row-major
  const core::Intrinsics& K = profile_.intrinsics;
  const std::size_t n = static_cast<std::size_t>(K.width_px) * K.height_px;
  rays_.reserve(n);
  ray_length_.reserve(n);
  inverse_ray_length_.reserve(n);
  for (int v = 0; v < K.height_px; ++v)
    for (int u = 0; u < K.width_px; ++u) {
      rays_.push_back(core::PixelRay(K, Eigen::Vector2d(u, v)).cast<float>());
      ray_length_.push_back(rays_.back().norm());
      inverse_ray_length_.push_back(1.0f / ray_length_.back());
      // cos of the angle off the axis is 1 / |ray| for a ray (x, y, 1)
      illumination_.push_back(std::pow(inverse_ray_length_.back(),
                                       static_cast<float>(profile.noise.illumination_falloff)));
    }
  // the amplitude response at every table node
  const std::uint32_t last_bits = std::bit_cast<std::uint32_t>(kLastNodeAmplitude);
  for (std::uint32_t bits = kFirstNodeBits; bits <= last_bits; bits += 1u << kNodeShift) {
    const double a = std::bit_cast<float>(bits);
    response_.push_back(Response{static_cast<float>(ReturnProbability(profile_.noise, a)),
                                 static_cast<float>(AxialSigmaM(profile_.noise, a)),
                                 static_cast<float>(Confidence(profile_.noise, a))});
  }
}

inline ToFModel::Response ToFModel::ResponseAt(float amplitude) const {
  // no light: no return, no confidence
  if (!(amplitude > 0)) return Response{0, std::numeric_limits<float>::infinity(), 0};
  // the node below the amplitude (the last node counts as the end of the one before)
  const float a = std::clamp(amplitude, kFirstNodeAmplitude, kLastNodeAmplitude);
  const std::uint32_t offset = std::bit_cast<std::uint32_t>(a) - kFirstNodeBits;
  const std::uint32_t k = std::min(offset >> kNodeShift, kLastNode - 1);
  // the fraction of the way to the next node, and linear interpolation between the two
  const float t = static_cast<float>(offset - (k << kNodeShift)) * (1.0f / (1u << kNodeShift));
  const Response& lo = response_[k];
  const Response& hi = response_[k + 1];
  return Response{lo.return_probability + t * (hi.return_probability - lo.return_probability),
                  lo.sigma_m + t * (hi.sigma_m - lo.sigma_m),
                  lo.confidence + t * (hi.confidence - lo.confidence)};
}

inline bool ToFModel::SendsLightBack(const DepthImage& clean, std::size_t i) const {
  // a surface that is not a specular hole
  return HasSurface(clean, i) && objects_[clean.object_id[i]].sends_light;
}

inline bool ToFModel::FlyingPartner(const DepthImage& clean, int u, int v,
                                    float& partner_z_m) const {
  const std::size_t i = clean.Index(u, v);
  const float z_m = clean.z_m[i];
  const float threshold_m = static_cast<float>(profile_.noise.flying_threshold_m);
  const int w = clean.width_px;
  const bool interior = u > 0 && u + 1 < w && v > 0 && v + 1 < clean.height_px;
  // inside the image, no jump above the threshold: not an edge (a NaN neighbour is no "<=")
  if (interior && (std::abs(clean.z_m[i - 1] - z_m) <= threshold_m) &
                      (std::abs(clean.z_m[i + 1] - z_m) <= threshold_m) &
                      (std::abs(clean.z_m[i - w] - z_m) <= threshold_m) &
                      (std::abs(clean.z_m[i + w] - z_m) <= threshold_m))
    return false;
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
      partner_z_m = clean.z_m[j];
      found = true;
    }
  }
  return found;
}

inline bool ToFModel::ApplyNoise(const DepthImage& clean, int u, int v, const CounterRng& rng,
                                 Measurement& m) const {
  const ToFNoiseParams& noise = profile_.noise;
  const std::size_t i = clean.Index(u, v);
  // no light, no return
  if (!(m.amplitude > 0)) return false;
  // dropout: soft threshold on the amplitude
  if (noise.dropout && rng.Uniform(i, kDropoutStream) >= m.response.return_probability)
    return false;
  // flying pixel: an edge pixel mixes its depth uniformly with the neighbour's
  if (noise.flying_pixels) {
    float partner_z_m = 0;
    if (FlyingPartner(clean, u, v, partner_z_m) &&
        rng.Uniform(i, kFlyingChanceStream) < noise.flying_probability) {
      const double mix = rng.Uniform(i, kFlyingMixStream);
      m.z_m = static_cast<float>(m.z_m + mix * (partner_z_m - m.z_m));
      m.flying = true;
    }
  }
  // axial noise: Gaussian in range along the ray, converted to depth
  if (noise.axial_noise) {
    const double range_noise_m = m.response.sigma_m * NormalQuantile(rng.Uniform(i, kAxialStream));
    m.z_m = static_cast<float>(m.z_m + range_noise_m * inverse_ray_length_[i]);
  }
  return true;
}

inline bool ToFModel::Measure(const DepthImage& clean, int u, int v, bool noise_on,
                              const CounterRng& rng, Measurement& m) const {
  const std::size_t i = clean.Index(u, v);
  // no surface, or a specular hole: no light comes back
  if (!SendsLightBack(clean, i)) return false;
  // amplitude from the range r = z * |ray|, and the sensor's response to it
  const double range_m = clean.z_m[i] * ray_length_[i];
  const double amplitude =
      Amplitude(objects_[clean.object_id[i]].reflectivity, clean.cos_incidence[i], range_m) *
      illumination_[i];
  m.z_m = clean.z_m[i];
  m.amplitude = static_cast<float>(amplitude);
  m.response = ResponseAt(m.amplitude);
  m.flying = false;
  // dropout, flying pixels and axial noise
  if (noise_on && !ApplyNoise(clean, u, v, rng, m)) return false;
  // range limits on the measured depth: saturation below min_range_m (§4.4.1), too far beyond
  if (profile_.noise.range_limits && (m.z_m < profile_.min_range_m || m.z_m > profile_.max_range_m))
    return false;
  // a depth at or behind the camera cannot be measured
  return m.z_m > 0 && std::isfinite(m.z_m);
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
  const std::uint16_t max_id = *std::max_element(clean.object_id.begin(), clean.object_id.end());
  if (max_id >= objects_.size())
    throw std::invalid_argument("ToFModel: object id " + std::to_string(max_id) +
                                " has no entry in the surface table");
}

template <typename Emit>
void ToFModel::ForEachReturn(const DepthImage& clean, bool noise_on, std::uint64_t seed,
                             std::uint64_t frame_index, Emit&& emit) const {
  CheckImage(clean);
  // one pass over the pixels, row-major: a measurement or a hole
  const CounterRng rng(seed, frame_index);
  Measurement m;
  for (int v = 0; v < clean.height_px; ++v)
    for (int u = 0; u < clean.width_px; ++u) {
      if (!Measure(clean, u, v, noise_on, rng, m)) continue;
      const std::size_t i = clean.Index(u, v);
      // the point z * ray with its confidence
      const Eigen::Vector3f p = m.z_m * rays_[i];
      emit(i, core::PointXYZC{p.x(), p.y(), p.z(), m.response.confidence}, m.flying);
    }
}

ToFOutput ToFModel::Apply(DepthImage clean, bool noise_on, std::uint64_t seed,
                          std::uint64_t frame_index) const {
  ToFOutput out;
  const std::size_t n = clean.PixelCount();
  out.points.reserve(n);
  out.truth.points.reserve(n);
  // every return with its ground truth
  ForEachReturn(clean, noise_on, seed, frame_index,
                [&](std::size_t i, const core::PointXYZC& p, bool flying) {
                  out.points.push_back(p);
                  PointTruth& truth = out.truth.points.emplace_back(objects_[clean.object_id[i]].truth);
                  truth.pixel = static_cast<std::uint32_t>(i);
                  truth.flying = flying;
                });
  // the class image (kNone where nothing is hit)
  out.truth.semantic.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    out.truth.semantic[i] = static_cast<std::uint8_t>(objects_[clean.object_id[i]].truth.semantic);
  out.truth.clean = std::move(clean);
  return out;
}

std::vector<core::PointXYZC> ToFModel::Points(const DepthImage& clean, bool noise_on,
                                              std::uint64_t seed, std::uint64_t frame_index) const {
  std::vector<core::PointXYZC> points;
  points.reserve(clean.PixelCount());
  ForEachReturn(clean, noise_on, seed, frame_index,
                [&](std::size_t, const core::PointXYZC& p, bool) { points.push_back(p); });
  return points;
}

}  // namespace vwc::renderer
