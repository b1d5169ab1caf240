// JSON views of the pipeline's parameters and results, shared by `vwc run`, `bench` and reports.
#pragma once

#include <nlohmann/json.hpp>

#include "core/pipeline.h"
#include "core/warnings.h"

namespace vwc::sim {

nlohmann::json ToJson(const core::PipelineParams& params);
nlohmann::json ToJson(const core::HoughLine& line);
nlohmann::json ToJson(const core::PlaneResult& plane);
nlohmann::json ToJson(const core::SoundEvent& event);

// One frame's result: line search, plane, labels (optional, they are long), CPH, timings.
nlohmann::json FrameJson(const core::FrameResult& result, bool with_labels);

}  // namespace vwc::sim
