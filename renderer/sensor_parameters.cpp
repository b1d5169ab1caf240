#include "renderer/sensor_parameters.h"

// The tables name only what each parameter sets (designated initializers); the rest keep their
// defaults, which -Wextra's missing-field-initializers would flag one by one.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

#include "core/input/input_limits.h"

namespace vwc::renderer {

namespace {

using SP = SensorProfile;

constexpr double kMaxFocalPx = 100'000;  // px, fx_px and fy_px (at least 1 px)
constexpr double kMaxRadial = 10;        // |k1|, |k2|, |k3| (Eq. 4.3)
constexpr double kMaxTangential = 1;     // |p1|, |p2| (Brown)
constexpr double kMaxRangeM = 100;       // m, min_range_m and max_range_m
constexpr double kMaxAmplitude = 1e3;    // the noise model's amplitudes (reference: 0.5)
constexpr double kMaxSigmaM = 1;         // m, the axial sigmas
constexpr double kMaxFalloff = 16;       // cos^n illumination falloff

const char* const kCalibration = "Phab 2 Pro Tango calibration (core/intrinsics.h)";
const char* const kMeasured = "calibrated against real ToF frames (renderer/sensor_profile.h)";

core::ParamInfo Info(std::string unit, double lo, double hi, const char* source,
                     std::string comment, bool exclusive = false) {
  return {.unit = std::move(unit),
          .min = lo,
          .max = hi,
          .min_exclusive = exclusive,
          .source = source,
          .comment = std::move(comment)};
}
core::ParamInfo Switch(std::string comment) {
  return {.source = "renderer/tof_model.h", .comment = std::move(comment)};
}

// The camera, its range and its Eq. 3.1 line.
void AddCamera(std::vector<core::Param<SP>>& t) {
  const double side = input::kMaxImageSidePx;
  t.push_back(VWC_PARAM(SP, intrinsics.width_px, "sensor.intrinsics.width_px",
                        Info("px", 1, side, "§4.4.1", "native image width")));
  t.push_back(VWC_PARAM(SP, intrinsics.height_px, "sensor.intrinsics.height_px",
                        Info("px", 1, side, "§4.4.1", "native image height")));
  t.push_back(VWC_PARAM(SP, intrinsics.fx_px, "sensor.intrinsics.fx_px",
                        Info("px", 1, kMaxFocalPx, kCalibration, "focal length x (Eq. 4.1)")));
  t.push_back(VWC_PARAM(SP, intrinsics.fy_px, "sensor.intrinsics.fy_px",
                        Info("px", 1, kMaxFocalPx, kCalibration, "focal length y (Eq. 4.1)")));
  t.push_back(VWC_PARAM(SP, intrinsics.cx_px, "sensor.intrinsics.cx_px",
                        Info("px", 0, side, kCalibration, "principal point x, <= width_px")));
  t.push_back(VWC_PARAM(SP, intrinsics.cy_px, "sensor.intrinsics.cy_px",
                        Info("px", 0, side, kCalibration, "principal point y, <= height_px")));
  t.push_back(VWC_PARAM(SP, intrinsics.k1, "sensor.intrinsics.k1",
                        Info("", -kMaxRadial, kMaxRadial, kCalibration, "radial (Eq. 4.3)")));
  t.push_back(VWC_PARAM(SP, intrinsics.k2, "sensor.intrinsics.k2",
                        Info("", -kMaxRadial, kMaxRadial, kCalibration, "radial (Eq. 4.3)")));
  t.push_back(VWC_PARAM(SP, intrinsics.p1, "sensor.intrinsics.p1",
                        Info("", -kMaxTangential, kMaxTangential, kCalibration, "tangential")));
  t.push_back(VWC_PARAM(SP, intrinsics.p2, "sensor.intrinsics.p2",
                        Info("", -kMaxTangential, kMaxTangential, kCalibration, "tangential")));
  t.push_back(VWC_PARAM(SP, intrinsics.k3, "sensor.intrinsics.k3",
                        Info("", -kMaxRadial, kMaxRadial, kCalibration, "radial (Eq. 4.3)")));
  t.push_back(
      VWC_PARAM(SP, min_range_m, "sensor.min_range_m",
                Info("m", 0, kMaxRangeM, "§4.4.1 (saturation below 0.2 m)", "no return nearer")));
  t.push_back(VWC_PARAM(SP, max_range_m, "sensor.max_range_m",
                        Info("m", 0, kMaxRangeM, "the Phab 2 Pro's ToF camera",
                             "no return beyond; > min_range_m", true)));
  t.push_back(VWC_PARAM(
      SP, hough_k, "sensor.hough_k",
      Info("deg/deg", -1, 1, "Eq. 3.1, §3.1; vwc calibrate", "Eq. 3.1 slope of this camera")));
  t.push_back(VWC_PARAM(
      SP, hough_d_deg, "sensor.hough_d_deg",
      Info("deg", 0, 180, "Eq. 3.1, §3.1; vwc calibrate", "Eq. 3.1 offset of this camera")));
}

// The ToF noise model's switches (renderer/tof_model.h).
void AddSwitches(std::vector<core::Param<SP>>& t) {
  t.push_back(VWC_PARAM(SP, noise.axial_noise, "sensor.noise.axial_noise",
                        Switch("shot noise along the ray")));
  t.push_back(VWC_PARAM(SP, noise.read_noise, "sensor.noise.read_noise",
                        Switch("read and background noise")));
  t.push_back(
      VWC_PARAM(SP, noise.dropout, "sensor.noise.dropout", Switch("no return at low signal")));
  t.push_back(VWC_PARAM(SP, noise.flying_pixels, "sensor.noise.flying_pixels",
                        Switch("mixed depths at edges")));
  t.push_back(VWC_PARAM(SP, noise.mixed_pixels, "sensor.noise.mixed_pixels",
                        Switch("flying pixels as phasor sums")));
  t.push_back(
      VWC_PARAM(SP, noise.multipath, "sensor.noise.multipath", Switch("second-bounce light")));
  t.push_back(VWC_PARAM(SP, noise.saturation, "sensor.noise.saturation",
                        Switch("no return where saturated")));
  t.push_back(VWC_PARAM(SP, noise.phase_wrapping, "sensor.noise.phase_wrapping",
                        Switch("ranges wrap at the unambiguous range")));
  t.push_back(VWC_PARAM(SP, noise.ambient_light, "sensor.noise.ambient_light",
                        Switch("ambient shot noise and saturation")));
  t.push_back(
      VWC_PARAM(SP, noise.range_limits, "sensor.noise.range_limits", Switch("min and max range")));
  t.push_back(VWC_PARAM(SP, noise.specular_holes, "sensor.noise.specular_holes",
                        Switch("no return from glass and mirrors")));
}

// The ToF noise model's numbers.
void AddNoise(std::vector<core::Param<SP>>& t) {
  t.push_back(VWC_PARAM(SP, noise.sigma_floor_m, "sensor.noise.sigma_floor_m",
                        Info("m", 0, kMaxSigmaM, kMeasured, "axial sigma at any signal")));
  t.push_back(VWC_PARAM(SP, noise.sigma_ref_m, "sensor.noise.sigma_ref_m",
                        Info("m", 0, kMaxSigmaM, "Tango Asus Zenfone AR: 0.43-0.70 mm at 0.5 m",
                             "shot-noise sigma at the reference amplitude")));
  t.push_back(VWC_PARAM(SP, noise.sigma_ref_amplitude, "sensor.noise.sigma_ref_amplitude",
                        Info("", 0, kMaxAmplitude, kMeasured, "the reference amplitude", true)));
  t.push_back(VWC_PARAM(SP, noise.read_noise_amplitude, "sensor.noise.read_noise_amplitude",
                        Info("", 0, kMaxAmplitude, "Kinect v2 temporal sigma (~r^2 beyond 2 m)",
                             "read noise as an amplitude")));
  t.push_back(VWC_PARAM(SP, noise.ambient_klux, "sensor.noise.ambient_klux",
                        Info("klux", 0, 200, "indoor light: 0; daylight ~100", "ambient light")));
  t.push_back(VWC_PARAM(SP, noise.ambient_amplitude_per_klux,
                        "sensor.noise.ambient_amplitude_per_klux",
                        Info("", 0, kMaxAmplitude, "sunlight at 850 nm vs a phone emitter",
                             "ambient amplitude of a white surface per klux")));
  t.push_back(VWC_PARAM(SP, noise.saturation_amplitude, "sensor.noise.saturation_amplitude",
                        Info("", 0, kMaxAmplitude, "Tango frame: valid points from 0.15 m",
                             "signal that saturates a pixel", true)));
  t.push_back(VWC_PARAM(SP, noise.modulation_frequency_hz, "sensor.noise.modulation_frequency_hz",
                        Info("Hz", 1e5, 1e10, "pmd REAL3: 80.32 MHz", "modulation frequency")));
  t.push_back(VWC_PARAM(
      SP, noise.unambiguous_range_m, "sensor.noise.unambiguous_range_m",
      Info("m", 0.1, 1000, "c / (2 * 20.08 MHz), both frequencies", "where ranges wrap")));
  t.push_back(VWC_PARAM(SP, noise.dropout_amplitude, "sensor.noise.dropout_amplitude",
                        Info("", 0, kMaxAmplitude, "Tables 5.1, 5.2: 37 % of the pixels return",
                             "amplitude at which half the pixels return", true)));
  t.push_back(
      VWC_PARAM(SP, noise.dropout_softness, "sensor.noise.dropout_softness",
                Info("", 0, kMaxAmplitude, kMeasured, "width of the dropout logistic", true)));
  t.push_back(
      VWC_PARAM(SP, noise.flying_threshold_m, "sensor.noise.flying_threshold_m",
                Info("m", 0, kMaxRangeM, kMeasured, "depth jump that marks an edge", true)));
  t.push_back(VWC_PARAM(SP, noise.flying_probability, "sensor.noise.flying_probability",
                        Info("", 0, 1, kMeasured, "chance of a mixed edge pixel")));
  t.push_back(VWC_PARAM(SP, noise.confidence_amplitude, "sensor.noise.confidence_amplitude",
                        Info("", 0, kMaxAmplitude, kMeasured, "C = 1 - exp(-a / this)", true)));
  t.push_back(VWC_PARAM(SP, noise.illumination_falloff, "sensor.noise.illumination_falloff",
                        Info("", 0, kMaxFalloff, "the cos^4 law", "cos^n falloff to the edges")));
  t.push_back(VWC_PARAM(SP, noise.multipath_block_px, "sensor.noise.multipath_block_px",
                        Info("px", 1, 64, "~1 ms a frame at 224 x 172 (README)",
                             "multipath between blocks of n x n pixels")));
}

// The motion over the exposure and the pose errors (renderer/simulator.h).
void AddMotionPose(std::vector<core::Param<SP>>& t) {
  const char* tango = "Tango's fused pose (renderer/sensor_profile.h)";
  t.push_back(VWC_PARAM(SP, motion.enabled, "sensor.motion.enabled",
                        Switch("the phone moves over the exposure")));
  t.push_back(VWC_PARAM(
      SP, motion.exposure_s, "sensor.motion.exposure_s",
      Info("s", 0, 0.2, "Royale MODE_9_5FPS_2000: 9 raw images", "first to last raw phase image")));
  t.push_back(VWC_PARAM(SP, pose.enabled, "sensor.pose.enabled",
                        Switch("pose and gravity errors as Tango delivers them")));
  t.push_back(VWC_PARAM(SP, pose.gravity_noise_deg, "sensor.pose.gravity_noise_deg",
                        Info("deg", 0, 45, tango, "white tilt noise per frame")));
  t.push_back(VWC_PARAM(SP, pose.gravity_bias_deg, "sensor.pose.gravity_bias_deg",
                        Info("deg", 0, 45, tango, "Gauss-Markov tilt bias sigma")));
  t.push_back(VWC_PARAM(SP, pose.gravity_bias_time_s, "sensor.pose.gravity_bias_time_s",
                        Info("s", 0.01, 1e6, tango, "tilt bias correlation time")));
  t.push_back(VWC_PARAM(SP, pose.heading_noise_deg, "sensor.pose.heading_noise_deg",
                        Info("deg", 0, 90, tango, "white yaw noise per frame")));
  t.push_back(VWC_PARAM(
      SP, pose.heading_bias_deg, "sensor.pose.heading_bias_deg",
      Info("deg", 0, 90, "Tango: ~1 % of the distance walked", "Gauss-Markov yaw bias sigma")));
  t.push_back(VWC_PARAM(SP, pose.heading_bias_time_s, "sensor.pose.heading_bias_time_s",
                        Info("s", 0.01, 1e6, tango, "yaw bias correlation time")));
  t.push_back(VWC_PARAM(SP, pose.latency_s, "sensor.pose.latency_s",
                        Info("s", 0, 1, "Tango matches the pose to the cloud: ~0",
                             "the delivered pose is this old")));
}

}  // namespace

const std::vector<core::Param<SensorProfile>>& SensorParamTable() {
  static const std::vector<core::Param<SP>> table = [] {
    std::vector<core::Param<SP>> t;
    AddCamera(t);
    AddSwitches(t);
    AddNoise(t);
    AddMotionPose(t);
    return t;
  }();
  return table;
}

}  // namespace vwc::renderer
