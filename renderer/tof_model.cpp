#include "renderer/tof_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/intrinsics.h"

namespace vwc::renderer {

namespace {

// One random stream per effect (CounterRng keys streams 0..7 per pixel; Normal takes two).
constexpr std::uint64_t kAxialStream = 0;  // and 1
constexpr std::uint64_t kDropoutStream = 2;
constexpr std::uint64_t kFlyingChanceStream = 3;
constexpr std::uint64_t kFlyingMixStream = 4;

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
  Require(profile.min_range_m >= 0, "min_range_m", ">= 0");
  Require(profile.max_range_m > profile.min_range_m, "max_range_m", "> min_range_m");
}

bool HasSurface(const DepthImage& clean, std::size_t i) {
  return clean.object_id[i] != 0 && std::isfinite(clean.z_m[i]) && clean.z_m[i] > 0;
}

}  // namespace

double Amplitude(double reflectivity, double cos_incidence, double range_m) {
  // a = reflectivity * cos(incidence) / r^2
  return reflectivity * std::clamp(cos_incidence, 0.0, 1.0) / (range_m * range_m);
}

double AxialSigmaM(const ToFNoiseParams& noise, double amplitude) {
  if (!(amplitude > 0)) return std::numeric_limits<double>::infinity();
  // shot noise ~ 1/sqrt(a), sigma_ref at the reference amplitude
  const double shot_var = noise.sigma_ref_m * noise.sigma_ref_m * noise.sigma_ref_amplitude / amplitude;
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
    : profile_(profile), surfaces_(std::move(surfaces)) {
  CheckProfile(profile_);
  const core::Intrinsics& K = profile_.intrinsics;
  const std::size_t n = static_cast<std::size_t>(K.width_px) * K.height_px;
  rays_.reserve(n);
  ray_length_.reserve(n);
  // the distorted camera's ray of every native pixel, row-major
  for (int v = 0; v < K.height_px; ++v)
    for (int u = 0; u < K.width_px; ++u) {
      rays_.push_back(core::PixelRay(K, Eigen::Vector2d(u, v)).cast<float>());
      ray_length_.push_back(rays_.back().norm());
    }
}

const Surface& ToFModel::SurfaceOf(std::uint16_t object_id) const {
  if (object_id >= surfaces_.size())
    throw std::invalid_argument("ToFModel: object id " + std::to_string(object_id) +
                                " has no entry in the surface table");
  return surfaces_[object_id];
}

bool ToFModel::SendsLightBack(const DepthImage& clean, std::size_t i) const {
  // a surface that is not a specular hole
  return HasSurface(clean, i) &&
         !(profile_.noise.specular_holes && SurfaceOf(clean.object_id[i]).specular);
}

std::optional<float> ToFModel::FlyingPartnerDepthM(const DepthImage& clean, int u, int v) const {
  const std::size_t i = clean.Index(u, v);
  const float z_m = clean.z_m[i];
  // the 4-neighbours inside the image
  std::size_t neighbours[4];
  int count = 0;
  if (u > 0) neighbours[count++] = i - 1;
  if (u + 1 < clean.width_px) neighbours[count++] = i + 1;
  if (v > 0) neighbours[count++] = i - clean.width_px;
  if (v + 1 < clean.height_px) neighbours[count++] = i + clean.width_px;
  // the neighbour across the largest jump above the threshold that sends light back
  std::optional<float> partner_m;
  float largest_jump_m = static_cast<float>(profile_.noise.flying_threshold_m);
  for (int k = 0; k < count; ++k) {
    const std::size_t j = neighbours[k];
    const float jump_m = std::abs(clean.z_m[j] - z_m);
    if (jump_m > largest_jump_m && SendsLightBack(clean, j)) {
      largest_jump_m = jump_m;
      partner_m = clean.z_m[j];
    }
  }
  return partner_m;
}

bool ToFModel::ApplyNoise(const DepthImage& clean, int u, int v, const CounterRng& rng,
                          Measurement& m) const {
  const ToFNoiseParams& noise = profile_.noise;
  const std::size_t i = clean.Index(u, v);
  // no light, no return
  if (!(m.amplitude > 0)) return false;
  // dropout: soft threshold on the amplitude
  if (noise.dropout && rng.Uniform(i, kDropoutStream) >= ReturnProbability(noise, m.amplitude))
    return false;
  // flying pixel: an edge pixel mixes its depth uniformly with the neighbour's
  if (noise.flying_pixels) {
    const std::optional<float> partner_m = FlyingPartnerDepthM(clean, u, v);
    if (partner_m && rng.Uniform(i, kFlyingChanceStream) < noise.flying_probability) {
      const double mix = rng.Uniform(i, kFlyingMixStream);
      m.z_m = static_cast<float>(m.z_m + mix * (*partner_m - m.z_m));
      m.flying = true;
    }
  }
  // axial noise: Gaussian in range along the ray, converted to depth
  if (noise.axial_noise) {
    const double range_noise_m = AxialSigmaM(noise, m.amplitude) * rng.Normal(i, kAxialStream);
    m.z_m = static_cast<float>(m.z_m + range_noise_m / ray_length_[i]);
  }
  return true;
}

std::optional<ToFModel::Measurement> ToFModel::Measure(const DepthImage& clean, int u, int v,
                                                       bool noise_on,
                                                       const CounterRng& rng) const {
  const std::size_t i = clean.Index(u, v);
  // nothing along the ray
  if (!HasSurface(clean, i)) return std::nullopt;
  const Surface& surface = SurfaceOf(clean.object_id[i]);
  // specular: the light is mirrored away
  if (profile_.noise.specular_holes && surface.specular) return std::nullopt;
  // amplitude from the range r = z * |ray|
  Measurement m{clean.z_m[i],
                Amplitude(surface.reflectivity, clean.cos_incidence[i],
                          clean.z_m[i] * ray_length_[i]),
                false};
  // noise, dropout and flying pixels
  if (noise_on && !ApplyNoise(clean, u, v, rng, m)) return std::nullopt;
  // range limits on the measured depth: saturation below min_range_m (§4.4.1), too far beyond
  if (profile_.noise.range_limits &&
      (m.z_m < profile_.min_range_m || m.z_m > profile_.max_range_m))
    return std::nullopt;
  // a depth at or behind the camera cannot be measured
  if (!(m.z_m > 0) || !std::isfinite(m.z_m)) return std::nullopt;
  return m;
}

ToFOutput ToFModel::Apply(const DepthImage& clean, bool noise_on, std::uint64_t seed,
                          std::uint64_t frame_index) const {
  const core::Intrinsics& K = profile_.intrinsics;
  const std::size_t n = rays_.size();
  if (clean.width_px != K.width_px || clean.height_px != K.height_px || clean.z_m.size() != n ||
      clean.cos_incidence.size() != n || clean.object_id.size() != n)
    throw std::invalid_argument("ToFModel: depth image is not " + std::to_string(K.width_px) +
                                " x " + std::to_string(K.height_px) + " with every channel filled");
  const CounterRng rng(seed, frame_index);
  ToFOutput out;
  out.points.reserve(n);
  out.truth.points.reserve(n);
  out.truth.clean = clean;
  out.truth.semantic.resize(n);
  // one pass over the pixels, row-major
  for (int v = 0; v < K.height_px; ++v)
    for (int u = 0; u < K.width_px; ++u) {
      const std::size_t i = clean.Index(u, v);
      // the class image (kNone where nothing is hit)
      if (clean.object_id[i] == 0) continue;
      const Surface& surface = SurfaceOf(clean.object_id[i]);
      out.truth.semantic[i] = static_cast<std::uint8_t>(surface.semantic);
      // the measurement, or a hole
      const std::optional<Measurement> m = Measure(clean, u, v, noise_on, rng);
      if (!m) continue;
      // the point z * ray with its confidence
      const Eigen::Vector3f p = m->z_m * rays_[i];
      out.points.push_back(core::PointXYZC{p.x(), p.y(), p.z(),
                                           static_cast<float>(Confidence(profile_.noise,
                                                                         m->amplitude))});
      // its ground truth
      out.truth.points.push_back(PointTruth{static_cast<std::uint32_t>(i), clean.object_id[i],
                                            surface.semantic, scenes::IsWalkable(surface.semantic),
                                            m->flying});
    }
  return out;
}

}  // namespace vwc::renderer
