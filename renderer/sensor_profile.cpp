#include "renderer/sensor_profile.h"

#include "core/input/input_checks.h"
#include "core/input/input_limits.h"
#include "scenes/scene_file.h"
#include "scenes/yaml_reader.h"

namespace vwc::renderer {

namespace {

using scenes::Bounds;
using scenes::YamlNode;

constexpr const char* kBuiltinName = "phab2pro";

// The ranges of a profile's numbers: every field has one, so that no value reaches the renderer
// or OpenCV that they cannot use (docs/limits-and-errors.md, "sensor profiles").
constexpr double kMaxFocalPx = 100'000;  // px, fx_px and fy_px (at least 1 px)
constexpr double kMaxRadial = 10;        // |k1|, |k2|, |k3| (Eq. 4.3)
constexpr double kMaxTangential = 1;     // |p1|, |p2| (Brown)
constexpr double kMaxRangeM = 100;       // m, min_range_m and max_range_m
constexpr double kMaxHoughK = 1;         // |hough_k|, the Eq. 3.1 slope (deg per deg of tilt)
constexpr double kMaxAmplitude = 1e3;    // the noise model's amplitudes (reference: 0.5)
constexpr double kMaxSigmaM = 1;         // m, the axial sigmas
constexpr double kMaxFalloff = 16;       // cos^n illumination falloff

// intrinsics: the fields of core::Intrinsics, each defaulting to the built-in value.
core::Intrinsics ReadIntrinsics(const YamlNode& n, core::Intrinsics K) {
  n.AllowKeys(
      {"width_px", "height_px", "fx_px", "fy_px", "cx_px", "cy_px", "k1", "k2", "p1", "p2", "k3"});
  K.width_px = n.Int("width_px", K.width_px, Bounds::Between(1, input::kMaxImageSidePx));
  K.height_px = n.Int("height_px", K.height_px, Bounds::Between(1, input::kMaxImageSidePx));
  // the pixels in all within the one sensor size limit (core/input/input_limits.h)
  if (const std::string why = input::ImageSizeProblem(K.width_px, K.height_px); !why.empty())
    n.Fail(why);
  K.fx_px = n.Double("fx_px", K.fx_px, Bounds::Between(1, kMaxFocalPx));
  K.fy_px = n.Double("fy_px", K.fy_px, Bounds::Between(1, kMaxFocalPx));
  K.cx_px = n.Double("cx_px", K.cx_px, Bounds::Between(0, K.width_px));
  K.cy_px = n.Double("cy_px", K.cy_px, Bounds::Between(0, K.height_px));
  K.k1 = n.Double("k1", K.k1, Bounds::Between(-kMaxRadial, kMaxRadial));
  K.k2 = n.Double("k2", K.k2, Bounds::Between(-kMaxRadial, kMaxRadial));
  K.p1 = n.Double("p1", K.p1, Bounds::Between(-kMaxTangential, kMaxTangential));
  K.p2 = n.Double("p2", K.p2, Bounds::Between(-kMaxTangential, kMaxTangential));
  K.k3 = n.Double("k3", K.k3, Bounds::Between(-kMaxRadial, kMaxRadial));
  return K;
}

// noise: the fields of ToFNoiseParams, each defaulting to the built-in value.
ToFNoiseParams ReadNoise(const YamlNode& n, ToFNoiseParams p) {
  n.AllowKeys({"axial_noise",
               "read_noise",
               "dropout",
               "flying_pixels",
               "mixed_pixels",
               "multipath",
               "saturation",
               "phase_wrapping",
               "ambient_light",
               "range_limits",
               "specular_holes",
               "sigma_floor_m",
               "sigma_ref_m",
               "sigma_ref_amplitude",
               "read_noise_amplitude",
               "ambient_klux",
               "ambient_amplitude_per_klux",
               "saturation_amplitude",
               "modulation_frequency_hz",
               "unambiguous_range_m",
               "dropout_amplitude",
               "dropout_softness",
               "flying_threshold_m",
               "flying_probability",
               "confidence_amplitude",
               "illumination_falloff",
               "multipath_block_px"});
  p.axial_noise = n.Bool("axial_noise", p.axial_noise);
  p.read_noise = n.Bool("read_noise", p.read_noise);
  p.mixed_pixels = n.Bool("mixed_pixels", p.mixed_pixels);
  p.multipath = n.Bool("multipath", p.multipath);
  p.saturation = n.Bool("saturation", p.saturation);
  p.phase_wrapping = n.Bool("phase_wrapping", p.phase_wrapping);
  p.ambient_light = n.Bool("ambient_light", p.ambient_light);
  p.read_noise_amplitude =
      n.Double("read_noise_amplitude", p.read_noise_amplitude, Bounds::Between(0, kMaxAmplitude));
  p.ambient_klux = n.Double("ambient_klux", p.ambient_klux, Bounds::Between(0, 200));
  p.ambient_amplitude_per_klux =
      n.Double("ambient_amplitude_per_klux", p.ambient_amplitude_per_klux,
               Bounds::Between(0, kMaxAmplitude));
  p.saturation_amplitude =
      n.Double("saturation_amplitude", p.saturation_amplitude, {0, kMaxAmplitude, true});
  p.modulation_frequency_hz =
      n.Double("modulation_frequency_hz", p.modulation_frequency_hz, Bounds::Between(1e5, 1e10));
  p.unambiguous_range_m =
      n.Double("unambiguous_range_m", p.unambiguous_range_m, Bounds::Between(0.1, 1000));
  p.multipath_block_px = n.Int("multipath_block_px", p.multipath_block_px, Bounds::Between(1, 64));
  p.dropout = n.Bool("dropout", p.dropout);
  p.flying_pixels = n.Bool("flying_pixels", p.flying_pixels);
  p.range_limits = n.Bool("range_limits", p.range_limits);
  p.specular_holes = n.Bool("specular_holes", p.specular_holes);
  p.sigma_floor_m = n.Double("sigma_floor_m", p.sigma_floor_m, Bounds::Between(0, kMaxSigmaM));
  p.sigma_ref_m = n.Double("sigma_ref_m", p.sigma_ref_m, Bounds::Between(0, kMaxSigmaM));
  p.sigma_ref_amplitude =
      n.Double("sigma_ref_amplitude", p.sigma_ref_amplitude, {0, kMaxAmplitude, true});
  p.dropout_amplitude =
      n.Double("dropout_amplitude", p.dropout_amplitude, {0, kMaxAmplitude, true});
  p.dropout_softness = n.Double("dropout_softness", p.dropout_softness, {0, kMaxAmplitude, true});
  p.flying_threshold_m =
      n.Double("flying_threshold_m", p.flying_threshold_m, {0, kMaxRangeM, true});
  p.flying_probability =
      n.Double("flying_probability", p.flying_probability, Bounds::Between(0, 1));
  p.confidence_amplitude =
      n.Double("confidence_amplitude", p.confidence_amplitude, {0, kMaxAmplitude, true});
  p.illumination_falloff =
      n.Double("illumination_falloff", p.illumination_falloff, Bounds::Between(0, kMaxFalloff));
  return p;
}

// motion: the fields of MotionParams.
MotionParams ReadMotion(const YamlNode& n, MotionParams p) {
  n.AllowKeys({"enabled", "exposure_s"});
  p.enabled = n.Bool("enabled", p.enabled);
  p.exposure_s = n.Double("exposure_s", p.exposure_s, Bounds::Between(0, 0.2));
  return p;
}

// pose: the fields of PoseNoiseParams.
PoseNoiseParams ReadPose(const YamlNode& n, PoseNoiseParams p) {
  n.AllowKeys({"enabled", "gravity_noise_deg", "gravity_bias_deg", "gravity_bias_time_s",
               "heading_noise_deg", "heading_bias_deg", "heading_bias_time_s", "latency_s"});
  p.enabled = n.Bool("enabled", p.enabled);
  p.gravity_noise_deg = n.Double("gravity_noise_deg", p.gravity_noise_deg, Bounds::Between(0, 45));
  p.gravity_bias_deg = n.Double("gravity_bias_deg", p.gravity_bias_deg, Bounds::Between(0, 45));
  p.gravity_bias_time_s =
      n.Double("gravity_bias_time_s", p.gravity_bias_time_s, Bounds::Between(0.01, 1e6));
  p.heading_noise_deg = n.Double("heading_noise_deg", p.heading_noise_deg, Bounds::Between(0, 90));
  p.heading_bias_deg = n.Double("heading_bias_deg", p.heading_bias_deg, Bounds::Between(0, 90));
  p.heading_bias_time_s =
      n.Double("heading_bias_time_s", p.heading_bias_time_s, Bounds::Between(0.01, 1e6));
  p.latency_s = n.Double("latency_s", p.latency_s, Bounds::Between(0, 1));
  return p;
}

// A profile file over `base`: every field it omits keeps the base's value.
SensorProfile ReadProfile(const YamlNode& root, SensorProfile profile) {
  root.AllowKeys({"name", "intrinsics", "min_range_m", "max_range_m", "hough_k", "hough_d_deg",
                  "noise", "motion", "pose"});
  profile.name = root.String("name", root.File().stem().string());
  if (const auto n = root.Optional("intrinsics"))
    profile.intrinsics = ReadIntrinsics(*n, profile.intrinsics);
  profile.min_range_m =
      root.Double("min_range_m", profile.min_range_m, Bounds::Between(0, kMaxRangeM));
  // the far limit must lie beyond the near one
  profile.max_range_m = root.Double("max_range_m", profile.max_range_m, {0, kMaxRangeM, true});
  if (profile.max_range_m <= profile.min_range_m)
    root.Required("max_range_m").Fail("must be larger than min_range_m");
  profile.hough_k =
      root.Double("hough_k", profile.hough_k, Bounds::Between(-kMaxHoughK, kMaxHoughK));
  profile.hough_d_deg = root.Double("hough_d_deg", profile.hough_d_deg, Bounds::Between(0, 180));
  if (const auto n = root.Optional("noise")) profile.noise = ReadNoise(*n, profile.noise);
  if (const auto n = root.Optional("motion")) profile.motion = ReadMotion(*n, profile.motion);
  if (const auto n = root.Optional("pose")) profile.pose = ReadPose(*n, profile.pose);
  return profile;
}

// A profile file: the path as given, else in VWC_PROFILE_DIR, with or without ".yaml".
std::filesystem::path FindProfile(const std::string& name_or_path) {
  const std::filesystem::path given(name_or_path);
  const std::filesystem::path dir(VWC_PROFILE_DIR);
  for (const std::filesystem::path& p : {given, dir / given, dir / (name_or_path + ".yaml")}) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(p, ec)) return p;
  }
  throw scenes::SceneError(name_or_path + ": no such sensor profile (built in: " + kBuiltinName +
                           "; files are looked up in " + dir.string() + ")");
}

}  // namespace

