#include "eval/tune.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "core/input/input_checks.h"
#include "core/parameters.h"
#include "eval/params_json.h"

namespace vwc::eval {

namespace {

// splitmix64 (Steele et al. 2014): the counter RNG of the draws.
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// The draws of one trial: uniform in [0, 1), one after another.
class Draws {
 public:
  Draws(std::uint64_t seed, int trial) : state_(Mix(seed) ^ Mix(0x7475ull + trial)) {}
  double Uniform() { return static_cast<double>(Mix(state_++) >> 11) * 0x1p-53; }
  double Between(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  double Pick(const std::vector<double>& choices) {
    const std::size_t n = choices.size();
    return choices[std::min<std::size_t>(n - 1, static_cast<std::size_t>(Uniform() * n))];
  }

 private:
  std::uint64_t state_;
};

// The method whose open parameters vwc tune chooses: the thesis's (docs/methods-and-tuning.md).
core::Method TunedMethod() { return core::MethodNamed("combined"); }

using PipelineParam = core::Param<core::PipelineParams>;

const PipelineParam& Named(const std::string& name) {
  const PipelineParam* p = core::FindParam(core::PipelineParamTable(), name);
  if (!p) throw std::logic_error("tune: the search names no parameter " + name);
  return *p;
}

// One parameter's draw (core::ParamSearch); a parameter that keeps its ratio to it follows.
void DrawParam(const PipelineParam& param, Draws& d, core::PipelineParams& p) {
  const core::ParamSearch& s = param.info.search;
  double v = 0;
  if (s.kind == core::ParamSearch::Kind::kUniform) v = d.Between(s.lo, s.hi);
  if (s.kind == core::ParamSearch::Kind::kChoice) v = d.Pick(s.choices);
  if (s.kind == core::ParamSearch::Kind::kFactorOf) v = Named(s.of).get(p) * d.Between(s.lo, s.hi);
  if (s.round) v = std::round(v);
  if (!s.keeps_ratio.empty()) {
    const PipelineParam& follower = Named(s.keeps_ratio);
    const double ratio = follower.get(p) / param.get(p);
    const double moved = v * ratio;
    follower.set(p, follower.info.search.round ? std::round(moved) : moved);
  }
  param.set(p, v);
}

// Several parameters scaled by one factor, each clamped to its own span.
void DrawJoint(const core::JointSearch& joint, Draws& d, core::PipelineParams& p) {
  const double scale = d.Between(joint.factor_lo, joint.factor_hi);
  for (const core::JointSearch::Member& m : joint.members) {
    const PipelineParam& param = Named(m.name);
    const double v = std::clamp(param.get(p) * scale, m.lo, m.hi);
    param.set(p, joint.round ? std::round(v) : v);
  }
}

// Where the combined method stands in a report's methods.
std::size_t CombinedIndex(const Report& report) {
  for (std::size_t m = 0; m < report.methods.size(); ++m)
    if (report.methods[m] == TunedMethod()) return m;
  throw std::logic_error("tune: the report has no combined method");
}

// The pooled metrics of the combined method in a report.
Metrics CombinedMetrics(const Report& report) {
  return MetricsOf(SummaryCounts(report)[CombinedIndex(report)]);
}

// The scenes of a report whose combined method vibrates falsely in more than `limit` of frames.
int NoisyScenes(const Report& report, double limit) {
  const std::size_t m = CombinedIndex(report);
  int noisy = 0;
  for (const SceneReport& s : report.scenes)
    noisy += s.methods[m].counts.false_warnings > limit * s.methods[m].counts.frames;
  return noisy;
}

// Whether a beats b: feasible first, then fewer noisy scenes, then the higher pooled floor IoU.
bool Better(const TrialResult& a, const TrialResult& b) {
  if (a.feasible != b.feasible) return a.feasible;
  if (a.noisy_scenes != b.noisy_scenes) return a.noisy_scenes < b.noisy_scenes;
  return a.train.floor_iou.value_or(0) > b.train.floor_iou.value_or(0);
}

EvalOptions StageOptions(const TuneOptions& o, const core::PipelineParams& params,
                         std::uint64_t seed, int seeds, std::vector<core::Method> methods) {
  EvalOptions e = o.base;
  e.pipeline = params;
  e.seed = seed, e.seeds = seeds;
  e.methods = std::move(methods);
  e.progress = false;
  return e;
}

nlohmann::ordered_json MetricsJson(const Metrics& m) {
  return {{"floor_iou", m.floor_iou ? nlohmann::json(*m.floor_iou) : nlohmann::json()},
          {"missed_warnings", m.missed_warnings},
          {"false_warnings", m.false_warnings}};
}

// Per method of a held-out report: pooled and per scene floor IoU, missed and false warnings.
nlohmann::ordered_json HeldOutJson(const Report& report) {
  nlohmann::ordered_json out;
  const std::vector<Counts> pooled = SummaryCounts(report);
  for (std::size_t m = 0; m < report.methods.size(); ++m) {
    nlohmann::ordered_json scenes;
    for (const SceneReport& s : report.scenes)
      scenes[s.scene] = MetricsJson(MetricsOf(s.methods[m].counts));
    out[std::string(core::MethodName(report.methods[m]))] = {
        {"pooled", MetricsJson(MetricsOf(pooled[m]))}, {"scenes", scenes}};
  }
  return out;
}

}  // namespace

bool TuneOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (budget < 1) return fail("budget must be at least 1");
  if (!(max_false_fraction >= 0 && max_false_fraction <= 1))
    return fail("max_false_fraction must lie in [0, 1]");
  if (train_seeds < 1 || test_seeds < 1) return fail("seeds: at least one training and one test");
  // each range within 2^64 - 1 (never wrapped to seed 0)
  if (const std::string why = input::SeedSpanProblem(train_seed, train_seeds); !why.empty())
    return fail("train seeds: " + why);
  if (const std::string why = input::SeedSpanProblem(test_seed, test_seeds); !why.empty())
    return fail("test seeds: " + why);
  // the held-out seeds must not overlap the training ones (last seeds inclusive: no overflow)
  const std::uint64_t train_last = train_seed + (train_seeds - 1);
  const std::uint64_t test_last = test_seed + (test_seeds - 1);
  if (test_seed <= train_last && train_seed <= test_last)
    return fail("the test seeds overlap the training seeds");
  return base.IsValid(error);
}

std::vector<SearchDimension> SearchSpace() {
  std::vector<SearchDimension> space;
  for (const core::Param<core::PipelineParams>& p : core::PipelineParamTable())
    if (p.info.search.kind != core::ParamSearch::Kind::kNone) space.push_back({&p, nullptr});
  for (const core::JointSearch& j : core::PipelineJointSearches()) space.push_back({nullptr, &j});
  return space;
}

core::PipelineParams TrialParams(const core::PipelineParams& base, std::uint64_t search_seed,
                                 int trial) {
  if (trial == 0) return base;
  Draws d(search_seed, trial);
  // which dimensions this trial redraws: each with probability 2 / n (two on average, at least
  // one), the others keep the base's values, so that the trials explore around the base set
  // instead of far from it in all n dimensions at once
  const std::vector<SearchDimension> space = SearchSpace();
  const double n = static_cast<double>(space.size());
  std::vector<bool> redraw(space.size());
  for (std::size_t i = 0; i < redraw.size(); ++i) redraw[i] = d.Uniform() < 2.0 / n;
  redraw[static_cast<std::size_t>(d.Uniform() * n)] = true;
  core::PipelineParams p = base;
  // the chosen dimensions, in the space's order
  for (std::size_t i = 0; i < space.size(); ++i) {
    if (!redraw[i]) continue;
    if (space[i].param)
      DrawParam(*space[i].param, d, p);
    else
      DrawJoint(*space[i].joint, d, p);
  }
  return p;
}

std::vector<TrialResult> RunTrials(const std::vector<scenes::Scene>& scenes, const TuneOptions& o,
                                   int first, int last,
                                   const std::function<void(const TrialResult&)>& progress) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("tune: " + why);
  if (first < 0 || last < first || last >= o.budget)
    throw std::invalid_argument("tune: trials " + std::to_string(first) + "-" +
                                std::to_string(last) + " do not lie in 0-" +
                                std::to_string(o.budget - 1));
  std::vector<TrialResult> trials;
  // each trial on the training seeds, the combined method
  for (int t = first; t <= last; ++t) {
    TrialResult trial{t, TrialParams(o.base.pipeline, o.search_seed, t), {}, false, 0};
    const EvalOptions e =
        StageOptions(o, trial.params, o.train_seed, o.train_seeds, {TunedMethod()});
    const Report train = RunEvaluation(scenes, e).report;
    trial.train = CombinedMetrics(train);
    trial.feasible = trial.train.missed_warnings == 0;
    trial.noisy_scenes = NoisyScenes(train, o.max_false_fraction);
    if (progress) progress(trial);
    trials.push_back(trial);
  }
  return trials;
}

