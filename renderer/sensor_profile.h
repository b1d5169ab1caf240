// A ToF sensor profile: the camera model and the parameters of its noise. Profiles are data:
// `phab2pro` is built in, any other camera is a YAML file (renderer/profiles/README.md).
#pragma once

#include <filesystem>
#include <string>

#include "core/intrinsics.h"

namespace vwc::renderer {

// The ToF noise model; every effect can be switched off on its own (renderer/tof_model.h).
struct ToFNoiseParams {
  bool axial_noise = true;     // Gaussian depth noise along the ray
  bool dropout = true;         // no return when the amplitude is low (soft, probabilistic)
  bool flying_pixels = true;   // mixed depths at depth discontinuities
  bool range_limits = true;    // no return below min_range_m (saturation) or beyond max_range_m
  bool specular_holes = true;  // no return from specular materials (glass, mirror)

  // amplitude a = reflectivity * cos(incidence) / (z / 1 m)^2, dimensionless
  double sigma_floor_m = 0.002;   // axial sigma that remains at any amplitude
  double sigma_ref_m = 0.006;     // axial sigma at amplitude sigma_ref_amplitude ...
  double sigma_ref_amplitude = 0.1;  // ... falling as 1/sqrt(a) above it (shot noise)
  double dropout_amplitude = 0.012;  // amplitude at which half the pixels return
  double dropout_softness = 0.5;     // width of the logistic in ln(a); larger is softer
  double flying_threshold_m = 0.15;  // depth jump to a 4-neighbour that marks an edge pixel
  double flying_probability = 0.5;   // chance that an edge pixel returns a mixed depth
  double confidence_amplitude = 0.05;  // C = 1 - exp(-a / confidence_amplitude)
};

struct SensorProfile {
  std::string name = "phab2pro";
  core::Intrinsics intrinsics;  // defaults: Phab 2 Pro Tango calibration (core/intrinsics.h)
  double min_range_m = 0.2;     // saturation below 0.2 m (§4.4.1)
  double max_range_m = 4.0;     // beyond this the ToF camera returns nothing
  ToFNoiseParams noise;
};

// The built-in Lenovo Phab 2 Pro depth camera.
SensorProfile Phab2ProProfile();

// "phab2pro" or a path to a profile YAML file. Throws scenes::SceneError on a bad file.
SensorProfile LoadSensorProfile(const std::string& name_or_path);

}  // namespace vwc::renderer
