// `vwc tune`: the pipeline's open parameters searched on training seeds of the library, the
// chosen set's figures on held-out seeds, written as a params file `vwc eval --params` reads and
// the search as JSON beside it (eval/tune.h). `--trials A-B --out DIR` runs a part of the search
// and `vwc tune merge DIR...` the choice over the parts, the same files as one run (issue 15).
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "core/input/input_checks.h"
#include "core/input/input_limits.h"
#include "core/input/json_file.h"
#include "eval/params_file.h"
#include "eval/tune.h"
#include "sim/cli/cli.h"
#include "sim/io/atomic_output.h"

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
  std::string base_params;       // --params: the base set (trial 0)
  std::string base_params_text;  // its text (read once: a part records it)
  std::string trials;            // --trials A-B: a part of the search; empty: all of it
  std::string out = "tuned.yaml";
};

// A part's file inside its folder (`vwc tune --trials A-B --out DIR`).
constexpr const char* kPartFile = "trials.json";
constexpr int kMaxBudget = 100000;

// The most seeds, or trials, one range may hold.
constexpr std::uint64_t kMaxRangeCount = 1000;

// "a-b" (or "a") -> (first, count): whole numbers, never wrapped (input::ParseRange).
std::pair<std::uint64_t, int> ParseSeedRange(const std::string& option, const std::string& text) {
  const input::WholeRange r = input::ParseRange(text, option, kMaxRangeCount);
  return {r.first, static_cast<int>(r.count)};
}

// The same check as a validator of the option, before anything runs.
CLI::Validator RangeValue() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        try {
          input::ParseRange(text, "range", kMaxRangeCount);
          return "";
        } catch (const input::InputError& e) {
          const std::string what = e.what();
          return what.substr(what.find(": ") + 2);
        }
      },
      "A-B");
}