TuneResult ChooseAndHoldOut(const std::vector<scenes::Scene>& scenes, const TuneOptions& o,
                            std::vector<TrialResult> trials) {
  // every trial of the budget, once, in order
  if (trials.size() != static_cast<std::size_t>(o.budget))
    throw std::invalid_argument("tune: " + std::to_string(trials.size()) +
                                " trials for a budget of " + std::to_string(o.budget));
  for (std::size_t t = 0; t < trials.size(); ++t)
    if (trials[t].trial != static_cast<int>(t))
      throw std::invalid_argument("tune: trial " + std::to_string(t) + " is missing");
  TuneResult result;
  result.trials = std::move(trials);
  // the best trial, ties to the earlier one
  for (std::size_t t = 1; t < result.trials.size(); ++t)
    if (Better(result.trials[t], result.trials[result.best])) result.best = static_cast<int>(t);
  // the chosen and the base set on the held-out seeds, every method
  const std::vector<core::Method> methods = o.base.methods;
  result.test_best = RunEvaluation(scenes, StageOptions(o, result.trials[result.best].params,
                                                        o.test_seed, o.test_seeds, methods))
                         .report;
  result.test_base = RunEvaluation(scenes, StageOptions(o, result.trials[0].params, o.test_seed,
                                                        o.test_seeds, methods))
                         .report;
  return result;
}

