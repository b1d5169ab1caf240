// JSON views of the parameter structs, the one implementation every report uses (`vwc run`,
// `vwc bench` and the evaluation reports record the full parameter set, DESIGN.md).
#pragma once

#include <nlohmann/json.hpp>

#include "core/pipeline.h"
#include "core/virtual_clock_runtime.h"
#include "core/warnings.h"
#include "renderer/sensor_profile.h"

namespace vwc::eval {

nlohmann::json ToJson(const core::PipelineParams& params);
nlohmann::json ToJson(const core::TactileParams& params);
// The device's stage times of the virtual-clock runtime.
nlohmann::json ToJson(const core::TimingProfile& profile);
// The camera: image size, focal lengths, principal point and Brown distortion.
nlohmann::json ToJson(const core::Intrinsics& K);
// The camera model, range limits, Eq. 3.1 calibration and noise of a sensor profile.
nlohmann::json ToJson(const renderer::SensorProfile& profile);

}  // namespace vwc::eval
