// A ToF sensor profile: the camera model and the parameters of its noise. Profiles are data:
// `phab2pro` is built in, any other camera is a YAML file (renderer/profiles/README.md).
#pragma once

#include <filesystem>
#include <string>

#include "core/intrinsics.h"

namespace vwc::renderer {

// The ToF noise model (equations in renderer/tof_model.h); every effect can be switched off on
// its own. Defaults: the Phab 2 Pro's pmd ToF camera (sigma about 1 % of depth, as pmd specifies
// for its 224 x 172 sensors at 5 FPS); calibrating the profile means editing these values.
struct ToFNoiseParams {
  bool axial_noise = true;     // Gaussian range noise along the ray
  bool dropout = true;         // no return when the amplitude is low (soft, probabilistic)
  bool flying_pixels = true;   // mixed depths at depth discontinuities
  bool range_limits = true;    // no return below min_range_m (saturation) or beyond max_range_m
  bool specular_holes = true;  // no return from specular materials (glass, mirror)

  // amplitude a = reflectivity * cos(incidence) / (range / 1 m)^2, dimensionless
  double sigma_floor_m = 0.002;        // axial sigma left at any amplitude (timing jitter), m
  double sigma_ref_m = 0.01;           // axial sigma at sigma_ref_amplitude (1 % of 1 m) ...
  double sigma_ref_amplitude = 0.5;    // ... = mid-grey (0.5) at 1 m, head on; sigma ~ 1/sqrt(a)
  double dropout_amplitude = 0.065;    // a50: amplitude at which half the pixels return;
                                       // calibrated so that office_clutter and corridor return
                                       // 30-45 % of the pixels (Tables 5.1, 5.2)
  double dropout_softness = 0.5;       // width of the logistic in ln(a); larger is softer
  double flying_threshold_m = 0.15;    // clean depth jump to a 4-neighbour that marks an edge, m
  double flying_probability = 0.5;     // chance that an edge pixel returns a mixed depth, 0..1
  double confidence_amplitude = 0.05;  // C = 1 - exp(-a / confidence_amplitude)
  // the illumination cone and the lens dim the field of view towards its edges: a is multiplied
  // by cos^n of the angle between the pixel's ray and the optical axis (n = 4: the cos^4 law)
  double illumination_falloff = 4.0;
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
};

// The built-in Lenovo Phab 2 Pro depth camera.
SensorProfile Phab2ProProfile();

// "phab2pro" or a path to a profile YAML file. Throws scenes::SceneError on a bad file.
SensorProfile LoadSensorProfile(const std::string& name_or_path);

}  // namespace vwc::renderer
