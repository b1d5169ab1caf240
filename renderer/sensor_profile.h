// A ToF sensor profile: the camera model and the parameters of its noise. Profiles are data:
// `phab2pro` is built in, any other camera is a YAML file (renderer/profiles/README.md).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/intrinsics.h"
#include "scenes/scene.h"

namespace vwc::renderer {

// The ToF noise model (equations in renderer/tof_model.h); every effect can be switched off on
// its own. Defaults: the Phab 2 Pro's pmd / Infineon REAL3 224 x 172 ToF camera, calibrated
// against real ToF frames with `vwc validate-sensor` (docs/sensor.md); each
// default names its source.
struct ToFNoiseParams {
  bool axial_noise = true;     // Gaussian range noise along the ray (shot noise)
  bool read_noise = true;      // read and background noise: sigma grows with r^2 at low signal
  bool dropout = true;         // no return when the signal-to-noise is low (soft, probabilistic)
  bool flying_pixels = true;   // mixed depths at depth discontinuities
  bool mixed_pixels = true;    // ... as the phasor sum of both returns, weighted by amplitude
                               // (off: mixed uniformly between the two depths)
  bool multipath = false;      // light that bounced off a second visible surface first (on in
                               // the `realistic` profile)
  bool saturation = true;      // no return where the signal (active + ambient) saturates
  bool phase_wrapping = true;  // ranges beyond the unambiguous range wrap around
  bool ambient_light = true;   // ambient light's shot noise and saturation (ambient_klux)
  bool range_limits = true;    // no return below min_range_m (saturation) or beyond max_range_m
  bool specular_holes = true;  // no return from specular materials (glass, mirror)

