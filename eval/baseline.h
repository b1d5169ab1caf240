// Regression baselines (issue 4 §3): the committed figures of every scene and method, and the
// comparison that makes `vwc eval --baseline FILE` exit with status 3 when one falls below.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/input/json_file.h"
#include "eval/bench.h"
#include "eval/report.h"

namespace vwc::eval {

// The metrics a baseline holds, whether higher is better, and the default tolerance.
struct BaselineMetric {
  const char* name;
  bool higher_is_better;
  double tolerance;    // a regression is a change beyond this in the bad direction
  bool timed = false;  // from the virtual clock: compared only under the same timing profile
};
const std::vector<BaselineMetric>& BaselineMetrics();
// The families of scene metrics a baseline must cover (issue 24): floor, safety, timing, hazards;
// the real recordings and the speed ratios are families of their own (BaselineGaps).
struct BaselineFamily {
  const char* name;
  std::vector<std::string> metrics;
};
const std::vector<BaselineFamily>& BaselineFamilies();
// The metrics of a real recording a baseline holds; each falls with floor_iou's tolerance.
const std::vector<std::string>& RealBaselineMetrics();
// The metric of that name, or nullptr; whether a name is one of RealBaselineMetrics.
const BaselineMetric* FindBaselineMetric(const std::string& name);
bool IsRealBaselineMetric(const std::string& name);

struct Baseline {
  int frames_limit = 0;  // the sweep it was measured on: a baseline compares only to the same
  std::uint64_t seed = 1;
  int seeds = 1;
  std::string timing;  // the timing profile of the timed metrics ("" in a baseline without them)
  std::map<std::string, double> tolerance;  // per metric name
  // scene -> method -> metric -> value (empty optional: undefined in the baseline run)
  std::map<std::string, std::map<std::string, std::map<std::string, std::optional<double>>>> values;
  // recording -> method -> metric (RealBaselineMetrics) of the real recordings (`--real`); the
  // device's methods only (the peer is not one); empty when the run had none
  std::map<std::string, std::map<std::string, std::map<std::string, std::optional<double>>>> real;
  // the sensitivity report of the run (`--ablate-sensor`, eval/sensor_ablation.h); null when it
  // had none. Its changes are notes, not regressions: it says why a method moved.
  nlohmann::json sensor_ablation;
  // every method's complete time as a ratio to the reference's (eval/bench.h), measured on the
  // release build that wrote it; empty in a baseline without them
  std::optional<SpeedRatios> speed;
};

// What a baseline lacks to guard a run of these scenes and methods with real recordings: one
// line per gap (a scene or a method missing, a family's metric missing, a family without any
// measured value, no real recordings, no speed ratio of a method, no timing profile). Empty: it
// covers everything the report says.
std::vector<std::string> BaselineGaps(const Baseline& baseline,
                                      const std::vector<std::string>& scenes,
                                      const std::vector<std::string>& methods);

// How far an effect's floor IoU change may move from the baseline's before a note says so.
constexpr double kAblationNoteIoU = 0.02;

// The baseline of a report, with the default tolerances.
Baseline BaselineOf(const Report& report);
nlohmann::json ToJson(const Baseline& baseline);
// Throws input::InputError "FILE:LINE:COL: field: what is wrong" (core/input/json_file.h); without
// the file's text (a baseline made in memory) "FILE: field: what is wrong".
Baseline BaselineFromJson(const nlohmann::json& json,
                          const std::filesystem::path& file = "baseline",
                          std::string_view text = {});

// Checks the fields of a sensitivity report (eval/sensor_ablation.h, "sensor_ablation" of a report
// or a baseline) that the comparison and the HTML page read: {"effects": [{"effect", "active",
// "methods": {NAME: {"delta_floor_iou", "delta_missed_warnings", ...}}}]}; null (not run) passes.
// Throws input::InputError naming the field.
template <typename Json>
void CheckAblationJson(const input::JsonAt<Json>& ablation);

struct Regression {
  std::string scene, method, metric;
  std::optional<double> value;  // empty: the run has no value where the baseline has one
  double baseline = 0;
  double tolerance = 0;
  bool higher_is_better = true;
  std::string Message() const;  // "carpet_far combined floor_iou 0.81 < baseline 0.93 - 0.01"
};

struct BaselineComparison {
  std::vector<Regression> regressions;
  std::vector<std::string> uncovered;  // scenes, methods or recordings of the run it lacks
  std::vector<std::string> notes;      // what the run lacks, and the sensitivity report's moves
  int compared = 0;                    // metric values compared
  bool Passed() const { return regressions.empty() && uncovered.empty(); }
  int ExitStatus() const { return Passed() ? 0 : 3; }  // DESIGN.md: 3 regression below baseline
  std::string BriefReport() const;
  std::string FullReport() const;  // one line per regression and note
};

// Compares every scene and method both hold; a scene, method or recording of the run that the
// baseline lacks fails the comparison (it would go unguarded). Throws std::runtime_error when the
// baseline was measured on another sweep (frames, seed or seeds differ): its figures would not
// apply; and input::InputError when it shares no value with the run (a baseline of other scenes).
BaselineComparison CompareToBaseline(const Report& report, const Baseline& baseline);
// The first of those checks alone, for a run not yet made: throws std::runtime_error when the
// baseline was measured with other frames, seed or seeds.
void CheckSweep(const Baseline& baseline, int frames_limit, std::uint64_t seed, int seeds);

}  // namespace vwc::eval