// A seed range of a part's record, checked where it stands in the file.
std::string RangeText(const input::OrderedJsonIn& j) {
  const std::string text = j.String();
  try {
    input::ParseRange(text, "range", kMaxRangeCount);
  } catch (const input::InputError& e) {
    const std::string what = e.what();
    j.Fail(what.substr(what.find(": ") + 2));
  }
  return text;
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

// The search's options from the command line (a part of a split search records them).
eval::TuneOptions OptionsOf(const TuneCliOptions& c) {
  eval::TuneOptions o;
  std::tie(o.train_seed, o.train_seeds) = ParseSeedRange("--train-seeds", c.train_seeds);
  std::tie(o.test_seed, o.test_seeds) = ParseSeedRange("--test-seeds", c.test_seeds);
  o.budget = c.budget, o.search_seed = c.search_seed;
  o.base.frames = c.frames, o.base.jobs = c.jobs;
  if (!c.base_params_text.empty())
    o.base.pipeline = eval::ParsePipelineParams(c.base_params_text, c.base_params);
  std::string why;
  if (!o.IsValid(&why)) throw std::runtime_error("vwc tune: " + why);
  return o;
}

// One line per trial on stderr.
void PrintTrial(const eval::TrialResult& t, int budget) {
  std::fprintf(stderr,
               "tune: trial %3d of %d: combined floor IoU %s, missed %lld, false %lld, %d "
               "scene(s) over the false-vibration limit%s\n",
               t.trial, budget, eval::FigureText(t.train.floor_iou).c_str(),
               static_cast<long long>(t.train.missed_warnings),
               static_cast<long long>(t.train.false_warnings), t.noisy_scenes,
               t.feasible ? "" : " (infeasible)");
}

// The chosen set's file and its search record beside it (tuned.yaml, tuned.search.json), both
// checked and opened before any work: an unusable --out (a folder, a device, "") fails at once,
// with nothing written beside it.
struct ChoiceFiles {
  explicit ChoiceFiles(const std::string& out);
  ~ChoiceFiles();
  ChoiceFiles(const ChoiceFiles&) = delete;
  ChoiceFiles& operator=(const ChoiceFiles&) = delete;
  fs::path yaml_path, record_path;
  std::vector<fs::path> created_dirs;  // the folders made for them, deepest first
  std::unique_ptr<StagedFile> record, yaml;
  bool committed = false;
};

ChoiceFiles::ChoiceFiles(const std::string& out) : yaml_path(out), record_path(out) {
  if (out.empty()) throw input::InputError("--out: must name a file");
  record_path.replace_extension(".search.json");
  // both names usable, then the folder (made now, removed again if nothing is written)
  CheckReplaceableFile(yaml_path);
  CheckReplaceableFile(record_path);
  std::error_code ec;
  for (fs::path d = yaml_path.parent_path(); !d.empty() && !fs::exists(fs::symlink_status(d, ec));
       d = d.parent_path())
    created_dirs.push_back(d);
  if (yaml_path.has_parent_path()) fs::create_directories(yaml_path.parent_path(), ec);
  // both temporaries open
  record = std::make_unique<StagedFile>(record_path);
  yaml = std::make_unique<StagedFile>(yaml_path);
}

ChoiceFiles::~ChoiceFiles() {
  if (committed) return;
  // nothing left behind: the temporaries, then the folders made for them (if still empty)
  record.reset(), yaml.reset();
  std::error_code ec;
  for (const fs::path& d : created_dirs) fs::remove(d, ec);
}

// The chosen set, and the search beside it. The set's header names its record's hash, and the
// record is renamed into place first: a kill between the two renames leaves the earlier set with
// a record whose hash it does not name (detectable), never a set naming a record that is not
// there as written.
void WriteChoice(const eval::TuneResult& result, const eval::TuneOptions& o, ChoiceFiles& files) {
  const std::string json = eval::TuneJson(result, o).dump(1) + "\n";
  const std::string record_line =
      eval::SearchRecordLine(files.record_path.filename().string(), json);
  const std::string yaml =
      eval::PipelineParamsYaml(result.trials[result.best].params, Header(result, o) + record_line);
  files.record->Write(json);
  files.yaml->Write(yaml);
  files.record->Commit();
  files.yaml->Commit();
  files.committed = true;
  std::printf("vwc tune: trial %d chosen -> %s (search: %s)\n", result.trials[result.best].trial,
              input::Shown(files.yaml_path.string()).c_str(),
              input::Shown(files.record_path.string()).c_str());
  PrintHeldOut(result);
}

// What a part of a split search records of its command line: every option that changes a
// trial's figures or the held-out run (not --jobs: the figures do not depend on it).
nlohmann::ordered_json SearchJson(const TuneCliOptions& c) {
  // the seed ranges as "a-b" (given as "a" or "a-b")
  const auto range = [](const std::string& option, const std::string& text) {
    const auto [first, count] = ParseSeedRange(option, text);
    return std::to_string(first) + "-" + std::to_string(first + count - 1);
  };
  return {{"scenes", c.scenes},
          {"train_seeds", range("--train-seeds", c.train_seeds)},
          {"test_seeds", range("--test-seeds", c.test_seeds)},
          {"budget", c.budget},
          {"search_seed", c.search_seed},
          {"frames", c.frames},
          {"params_file", c.base_params},
          {"params_text", c.base_params_text}};
}

// The command line back from a part's record (the same checks as the options').
TuneCliOptions SearchOf(const input::OrderedJsonIn& in) {
  TuneCliOptions c;
  const input::OrderedJsonIn scenes = in.At("scenes");
  for (std::size_t i = 0; i < scenes.Size(); ++i) c.scenes.push_back(scenes.At(i).String());
  c.train_seeds = RangeText(in.At("train_seeds"));
  c.test_seeds = RangeText(in.At("test_seeds"));
  c.budget = static_cast<int>(in.At("budget").Integer(1, kMaxBudget));
  c.search_seed = in.At("search_seed").Unsigned();
  c.frames = static_cast<int>(in.At("frames").Integer(0, kMaxCount));
  c.base_params = in.At("params_file").String();
  c.base_params_text = in.At("params_text").String();
  return c;
}

int Run(const TuneCliOptions& c) {
  const eval::TuneOptions o = OptionsOf(c);
  ChoiceFiles files(c.out);  // before the work, not after it
  const std::vector<scenes::Scene> scenes = eval::LoadScenes(c.scenes);
  // the search, one line per trial
  const eval::TuneResult result =
      eval::RunTune(scenes, o, [&](const eval::TrialResult& t) { PrintTrial(t, o.budget); });
  WriteChoice(result, o, files);
  return 0;
}

// `vwc tune --trials A-B --out DIR`: a part of the search, DIR/trials.json (a folder of vwc's,
// replaced whole: a rerun of a failed array task is safe).
int RunPart(const TuneCliOptions& c) {
  const eval::TuneOptions o = OptionsOf(c);
  const auto [first, count] = ParseSeedRange("--trials", c.trials);
  // the last trial within the budget, compared before anything is narrowed to an int
  if (first + count - 1 >= static_cast<std::uint64_t>(o.budget))
    throw input::InputError("--trials: " + input::Printable(c.trials) +
                            " goes past the budget's last trial " + std::to_string(o.budget - 1));
  const int last = static_cast<int>(first) + count - 1;
  CheckReplaceableDir(c.out);  // before the work, not after it
  const std::vector<scenes::Scene> scenes = eval::LoadScenes(c.scenes);
  const std::vector<eval::TrialResult> trials =
      eval::RunTrials(scenes, o, static_cast<int>(first), last,
                      [&](const eval::TrialResult& t) { PrintTrial(t, o.budget); });
  nlohmann::ordered_json part = {{"search", SearchJson(c)},
                                 {"trials", nlohmann::ordered_json::array()}};
  for (const eval::TrialResult& t : trials) part["trials"].push_back(eval::TrialJson(t));
  StagedDir staged(c.out);
  WriteFile(staged.Path() / kPartFile, part.dump(1) + "\n");
  staged.Commit();
  std::printf("vwc tune: trials %d-%d of %d -> %s\n", static_cast<int>(first), last, o.budget,
              input::Shown((fs::path(c.out) / kPartFile).string()).c_str());
  return 0;
}

// The parts of a split search: its options, and its trials by number with the file of each.
struct Parts {
  TuneCliOptions search;
  std::map<int, std::pair<eval::TrialResult, std::string>> trials;
};

// The search's options of a part's record: a search the options would refuse (the test seeds
// overlapping the training ones, ...) is reported at the record's "search" field.
eval::TuneOptions PartOptions(const TuneCliOptions& c, const input::OrderedJsonIn& search) {
  try {
    return OptionsOf(c);
  } catch (const input::InputError&) {
    throw;  // the base set's own file and field
  } catch (const std::exception& e) {
    const std::string what = e.what();  // "vwc tune: what is wrong"
    search.Fail(what.rfind("vwc tune: ", 0) == 0 ? what.substr(10) : what);
  }
}

// Reads every part; all must be of one search, and no trial may come twice.
Parts ReadParts(const std::vector<std::string>& dirs) {
  Parts parts;
  nlohmann::ordered_json first_search;
  std::string first_file;
  for (const std::string& dir : dirs) {
    const fs::path file = fs::path(dir) / kPartFile;
    const input::JsonDocument part = input::ReadJsonDocument(file);
    const input::OrderedJsonIn in = part.In();
    // every part of one search
    if (first_file.empty()) {
      parts.search = SearchOf(in.At("search"));
      first_search = in.At("search").value, first_file = file.string();
    } else if (in.At("search").value != first_search) {
      in.At("search").Fail("another search than " + first_file + "'s");
    }
    // its trials, each the draw of its number and not seen before
    const eval::TuneOptions o = PartOptions(parts.search, in.At("search"));
    const input::OrderedJsonIn list = in.At("trials");
    for (std::size_t i = 0; i < list.Size(); ++i) {
      eval::TrialResult t = eval::TrialFromJson(list.At(i), o.base.pipeline, o.search_seed);
      if (t.trial >= o.budget)
        list.At(i).Fail("trial " + std::to_string(t.trial) + " is past the budget");
      const auto [it, added] = parts.trials.try_emplace(t.trial, std::move(t), file.string());
      if (!added)
        list.At(i).Fail("trial " + std::to_string(it->first) + " again (also in " +
                        it->second.second + ")");
    }
  }
  return parts;
}

// `vwc tune merge DIR... --out FILE`: the parts of one search, every trial once, chosen and
// held out as `vwc tune` does: the same params file and search JSON, byte for byte.
int RunMerge(const std::vector<std::string>& dirs, const std::string& out, int jobs) {
  ChoiceFiles files(out);  // before the work, not after it
  Parts parts = ReadParts(dirs);
  parts.search.jobs = jobs;
  const eval::TuneOptions o = OptionsOf(parts.search);
  // every trial of the budget, in order
  std::vector<eval::TrialResult> all;
  for (int t = 0; t < o.budget; ++t) {
    const auto it = parts.trials.find(t);
    if (it == parts.trials.end())
      throw std::runtime_error("tune merge: trial " + std::to_string(t) + " of " +
                               std::to_string(o.budget) + " is in none of the parts");
    all.push_back(it->second.first);
  }
  // the choice and the held-out run
  const std::vector<scenes::Scene> scenes = eval::LoadScenes(parts.search.scenes);
  WriteChoice(eval::ChooseAndHoldOut(scenes, o, std::move(all)), o, files);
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
  cmd->add_option("--train-seeds", o->train_seeds, "Training seeds a-b (default 1-3)")
      ->check(RangeValue());
  cmd->add_option("--test-seeds", o->test_seeds, "Held-out seeds a-b (default 4-6)")
      ->check(RangeValue());
  cmd->add_option("--budget", o->budget, "Trials, the base set included (default 24)")
      ->check(CLI::Range(1, kMaxBudget));
  cmd->add_option("--search-seed", o->search_seed, "Seed of the parameter draws")
      ->check(SeedValue());
  cmd->add_option("--frames", o->frames, "Only the first N frames of each scene")
      ->check(CountUpTo(kMaxCount));
  cmd->add_option("--jobs", o->jobs, "Threads (default: one per core)")->check(CountUpTo(kMaxJobs));
  cmd->add_option("--params", o->base_params, "The base set (trial 0) from a params file");
  cmd->add_option("--trials", o->trials,
                  "Only trials A-B (0-based, at most 1000) of the budget, a part of the search "
                  "for an array task: --out is then a folder, DIR/trials.json, for `vwc tune "
                  "merge`")
      ->check(RangeValue());
  cmd->add_option("--out", o->out,
                  "The chosen set (default tuned.yaml; the search beside it), or with --trials "
                  "the part's folder (replaced whole on success)");
  // the parts of a split search, merged
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto merge_out = std::make_shared<std::string>("tuned.yaml");
  auto merge_jobs = std::make_shared<int>(0);
  CLI::App* merge = cmd->add_subcommand(
      "merge",
      "Merge the parts of a split search (vwc tune --trials A-B --out DIR): the choice, the "
      "held-out run and the files `vwc tune` writes, identical to the single run's");
  merge->add_option("parts", *dirs, "The parts' folders, every trial of the budget once")
      ->required()
      ->check(CLI::ExistingDirectory);
  merge->add_option("--out", *merge_out,
                    "The chosen set (default tuned.yaml; the search beside it)");
  merge->add_option("--jobs", *merge_jobs, "Threads of the held-out run (default: one per core)")
      ->check(CountUpTo(kMaxJobs));
  return {cmd, [o, merge, dirs, merge_out, merge_jobs] {
            if (merge->parsed()) return RunMerge(*dirs, *merge_out, *merge_jobs);
            // the base set's file, read once (a part records its text)
            if (!o->base_params.empty())
              o->base_params_text =
                  input::ReadBoundedFile(o->base_params, input::kMaxTextFileBytes);
            return o->trials.empty() ? Run(*o) : RunPart(*o);
          }};
}

}  // namespace vwc::sim
