// `vwc tune`: a seeded random search over the pipeline parameters the thesis leaves open
// (eval/params_file.h), on training seeds of the scene library, with the figures of the chosen
// set on held-out seeds (issue 11 §1).
//
// Objective, in this order: zero missed warnings; the fewest scenes whose false-vibration frames
// exceed max_false_fraction (issue 11's goals: "no scene's false vibration frames above 5 %");
// then the combined method's pooled floor IoU over every training scene and seed; ties go to the
// earlier trial. Trial 0 is the
// base set (the code's defaults); trial t > 0 redraws a few of the base's parameters (two on
// average) from the search space by a counter RNG on (search seed, t) alone, so every trial is
// independent of the others and of the order they run in.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/input/json_file.h"
#include "core/parameters.h"
#include "eval/runner.h"

namespace vwc::eval {

struct TuneOptions {
  EvalOptions base;  // scenes' run options; methods, seed and seeds are set per stage below
  std::uint64_t train_seed = 1;  // training seeds train_seed .. + train_seeds - 1
  int train_seeds = 3;
  std::uint64_t test_seed = 4;  // held-out seeds
  int test_seeds = 3;
  int budget = 24;                   // trials, the base set included
  std::uint64_t search_seed = 1;     // of the parameter draws
  double max_false_fraction = 0.05;  // a scene's false-vibration frames over its frames (issue 11)
  bool IsValid(std::string* error) const;
};

// One dimension of the search space: a parameter's draw (core::ParamSearch) or a joint draw.
struct SearchDimension {
  const core::Param<core::PipelineParams>* param = nullptr;
  const core::JointSearch* joint = nullptr;
};
// The search space, from the parameter registry (core/parameters.h): every parameter with a
// draw, in the registry's order, then the joint draws.
std::vector<SearchDimension> SearchSpace();

// Trial t's parameter set: the base for t = 0, else a draw from the search space.
core::PipelineParams TrialParams(const core::PipelineParams& base, std::uint64_t search_seed,
                                 int trial);

struct TrialResult {
  int trial = 0;
  core::PipelineParams params;
  Metrics train;          // the combined method, pooled over the training scenes and seeds
  bool feasible = false;  // no missed warning
  int noisy_scenes = 0;   // scenes whose false-vibration frames exceed max_false_fraction
};

struct TuneResult {
  std::vector<TrialResult> trials;
  int best = 0;                 // index into trials
  Report test_best, test_base;  // the held-out seeds, every method
};

// Runs the search and the held-out evaluation. `progress` (may be empty) hears each trial.
TuneResult RunTune(const std::vector<scenes::Scene>& scenes, const TuneOptions& options,
                   const std::function<void(const TrialResult&)>& progress = {});

// The search split into independent pieces (issue 15: array tasks on a cluster); RunTune is
// ChooseAndHoldOut(RunTrials(0, budget - 1)).
// Trials first..last (0 <= first <= last < budget) on the training seeds, in trial order.
std::vector<TrialResult> RunTrials(const std::vector<scenes::Scene>& scenes,
                                   const TuneOptions& options, int first, int last,
                                   const std::function<void(const TrialResult&)>& progress = {});
// The choice among every trial 0..budget-1 (in trial order), and the held-out run of the chosen
// and the base set. Throws std::invalid_argument unless the trials are exactly 0..budget-1.
TuneResult ChooseAndHoldOut(const std::vector<scenes::Scene>& scenes, const TuneOptions& options,
                            std::vector<TrialResult> trials);

// One trial's figures as JSON (its entry of the search JSON), and back: the parameters are
// redrawn from (base, search seed, trial) and must equal the recorded ones, so that a trial run
// by another build of vwc is not merged. `in` names the file and field in the messages; throws
// input::InputError.
nlohmann::ordered_json TrialJson(const TrialResult& trial);
TrialResult TrialFromJson(const input::JsonAt<nlohmann::ordered_json>& in,
                          const core::PipelineParams& base, std::uint64_t search_seed);

// The search as JSON: options, every trial's parameters and training figures, the choice, and
// the held-out figures of the chosen and the base set per method.
nlohmann::ordered_json TuneJson(const TuneResult& result, const TuneOptions& options);

}  // namespace vwc::eval