SensorProfile Phab2ProProfile() { return SensorProfile{}; }

namespace {

// The switch of each effect, by its name (SensorEffectNames' order). Throws
// std::invalid_argument on an unknown name.
bool& SwitchOf(SensorProfile& profile, const std::string& effect) {
  ToFNoiseParams& n = profile.noise;
  const std::pair<const char*, bool*> switches[] = {{"axial_noise", &n.axial_noise},
                                                    {"read_noise", &n.read_noise},
                                                    {"dropout", &n.dropout},
                                                    {"flying_pixels", &n.flying_pixels},
                                                    {"mixed_pixels", &n.mixed_pixels},
                                                    {"multipath", &n.multipath},
                                                    {"saturation", &n.saturation},
                                                    {"phase_wrapping", &n.phase_wrapping},
                                                    {"ambient_light", &n.ambient_light},
                                                    {"range_limits", &n.range_limits},
                                                    {"specular_holes", &n.specular_holes},
                                                    {"motion", &profile.motion.enabled},
                                                    {"pose", &profile.pose.enabled}};
  for (const auto& [name, flag] : switches)
    if (effect == name) return *flag;
  throw std::invalid_argument("unknown sensor effect '" + effect + "'");
}

}  // namespace

std::vector<std::string> SensorEffectNames() {
  return {"axial_noise",   "read_noise",   "dropout",        "flying_pixels",
          "mixed_pixels",  "multipath",    "saturation",     "phase_wrapping",
          "ambient_light", "range_limits", "specular_holes", "motion",
          "pose"};
}

