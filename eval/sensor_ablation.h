// The sensitivity report (issue 10 §1, `vwc eval --ablate-sensor`): the whole sweep again with each
// effect of the sensor profile switched off in turn (renderer::SensorEffectNames), and per method
// the change in pooled floor IoU and in the warnings: which effect makes which method fail.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eval/report.h"
#include "eval/runner.h"
#include "scenes/scene.h"

namespace vwc::eval {

// One method's pooled figures in one run.
struct AblationFigures {
  std::optional<double> floor_iou;
  std::int64_t missed_warnings = 0, false_warnings = 0, timed_missed_warnings = 0;
};

struct AblationRow {
  std::string effect;
  bool active = false;                   // on in some scene's profile: the run was made
  std::vector<AblationFigures> methods;  // in Report::methods order; empty when inactive
};

struct SensorAblation {
  std::vector<AblationFigures> full;  // every effect as the profiles have it
  std::vector<AblationRow> rows;      // one per effect, in SensorEffectNames order
};

// The figures of a report, per method.
std::vector<AblationFigures> AblationFiguresOf(const Report& report);

// Runs the sweep once per effect that some scene's profile has on, with that effect off (no
// pictures, no progress); `full` is the report of the run with every effect as configured.
// Throws what RunEvaluation throws.
SensorAblation AblateSensor(const std::vector<scenes::Scene>& scenes, const EvalOptions& options,
                            const Report& full);

// {"full": {method: figures}, "effects": [{"effect", "active", "methods": {method: {figures,
// "delta_floor_iou", "delta_missed_warnings", "delta_false_warnings",
// "delta_timed_missed_warnings"}}}]}
nlohmann::ordered_json ToJson(const SensorAblation& ablation,
                              const std::vector<core::Method>& methods);

}  // namespace vwc::eval