TuneResult RunTune(const std::vector<scenes::Scene>& scenes, const TuneOptions& o,
                   const std::function<void(const TrialResult&)>& progress) {
  return ChooseAndHoldOut(scenes, o, RunTrials(scenes, o, 0, o.budget - 1, progress));
}

nlohmann::ordered_json TrialJson(const TrialResult& t) {
  return {{"trial", t.trial},
          {"params", ToJson(t.params)},
          {"train", MetricsJson(t.train)},
          {"feasible", t.feasible},
          {"noisy_scenes", t.noisy_scenes}};
}

// A trial's noisy scenes at most: the scenes of a search (the library holds some twenty).
constexpr std::int64_t kMaxTrialScenes = 100'000;

TrialResult TrialFromJson(const input::OrderedJsonIn& in, const core::PipelineParams& base,
                          std::uint64_t search_seed) {
  TrialResult t;
  t.trial = static_cast<int>(in.At("trial").Integer(0, 100000));
  // the draw again: a trial of another search or another build of vwc is refused
  t.params = TrialParams(base, search_seed, t.trial);
  if (nlohmann::json(in.At("params").value) != ToJson(t.params))
    in.At("params").Fail("not the parameters of trial " + std::to_string(t.trial) +
                         " of this search (another search seed, base set or build of vwc)");
  // the figures the choice and the search JSON use
  const input::OrderedJsonIn train = in.At("train");
  const input::OrderedJsonIn iou = train.At("floor_iou");
  // an IoU is a ratio in [0, 1]; the warnings are counts of frames
  if (!iou.value.is_null()) {
    t.train.floor_iou = iou.Number(1);
    if (*t.train.floor_iou < 0)
      iou.Fail("must be between 0 and 1, got " + input::ShortNumber(*t.train.floor_iou));
  }
  t.train.missed_warnings = train.At("missed_warnings").Count();
  t.train.false_warnings = train.At("false_warnings").Count();
  t.feasible = t.train.missed_warnings == 0;
  t.noisy_scenes = static_cast<int>(in.At("noisy_scenes").Integer(0, kMaxTrialScenes));
  return t;
}

nlohmann::ordered_json TuneJson(const TuneResult& result, const TuneOptions& o) {
  nlohmann::ordered_json trials = nlohmann::ordered_json::array();
  for (const TrialResult& t : result.trials) trials.push_back(TrialJson(t));
  nlohmann::ordered_json scene_names = nlohmann::ordered_json::array();
  for (const SceneReport& s : result.test_best.scenes) scene_names.push_back(s.scene);
  return {
      {"objective",
       "zero missed warnings; then the fewest scenes whose false-vibration frames exceed "
       "max_false_fraction; then the combined method's pooled floor IoU over the training "
       "scenes and seeds"},
      {"max_false_fraction", o.max_false_fraction},
      {"scenes", scene_names},
      {"train_seeds", {o.train_seed, o.train_seed + o.train_seeds - 1}},
      {"test_seeds", {o.test_seed, o.test_seed + o.test_seeds - 1}},
      {"frames_limit", o.base.frames},
      {"budget", o.budget},
      {"search_seed", o.search_seed},
      {"best_trial", result.trials[result.best].trial},
      {"trials", trials},
      {"test", {{"best", HeldOutJson(result.test_best)}, {"base", HeldOutJson(result.test_base)}}}};
}

}  // namespace vwc::eval
