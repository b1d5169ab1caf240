// The sensor profile's fields in the parameter registry (core/parameters.h): the camera, its
// range and Eq. 3.1 line, the ToF noise, the motion over the exposure and the pose errors, named
// "sensor." + their path in SensorProfile (the profile file's keys without "sensor.").
#pragma once

#include <vector>

#include "core/parameters.h"
#include "renderer/sensor_profile.h"

namespace vwc::renderer {

// Every field of SensorProfile but its name. The ranges are the profile file's: no value reaches
// the renderer or OpenCV that they cannot use (README "Sensor profiles").
const std::vector<core::Param<SensorProfile>>& SensorParamTable();

}  // namespace vwc::renderer
