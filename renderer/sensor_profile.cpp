#include "renderer/sensor_profile.h"

#include <tuple>

#include "core/input/input_checks.h"
#include "core/input/input_limits.h"
#include "renderer/param_yaml.h"
#include "renderer/sensor_parameters.h"
#include "scenes/scene_file.h"
#include "scenes/yaml_reader.h"

namespace vwc::renderer {

namespace {

using scenes::YamlNode;

constexpr const char* kBuiltinName = "phab2pro";

// Every field of the profile (renderer/sensor_parameters.h) may appear in its file.
bool AnyField(const core::ParamInfo&) { return true; }

// intrinsics: the fields of core::Intrinsics, each defaulting to the built-in value; the image
// within the one size limit and the principal point inside it.
void ReadIntrinsics(const YamlNode& n, SensorProfile& profile) {
  ReadMap(n, SensorParamTable(), "sensor.intrinsics.", AnyField, profile);
  const core::Intrinsics& K = profile.intrinsics;
  if (const std::string why = input::ImageSizeProblem(K.width_px, K.height_px); !why.empty())
    n.Fail(why);
  for (const auto& [key, value, side] :
       {std::tuple{"cx_px", K.cx_px, K.width_px}, std::tuple{"cy_px", K.cy_px, K.height_px}})
    if (const auto v = n.Optional(key); v && value > side)
      v->Fail("must be between 0 and " + core::ShortestNumber(side) + ", got " +
              core::ShortestNumber(value));
}

// A profile file over `base`: every field it omits keeps the base's value.
SensorProfile ReadProfile(const YamlNode& root, SensorProfile profile) {
  root.AllowKeys({"name", "intrinsics", "min_range_m", "max_range_m", "hough_k", "hough_d_deg",
                  "noise", "motion", "pose"});
  profile.name = root.String("name", root.File().stem().string());
  if (const auto n = root.Optional("intrinsics")) ReadIntrinsics(*n, profile);
  ReadSection(root, SensorParamTable(), "sensor.", AnyField, profile);
  // the far limit must lie beyond the near one
  if (profile.max_range_m <= profile.min_range_m)
    root.Required("max_range_m").Fail("must be larger than min_range_m");
  for (const char* section : {"noise", "motion", "pose"})
    if (const auto n = root.Optional(section))
      ReadMap(*n, SensorParamTable(), std::string("sensor.") + section + ".", AnyField, profile);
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