  // amplitude a = reflectivity * cos(incidence) / (range / 1 m)^2, dimensionless
  double sigma_floor_m = 0.0003;       // axial sigma left at any signal (timing jitter, 0.1 mm
                                       // depth quantisation of Tango's clouds), m
  double sigma_ref_m = 0.0018;         // shot-noise sigma at sigma_ref_amplitude: calibrated so
                                       // that a white wall at 0.5 m gives ~0.6-1 mm (Tango Asus
                                       // Zenfone AR, same REAL3 chip family: 0.43-0.70 mm) ...
  double sigma_ref_amplitude = 0.5;    // ... = mid-grey (0.5) at 1 m, head on; sigma ~ 1/sqrt(a)
  double read_noise_amplitude = 0.02;  // read noise as the signal amplitude whose shot noise
                                       // equals it: below it sigma ~ 1/a ~ r^2 (Kinect v2 native
                                       // temporal sigma 1.95 mm at 1.5-2 m, 7.35 mm at 3-4 m:
                                       // ~r^2 beyond ~2 m; Lange & Seitz 2001, IEEE JQE 37(3))
  double ambient_klux = 0.0;           // ambient light on the scene, klux (0: artificial indoor
                                       // light, which has almost nothing at 850-940 nm; a
                                       // sunlit room ~10, daylight outdoors ~100)
  double ambient_amplitude_per_klux = 0.5;  // ambient signal of a white (1.0) surface per klux,
                                            // in amplitude units: sunlight ~0.95 W/m^2/nm at
                                            // 850 nm per 100 klux through a ~50 nm filter vs a
                                            // phone emitter of ~0.2 W average over ~0.9 sr
  double saturation_amplitude = 40.0;       // active + ambient signal at which a pixel saturates: a
                                       // white (0.8) surface head on at 0.14 m (the Tango frame
                                       // has valid points down to 0.15 m, data/tof README)
  double modulation_frequency_hz = 80.32e6;  // the phase of the mixed pixels and multipath:
                                             // pmd REAL3's 80.32 MHz (Royale's dual-frequency
                                             // use cases pair it with 60.24 MHz)
  double unambiguous_range_m = 7.46;         // where ranges wrap: c / (2 * 20.08 MHz) with both
                                             // frequencies unwrapped (one alone: 1.87 m); not
                                             // confirmed for the Phab 2 Pro's module
  double dropout_amplitude = 0.05;           // a50: effective amplitude at which half the pixels
                                    // return (the device's confidence filter); calibrated so
                                    // that office_clutter and corridor return 30-45 % of the
                                    // pixels (Tables 5.1, 5.2: 37 %)
  double dropout_softness = 0.5;       // width of the logistic in ln(a); larger is softer
  double flying_threshold_m = 0.15;    // clean depth jump to a 4-neighbour that marks an edge, m
  double flying_probability = 0.5;     // chance that an edge pixel returns a mixed depth, 0..1
  double confidence_amplitude = 0.05;  // C = 1 - exp(-a / confidence_amplitude)
  // the illumination cone and the lens dim the field of view towards its edges: a is multiplied
  // by cos^n of the angle between the pixel's ray and the optical axis (n = 4: the cos^4 law)
  double illumination_falloff = 4.0;
  int multipath_block_px = 12;  // multipath is computed between blocks of n x n pixels (19 x 15
                                // blocks at 224 x 172: 3.4 ms a frame on a
                                // second core, docs/sensor.md)
};

// The frame's motion over its exposure: the raw phase images of a ToF frame are taken one after
// another while the phone moves (renderer/tof_model.h, "motion").
struct MotionParams {
  bool enabled = false;      // on in the `realistic` profile
  double exposure_s = 0.02;  // first to last raw phase image: pmd's 5 FPS use cases take 9 raw
                             // images of up to 2 ms each (Royale MODE_9_5FPS_2000), not
                             // confirmed for the Phab 2 Pro
};

// Pose and gravity as Tango delivers them (renderer/simulator.h): white noise, a slow bias
// (first-order Gauss-Markov, stationary sigma and correlation time) and latency.
struct PoseNoiseParams {
  bool enabled = false;               // on in the `realistic` profile
  double gravity_noise_deg = 0.1;     // per frame, on each tilt axis (accelerometer noise)
  double gravity_bias_deg = 0.5;      // slow tilt error: linear acceleration leaking into the
                                      // fused gravity while walking
  double gravity_bias_time_s = 5.0;   // its correlation time
  double heading_noise_deg = 0.2;     // per frame, about the vertical
  double heading_bias_deg = 2.0;      // slow yaw drift of visual-inertial tracking (Tango:
                                      // ~1 % of the distance walked)
  double heading_bias_time_s = 30.0;  // its correlation time
  double latency_s = 0.0;             // the pose delivered with a cloud is this old (Tango
                                      // matches the pose to the cloud's timestamp: ~0)
};

struct SensorProfile {
  std::string name = "phab2pro";
  core::Intrinsics intrinsics;  // defaults: Phab 2 Pro Tango calibration (core/intrinsics.h)
  double min_range_m = 0.2;     // saturation below 0.2 m (§4.4.1)
  double max_range_m = 4.0;     // beyond this the ToF camera returns nothing
  // Eq. 3.1 floor-line angle = k * tilt + d for this camera, used by the thesis window. The
  // thesis fitted k = 0.1478, d = 163.223 deg on the real phone (§3.1); `vwc calibrate` refits
  // them on the simulated one.
  double hough_k = 0.1478;
  double hough_d_deg = 163.223;
  ToFNoiseParams noise;
  MotionParams motion;
  PoseNoiseParams pose;
};

// The built-in Lenovo Phab 2 Pro depth camera.
SensorProfile Phab2ProProfile();

// The effects of a profile that `vwc eval --ablate-sensor` turns off one at a time, by name.
std::vector<std::string> SensorEffectNames();
// The profile with one effect off. Throws std::invalid_argument on an unknown name.
SensorProfile WithoutEffect(SensorProfile profile, const std::string& effect);
// Whether the effect acts in this profile: switched on (ambient light: with some ambient_klux).
// Throws std::invalid_argument on an unknown name.
bool EffectActive(SensorProfile profile, const std::string& effect);

// "phab2pro" or a path to a profile YAML file. Throws scenes::SceneError on a bad file.
SensorProfile LoadSensorProfile(const std::string& name_or_path);

// The profile a command renders `scene_sensor` with: `--sensor` (override) when given, else
// the scene's own.
SensorProfile LoadSensorProfile(const std::string& scene_sensor, const std::string& override_name);
// The same for a scene: a bad profile of the scene's own is reported at its `sensor` field
// ("SCENE:LINE:COL: sensor: PROFILE...: what is wrong").
SensorProfile LoadSensorProfile(const scenes::Scene& scene, const std::string& override_name);

}  // namespace vwc::renderer