SensorProfile WithoutEffect(SensorProfile profile, const std::string& effect) {
  SwitchOf(profile, effect) = false;
  return profile;
}

bool EffectActive(SensorProfile profile, const std::string& effect) {
  // switched on, and with something to act on (ambient light needs some ambient)
  const bool on = SwitchOf(profile, effect);
  if (effect == "ambient_light") return on && profile.noise.ambient_klux > 0;
  return on;
}

SensorProfile LoadSensorProfile(const std::string& name_or_path) {
  // the built-in camera is data too: profiles/phab2pro.yaml carries its calibrated Eq. 3.1
  // (`vwc calibrate` writes it); without that file, the struct defaults
  if (name_or_path == kBuiltinName) {
    const std::filesystem::path file = std::filesystem::path(VWC_PROFILE_DIR) / "phab2pro.yaml";
    return std::filesystem::exists(file) ? ReadProfile(YamlNode::Load(file), Phab2ProProfile())
                                         : Phab2ProProfile();
  }
  // any other camera starts from the built-in one, with its calibration
  return ReadProfile(YamlNode::Load(FindProfile(name_or_path)), LoadSensorProfile(kBuiltinName));
}

SensorProfile LoadSensorProfile(const std::string& scene_sensor, const std::string& override_name) {
  return LoadSensorProfile(override_name.empty() ? scene_sensor : override_name);
}

SensorProfile LoadSensorProfile(const scenes::Scene& scene, const std::string& override_name) {
  if (!override_name.empty() || scene.sensor_origin.empty())
    return LoadSensorProfile(scene.sensor, override_name);
  try {
    return LoadSensorProfile(scene.sensor);
  } catch (const scenes::SceneError& e) {
    throw scenes::SceneError(scene.sensor_origin + ": sensor: " + e.what());
  }
}

}  // namespace vwc::renderer
