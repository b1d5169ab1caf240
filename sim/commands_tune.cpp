// `vwc tune`: the pipeline's open parameters searched on training seeds of the library, the
// chosen set's figures on held-out seeds, written as a params file `vwc eval --params` reads and
// the search as JSON beside it (eval/tune.h).
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "eval/params_file.h"
#include "eval/tune.h"
#include "sim/atomic_output.h"
#include "sim/cli.h"

namespace vwc::sim {

namespace fs = std::filesystem;

namespace {

struct TuneCliOptions {
  std::vector<std::string> scenes;  // none: the whole library
  std::string train_seeds = "1-3", test_seeds = "4-6";
  int budget = 24;
  std::uint64_t search_seed = 1;
  int frames = 0;
  int jobs = 0;
  std::string base_params;  // --params: the base set (trial 0)
  std::string out = "tuned.yaml";
};

// "a-b" (or "a") -> (first, count).
std::pair<std::uint64_t, int> ParseSeedRange(const std::string& option, const std::string& text) {
  unsigned long long a = 0, b = 0;
  char dash = 0;
  std::stringstream ss(text);
  if (!(ss >> a)) throw std::runtime_error(option + ": expected a-b, got '" + text + "'");
  b = a;
  if (!ss.eof() && (!(ss >> dash >> b) || dash != '-' || !ss.eof()))
    throw std::runtime_error(option + ": expected a-b, got '" + text + "'");
  if (b < a || b - a >= 1000)
    throw std::runtime_error(option + ": expected a-b with a <= b < a + 1000, got '" + text + "'");
  return {a, static_cast<int>(b - a + 1)};
}

void PrintHeldOut(const eval::TuneResult& r) {
  std::printf("held-out seeds: pooled floor IoU, missed / false warnings (base -> tuned)\n");
  const std::vector<eval::Counts> best = eval::SummaryCounts(r.test_best);
  const std::vector<eval::Counts> base = eval::SummaryCounts(r.test_base);
  for (std::size_t m = 0; m < r.test_best.methods.size(); ++m) {
    const eval::Metrics a = eval::MetricsOf(base[m]), b = eval::MetricsOf(best[m]);
    std::printf("  %-11s %s -> %s   %lld/%lld -> %lld/%lld\n",
                std::string(core::MethodName(r.test_best.methods[m])).c_str(),
                eval::FigureText(a.floor_iou).c_str(), eval::FigureText(b.floor_iou).c_str(),
                static_cast<long long>(a.missed_warnings), static_cast<long long>(a.false_warnings),
                static_cast<long long>(b.missed_warnings),
                static_cast<long long>(b.false_warnings));
  }
}

std::string Header(const eval::TuneResult& r, const eval::TuneOptions& o) {
  const eval::TrialResult& best = r.trials[r.best];
  std::ostringstream h;
  h << "# vwc tune: trial " << best.trial << " of " << o.budget << " (search seed " << o.search_seed
    << "), training seeds " << o.train_seed << "-" << o.train_seed + o.train_seeds - 1
    << ": combined pooled floor IoU " << eval::FigureText(best.train.floor_iou) << ", "
    << best.train.missed_warnings << " missed warnings, " << best.noisy_scenes
    << " scene(s) over the false-vibration limit\n# objective: zero missed warnings, then the "
       "fewest such scenes, then the combined method's pooled floor IoU; the search is in the "
       ".search.json beside this file\n";
  return h.str();
}

int Run(const TuneCliOptions& c) {
  eval::TuneOptions o;
  std::tie(o.train_seed, o.train_seeds) = ParseSeedRange("--train-seeds", c.train_seeds);
  std::tie(o.test_seed, o.test_seeds) = ParseSeedRange("--test-seeds", c.test_seeds);
  o.budget = c.budget, o.search_seed = c.search_seed;
  o.base.frames = c.frames, o.base.jobs = c.jobs;
  if (!c.base_params.empty()) o.base.pipeline = eval::LoadPipelineParams(c.base_params);
  std::string why;
  if (!o.IsValid(&why)) throw std::runtime_error("vwc tune: " + why);
  const std::vector<scenes::Scene> scenes = eval::LoadScenes(c.scenes);
  // the search, one line per trial
  const eval::TuneResult result = eval::RunTune(scenes, o, [&](const eval::TrialResult& t) {
    std::fprintf(stderr,
                 "tune: trial %3d of %d: combined floor IoU %s, missed %lld, false %lld, %d "
                 "scene(s) over the false-vibration limit%s\n",
                 t.trial, o.budget, eval::FigureText(t.train.floor_iou).c_str(),
                 static_cast<long long>(t.train.missed_warnings),
                 static_cast<long long>(t.train.false_warnings), t.noisy_scenes,
                 t.feasible ? "" : " (infeasible)");
  });
  // the chosen set, and the search beside it; both or neither
  const fs::path out = c.out;
  fs::path record = out;
  record.replace_extension(".search.json");
  const std::string yaml =
      eval::PipelineParamsYaml(result.trials[result.best].params, Header(result, o));
  const std::string json = eval::TuneJson(result, o).dump(1) + "\n";
  if (out.has_parent_path()) fs::create_directories(out.parent_path());
  WriteFileAtomic(record, json);
  WriteFileAtomic(out, yaml);
  std::printf("vwc tune: trial %d chosen -> %s (search: %s)\n", result.trials[result.best].trial,
              out.c_str(), record.c_str());
  PrintHeldOut(result);
  return 0;
}

}  // namespace

Command AddTuneCommand(CLI::App& app) {
  auto o = std::make_shared<TuneCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "tune",
      "Search the pipeline parameters the thesis leaves open on training seeds, report the "
      "chosen set on held-out seeds, write it for `vwc eval --params`");
  cmd->add_option("--scenes", o->scenes, "Library scenes or scene files (default: the library)");
  cmd->add_option("--train-seeds", o->train_seeds, "Training seeds a-b (default 1-3)");
  cmd->add_option("--test-seeds", o->test_seeds, "Held-out seeds a-b (default 4-6)");
  cmd->add_option("--budget", o->budget, "Trials, the base set included (default 24)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--search-seed", o->search_seed, "Seed of the parameter draws")
      ->check(SeedValue());
  cmd->add_option("--frames", o->frames, "Only the first N frames of each scene")
      ->check(CountUpTo(kMaxCount));
  cmd->add_option("--jobs", o->jobs, "Threads (default: one per core)")->check(CountUpTo(kMaxJobs));
  cmd->add_option("--params", o->base_params, "The base set (trial 0) from a params file");
  cmd->add_option("--out", o->out, "The chosen set (default tuned.yaml; the search beside it)");
  return {cmd, [o] { return Run(*o); }};
}

}  // namespace vwc::sim
