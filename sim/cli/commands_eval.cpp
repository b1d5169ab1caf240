// `vwc eval`, `vwc report merge`, `vwc report compare` and `vwc calibrate`: the evaluation
// workbench (issue 4) on the command line. The work is in eval/; this file parses options, draws
// the worst frames with sim/io/overlay.h, and writes the report folder whole or not at all.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/input/input_checks.h"
#include "core/input/input_limits.h"
#include "core/input/json_file.h"
#include "eval/baseline.h"
#include "eval/bench.h"
#include "eval/calibration.h"
#include "eval/html_report.h"
#include "eval/params_file.h"
#include "eval/real_recordings.h"
#include "eval/report.h"
#include "eval/runner.h"
#include "eval/sensor_ablation.h"
#include "eval/sensor_validation.h"
#include "eval/thesis.h"
#include "renderer/sensor_profile.h"
#include "scenes/scene_file.h"
#include "sim/cli/cli.h"
#include "sim/io/atomic_output.h"
#include "sim/io/frame_source.h"
#include "sim/io/overlay.h"
#include "sim/process/prefault.h"

namespace vwc::sim {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using Clock = std::chrono::steady_clock;

// simulated frames per case of the report's sensor validation (vwc validate-sensor pools 4)
constexpr int kValidationFrames = 2;

struct EvalCliOptions {
  std::vector<std::string> scenes;
  std::string methods;  // "m1,m2"; empty: all four
  int frames = 0;
  std::uint64_t seed = 1;
  int seeds = 1;
  int jobs = 0;
  std::string shard = "0/1";
  std::string report_dir = "report";
  std::string baseline, write_baseline;
  std::string window;  // thesis | geometric; empty: thesis with the profile's k, d
  std::string noise = "on";
  std::string sensor;  // --sensor: overrides every scene's profile
  bool ablate_sensor = false;
  std::string timing = "phab2pro";
  bool thesis = false;
  std::string params_file;            // --params: the open pipeline parameters (eval/params_file.h)
  std::vector<std::string> settings;  // --set NAME=VALUE: open parameters, after --params
  bool real = false;                  // --real given
  std::string real_manifest;          // its value; empty: eval/real/recordings.json
};

// A baseline file, read and checked before any work (a bad one must not cost a whole run).
eval::Baseline LoadBaseline(const fs::path& file) {
  const input::JsonDocument document = input::ReadJsonDocument(file);
  return eval::BaselineFromJson(nlohmann::json(document.value), file, document.text);
}

std::vector<core::Method> ParseMethods(const std::string& text) {
  if (text.empty()) return eval::EvalOptions{}.methods;
  std::vector<core::Method> methods;
  std::stringstream ss(text);
  std::string name;
  while (std::getline(ss, name, ',')) {
    const auto m = core::MethodFromName(name);
    if (!m)
      throw std::runtime_error("--methods: unknown method '" + name + "' (" + MethodList() + ")");
    methods.push_back(*m);
  }
  return methods;
}

// "i/N" -> (i, N).
std::pair<int, int> ParseShard(const std::string& text) {
  int i = -1, n = 0;
  char slash = 0;
  std::stringstream ss(text);
  if (!(ss >> i >> slash >> n) || slash != '/' || !ss.eof() || n < 1 || i < 0 || i >= n)
    throw std::runtime_error("--shard: expected i/N with 0 <= i < N, got '" + text + "'");
  return {i, n};
}

eval::EvalOptions OptionsOf(const EvalCliOptions& o) {
  eval::EvalOptions e;
  e.methods = ParseMethods(o.methods);
  e.frames = o.frames, e.seed = o.seed, e.seeds = o.seeds, e.jobs = o.jobs;
  // seed .. seed + seeds - 1 must not wrap past 2^64 - 1 to seed 0
  if (const std::string why = input::SeedSpanProblem(o.seed, o.seeds); !why.empty())
    throw input::InputError("--seeds: " + why);
  std::tie(e.shard_index, e.shard_count) = ParseShard(o.shard);
  // the sensitivity report compares whole sweeps: not a shard of one
  if (o.ablate_sensor && e.shard_count > 1)
    throw std::runtime_error("--ablate-sensor: runs the whole sweep; not with --shard");
  e.noise = o.noise == "on";
  e.sensor = o.sensor;
  if (!o.params_file.empty()) e.pipeline = eval::LoadPipelineParams(o.params_file, e.pipeline);
  e.pipeline = eval::ApplyParamSettings(o.settings, e.pipeline);
  if (o.window == "geometric") e.pipeline.ground.line.mode = core::WindowMode::kGeometric;
  e.timing = TimingOption(o.timing);
  std::string why;
  if (!e.IsValid(&why)) throw std::runtime_error(why);
  return e;
}

// The report folder: report.json, report.csv, report.html and the pictures, whole or not at all.
void WriteReportDir(const fs::path& dir, const eval::Report& report,
                    const std::vector<eval::Picture>& pictures) {
  StagedDir staged(dir);
  fs::create_directories(staged.Path() / "pictures");
  for (const eval::Picture& p : pictures) WriteFileAtomic(staged.Path() / p.path, p.png);
  WriteFileAtomic(staged.Path() / "report.json", eval::ToJson(report).dump(1) + "\n");
  WriteFileAtomic(staged.Path() / "report.csv", eval::ReportCsv(report));
  if (!report.real.empty())
    WriteFileAtomic(staged.Path() / "real.csv", eval::RealCsv(report.real, report.methods));
  WriteFileAtomic(staged.Path() / "report.html", eval::ReportHtml(report));
  staged.Commit();
}

void PrintSummary(const eval::Report& r, const fs::path& dir) {
  const std::vector<eval::Counts> pooled = eval::SummaryCounts(r);
  std::printf("vwc eval: %zu scene(s), %.1f s, peak RSS %.0f MB, %d job(s) -> %s\n",
              r.scenes.size(), r.run.wall_s, r.run.peak_rss_mb, r.run.jobs,
              input::Shown(dir.string()).c_str());
  std::printf("%-11s %9s %9s %9s %9s %9s %8s %7s %7s %8s\n", "method", "floor_iou", "precision",
              "recall", "obst_rec", "obst_2m", "cph_err", "missed", "false", "ms/frame");
  auto num = [](const std::optional<double>& x) { return x ? *x : std::nan(""); };
  for (std::size_t m = 0; m < r.methods.size(); ++m) {
    const eval::Metrics x = eval::MetricsOf(pooled[m]);
    std::printf("%-11s %9.4f %9.4f %9.4f %9.4f %9.4f %8.3f %7lld %7lld %8.2f\n",
                std::string(core::MethodName(r.methods[m])).c_str(), num(x.floor_iou),
                num(x.floor_precision), num(x.floor_recall), num(x.obstacle_recall),
                num(x.obstacle_recall_2m), num(x.cph_error_m),
                static_cast<long long>(x.missed_warnings), static_cast<long long>(x.false_warnings),
                x.ms_per_frame);
  }
  // the warning timing on the virtual clock: the approaches' latency first (issue 24), then that
  // of every episode (0 where the vibrator was on already)
  std::printf("timing %-9s %9s %9s %9s %6s %6s %9s %10s %9s %8s %8s\n", r.timing_profile.c_str(),
              "appr_p50", "appr_p95", "appr_max", "appr", "early", "all_p50_s", "d_min_m",
              "episodes", "missed", "dropped");
  for (std::size_t m = 0; m < r.methods.size(); ++m) {
    const eval::Metrics x = eval::MetricsOf(pooled[m]);
    const eval::TimingCounts& t = pooled[m].timing;
    std::printf("%-16s %9.3f %9.3f %9.3f %6lld %6lld %9.3f %10.3f %9lld %8lld %8lld\n",
                std::string(core::MethodName(r.methods[m])).c_str(), num(x.timing.approach_p50_s),
                num(x.timing.approach_p95_s), num(x.timing.approach_max_s),
                static_cast<long long>(t.approaches), static_cast<long long>(t.early_warnings),
                num(x.timing.latency_p50_s), num(x.timing.distance_min_m),
                static_cast<long long>(t.episodes), static_cast<long long>(t.missed_warnings),
                static_cast<long long>(t.frames_dropped));
  }
  // the truth audit (issue 24): why the missed and false warnings happened
  std::printf("%-16s %9s %9s %9s %9s %9s\n", "warning causes", "m_unseen", "m_bound", "m_farther",
              "f_phantom", "f_nearer");
  for (std::size_t m = 0; m < r.methods.size(); ++m) {
    const eval::WarningCauses& w = pooled[m].warning_causes;
    std::printf("%-16s %9lld %9lld %9lld %9lld %9lld\n",
                std::string(core::MethodName(r.methods[m])).c_str(),
                static_cast<long long>(w.missed_unseen), static_cast<long long>(w.missed_boundary),
                static_cast<long long>(w.missed_farther), static_cast<long long>(w.false_phantom),
                static_cast<long long>(w.false_nearer));
  }
  // drop-offs and stairs (issue 14)
  std::printf("%-11s %9s %9s %9s %9s %9s %9s\n", "hazards", "recall", "false", "warned", "goal",
              "first_med", "first_min");
  for (std::size_t m = 0; m < r.methods.size(); ++m) {
    const eval::HazardCounts& h = pooled[m].hazard;
    const eval::HazardFigures f = eval::FiguresOf(h);
    const std::string warned =
        std::to_string(h.approaches_warned) + "/" + std::to_string(h.approaches);
    const std::string goal = std::to_string(h.goal_met) + "/" + std::to_string(h.goal_approaches);
    std::printf("%-11s %9.3f %9.4f %9s %9s %9.2f %9.2f\n",
                std::string(core::MethodName(r.methods[m])).c_str(), num(f.recall),
                num(f.false_rate), warned.c_str(), goal.c_str(), num(f.first_warning_median_m),
                num(f.first_warning_min_m));
  }
}

// The real recordings: floor IoU per recording and method, the peer last.
void PrintReal(const eval::Report& r) {
  if (r.real.empty()) return;
  std::printf("real recordings (floor IoU against the manifest's plane, 7 cm band):\n%-14s",
              "recording");
  for (core::Method m : r.methods) std::printf(" %11s", std::string(core::MethodName(m)).c_str());
  std::printf(" %11s\n", "peer*");
  auto iou = [](const eval::RealScore& s) {
    const std::optional<double> x = eval::MetricsOf(s.counts).floor_iou;
    return x ? *x : std::nan("");
  };
  for (const eval::RealResult& x : r.real) {
    std::printf("%-14s", input::Shown(x.recording).c_str());
    for (const eval::RealScore& s : x.methods) std::printf(" %11.4f", iou(s));
    std::printf(" %11.4f\n", iou(x.peer));
  }
  std::printf("* %s\n", eval::kPeerLabel);
}

// Every method and the peer on every recording of the manifest (its frames read here: PCDs need
// sim's PCL module), the error views among the report's pictures.
void RunReal(const eval::RealManifest& manifest, eval::EvalOutput& out) {
  const auto error_png =
      [](const core::OrganizedCloud& image, const std::vector<core::PointLabel>& labels,
         const std::vector<bool>& truth) { return ErrorOverlayPng(image, labels, truth); };
  for (const eval::RealRecording& recording : manifest.recordings) {
    const core::SensorFrame frame = RecordingFrame(recording);
    eval::RealScored scored = eval::ScoreRecording(recording, frame, out.report.methods, error_png);
    out.report.real.push_back(std::move(scored.result));
    for (eval::RealPicture& p : scored.pictures)
      out.pictures.push_back({std::move(p.path), std::move(p.png)});
    std::fprintf(stderr, "eval: real %s done\n", input::Shown(recording.name).c_str());
  }
}

void PrintThesis(const eval::Report& r) {
  std::printf("\n§5.1 claims (pooled floor IoU combined / vdisparity / ransac):\n");
  for (const eval::Claim& c : eval::ThesisClaims(r))
    std::printf("  %-15s %-46s %-14s %s\n", input::Shown(c.scene).c_str(), c.claim.c_str(),
                eval::VerdictText(c.verdict), c.measured.c_str());
  std::printf("\nTables 5.1/5.2 (median ms per frame, combined; phone in the last column):\n");
  std::printf("  %-26s", "stage");
  for (const eval::SceneReport& s : r.scenes)
    std::printf(" %14.14s", input::Shown(s.scene).c_str());
  std::printf(" %12s\n", "phone");
  const nlohmann::ordered_json stages = eval::ToJson(r)["run"]["stages"];
  for (const eval::PhoneFigure& f : eval::PhoneFigures()) {
    std::printf("  %-26s", f.label);
    for (const eval::SceneReport& s : r.scenes)
      std::printf(" %14.3f", stages[s.scene]["ms"][f.row].get<double>());
    std::printf(" %12s\n", f.phone);
  }
}

// The run against the baseline: regressions fail (exit 3); the speed ratios measured in this run
// against the committed ones are notes (eval/bench.h).
int CheckBaseline(const eval::Report& report, const eval::Baseline& baseline,
                  const std::optional<eval::SpeedRatios>& speed) {
  const eval::BaselineComparison c = eval::CompareToBaseline(report, baseline);
  // line by line, the scene and recording names it quotes escaped
  std::istringstream lines(c.FullReport());
  for (std::string line; std::getline(lines, line);)
    std::fprintf(stderr, "%s\n", input::Printable(line, 4096).c_str());
  if (speed && baseline.speed)
    for (const std::string& line : eval::CompareSpeed(*speed, *baseline.speed))
      std::fprintf(stderr, "  %s\n", line.c_str());
  return c.ExitStatus();
}

// The baseline is not written into the report folder: that is replaced whole.
void CheckOutsideReport(const fs::path& baseline, const fs::path& report_dir) {
  std::error_code ec;
  const fs::path folder = fs::weakly_canonical(fs::absolute(baseline, ec).parent_path(), ec);
  const fs::path report = fs::weakly_canonical(fs::absolute(report_dir, ec), ec);
  // every part of the report folder's path is a part of the baseline's folder
  if (std::mismatch(report.begin(), report.end(), folder.begin(), folder.end()).first ==
      report.end())
    throw input::InputError("--write-baseline: " + input::Printable(baseline.string(), 256) +
                            " is inside the --report folder, which is replaced whole");
}

int RunEval(const EvalCliOptions& o) {
  // one huge-page heap (sim/process/prefault.h): 20 200 -> 5 000 page faults on 3 scenes x 40
  // frames
  UseHugePageHeap();
  const auto start = Clock::now();
  eval::EvalOptions options = OptionsOf(o);
  CheckReplaceableDir(o.report_dir);  // before the work, not after it
  // the baseline to write, opened before the work (a folder or a device is refused at once)
  std::unique_ptr<StagedFile> new_baseline;
  if (!o.write_baseline.empty()) {
    CheckOutsideReport(o.write_baseline, o.report_dir);
    new_baseline = std::make_unique<StagedFile>(o.write_baseline);
  }
  std::optional<eval::Baseline> baseline;
  if (!o.baseline.empty()) baseline = LoadBaseline(o.baseline);
  // a baseline of another sweep would fail only after the whole run
  if (baseline) eval::CheckSweep(*baseline, options.frames, options.seed, options.seeds);
  // the scenes: as named, the §5.1 scenes for --thesis, else the whole library
  std::vector<std::string> names = o.scenes;
  if (names.empty() && o.thesis) names = eval::ThesisScenes();
  const std::vector<scenes::Scene> scenes = eval::LoadScenes(names);
  // the real recordings' manifest, checked before the sweep (shard 0 runs them)
  std::optional<eval::RealManifest> manifest;
  if (o.real && options.shard_index == 0)
    manifest = eval::ReadRealManifest(o.real_manifest.empty() ? eval::DefaultRealManifest()
                                                              : fs::path(o.real_manifest));
  eval::PictureHooks hooks;
  hooks.overlay_png = [](const core::GroundDetectionResult& r) { return OverlayPng(r); };
  hooks.vdisparity_png = [](const core::GroundDetectionResult& r) { return VDisparityPng(r); };
  eval::EvalOutput out = eval::RunEvaluation(scenes, options, hooks);
  // the scenes' sensors against the real frames: 2 frames per case, about 1 s per profile
  out.report.sensor_validation =
      eval::ValidateSensorsOf(scenes, o.sensor, o.seed, kValidationFrames);
  if (manifest) RunReal(*manifest, out);
  // the sensitivity report: the sweep again with each sensor effect off in turn
  if (o.ablate_sensor) {
    std::fprintf(stderr, "eval: --ablate-sensor: the sweep once per effect of the sensor\n");
    out.report.sensor_ablation =
        eval::ToJson(eval::AblateSensor(scenes, options, out.report), out.report.methods);
  }
  // the whole run's time and memory go into the report
  out.report.run.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  out.report.run.peak_rss_mb = eval::PeakRssMb();
  // the speed ratios, for a baseline to write or one that has them (same scene and frames)
  std::optional<eval::SpeedRatios> speed;
  if (new_baseline || (baseline && baseline->speed))
    speed =
        MeasureSpeed(baseline && baseline->speed ? baseline->speed->options : eval::SpeedOptions{});
  // the baseline's bytes first, then the report and the baseline put in place
  if (new_baseline) {
    eval::Baseline written = eval::BaselineOf(out.report);
    written.speed = speed;
    new_baseline->Write(eval::ToJson(written).dump(2) + "\n");
  }
  WriteReportDir(o.report_dir, out.report, out.pictures);
  PrintSummary(out.report, o.report_dir);
  PrintReal(out.report);
  if (o.thesis) PrintThesis(out.report);
  if (new_baseline) {
    new_baseline->Commit();
    std::fprintf(stderr, "eval: baseline written to %s\n", input::Shown(o.write_baseline).c_str());
  }
  return baseline ? CheckBaseline(out.report, *baseline, speed) : 0;
}

// --- report merge ------------------------------------------------------------------------------

// What merge writes, merge reads back: the sums of the shards (counts, times) within the limits
// report.json's reader applies (a count within 2^53, a number within 1e300), checked before any
// output. Throws InputError naming the inputs and the field.
void CheckMergedReadable(const eval::Report& merged, const std::vector<std::string>& inputs) {
  std::string sources;
  for (const std::string& input : inputs) sources += (sources.empty() ? "" : " + ") + input;
  try {
    eval::ReportFromJson(eval::ToJson(merged), sources);
  } catch (const input::InputError& e) {
    throw input::InputError("report merge: " + std::string(e.what()) +
                            " (in the sum of the inputs: more than a report may hold)");
  }
}

// A picture a report names (a relative path, eval::ReadReport checked it) inside the report's
// folder, or nothing when the folder has none; no part of the path may be a symbolic link (one
// could point anywhere). Throws InputError naming the report.
std::optional<fs::path> PictureSource(const std::string& report, const std::string& path) {
  fs::path at = fs::path(report).parent_path();
  for (const fs::path& part : fs::path(path)) {
    at /= part;
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(at, ec);
    if (!fs::exists(st)) return std::nullopt;
    if (fs::is_symlink(st))
      throw input::InputError(input::FieldMessage(report, "worst_frame",
                                                  "the picture " + path + " is a symbolic link (" +
                                                      at.string() +
                                                      "), not a file inside the report's folder"));
  }
  return at;
}

int RunMerge(const std::vector<std::string>& inputs, const std::string& report_dir) {
  CheckReplaceableDir(report_dir);
  std::vector<eval::Report> shards;
  // every field typed and checked: a bad one is "FILE:LINE:COL: field: what is wrong"
  for (const std::string& input : inputs) shards.push_back(eval::ReadReport(input));
  const eval::Report merged = eval::MergeReports(shards);
  CheckMergedReadable(merged, inputs);
  // the worst frames' pictures, from the folder of the shard that drew them
  std::vector<eval::Picture> pictures;
  for (const eval::SceneReport& s : merged.scenes)
    for (const eval::MethodResult& m : s.methods) {
      if (!m.worst) continue;
      for (const std::string& path : {m.worst->overlay_png, m.worst->vdisparity_png}) {
        if (path.empty()) continue;
        for (const std::string& input : inputs) {
          const std::optional<fs::path> source = PictureSource(input, path);
          if (!source) continue;
          pictures.push_back({path, input::ReadBoundedFile(*source, input::kMaxImageFileBytes)});
          break;
        }
      }
    }
  WriteReportDir(report_dir, merged, pictures);
  PrintSummary(merged, report_dir);
  return 0;
}

// --- report compare ------------------------------------------------------------------------------

// Whether two reports are identical apart from their recorded times (eval::WithoutTiming): exit
// 0, or 1 naming the first field that differs (a sharded run against the unsharded one).
// A report.json as a value to compare: checked as `report merge` reads it (anything else, `[]`
// or an arbitrary object, is refused), without its timing, its objects' keys in sorted order (a
// report re-saved by a tool that sorts keys is the same report).
nlohmann::json ComparableReport(const std::string& file) {
  const input::JsonDocument document = input::ReadJsonDocument(file);
  eval::ReportFromJson(document.In());
  return nlohmann::json(eval::WithoutTiming(document.value));
}

// Whether two reports are identical apart from their recorded times (eval::WithoutTiming): exit
// 0, or 1 naming the first field that differs (a sharded run against the unsharded one).
int RunCompare(const std::string& a, const std::string& b) {
  const nlohmann::json x = ComparableReport(a);
  const nlohmann::json y = ComparableReport(b);
  // sorted keys on both sides: equal exactly when the diff is empty
  const nlohmann::json patch = nlohmann::json::diff(x, y);
  if (patch.empty()) {
    std::printf("vwc report compare: %s and %s are identical apart from the recorded times\n",
                input::Shown(a).c_str(), input::Shown(b).c_str());
    return 0;
  }
  std::fprintf(stderr, "vwc report compare: %s and %s differ (%zu field(s)), first at %s\n",
               input::Shown(a).c_str(), input::Shown(b).c_str(), patch.size(),
               input::Shown(patch[0]["path"].get<std::string>()).c_str());
  return 1;
}

// --- calibrate ---------------------------------------------------------------------------------

struct CalibrateCliOptions {
  std::string scene = "tilt_sweep";
  bool json = false;
  bool samples = false;
  std::string noise = "on";
  std::uint64_t seed = 1;
  int frames = 0;
  std::string profile_file;  // empty: print the fit only (issue 24: no command writes its data)
};

int RunCalibrate(const CalibrateCliOptions& o) {
  // only a sensor profile the user names is rewritten: any other file (a binary, a device) is
  // refused first; the built-in profiles are never written
  const bool write = !o.profile_file.empty();
  if (write) renderer::LoadSensorProfile(o.profile_file);
  eval::CalibrationOptions options;
  options.seed = o.seed, options.noise = o.noise == "on", options.frames = o.frames;
  const eval::CalibrationResult r = eval::Calibrate(scenes::LoadScene(o.scene), options);
  if (r.fit.samples < 2) throw std::runtime_error(o.scene + ": too few frames with a floor line");
  if (o.json)
    std::cout << r.ToJson(o.samples).dump() << std::endl;
  else
    std::printf("vwc calibrate %s: %s\n", input::Shown(o.scene).c_str(), r.BriefReport().c_str());
  // where the profile takes them
  if (write) {
    const std::string text = eval::WithHoughCalibration(
        input::ReadBoundedFile(o.profile_file, input::kMaxTextFileBytes), r.fit.k, r.fit.d_deg);
    WriteFileAtomic(o.profile_file, text);
    std::fprintf(stderr, "calibrate: hough_k, hough_d_deg written to %s\n",
                 input::Shown(o.profile_file).c_str());
  }
  return 0;
}

}  // namespace

Command AddEvalCommand(CLI::App& app) {
  auto o = std::make_shared<EvalCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "eval", "Score every method on every scene against the ground truth; write report/");
  cmd->add_option("scenes", o->scenes,
                  "Library scenes or scene files (default: the whole library)");
  cmd->add_option("--methods", o->methods,
                  "Comma-separated, of " + MethodList() + " (`vwc methods`; default all)");
  cmd->add_option("--frames", o->frames, "Only the first N frames of each scene")
      ->check(CountUpTo(kMaxCount));
  cmd->add_option("--seed", o->seed, "Seed of the sensor noise (the first seed)")
      ->check(SeedValue());
  cmd->add_option("--seeds", o->seeds, "Number of seeds: seed, seed+1, ...")
      ->check(CountUpTo(kMaxCount));
  cmd->add_option("--jobs", o->jobs, "Threads (default: one per core)")->check(CountUpTo(kMaxJobs));
  cmd->add_option("--shard", o->shard,
                  "Run the deterministic slice i/N (0 <= i < N) of the (scene, seed) list");
  cmd->add_option("--report", o->report_dir, "Report folder (replaced whole on success)");
  cmd->add_option("--baseline", o->baseline, "Compare with a baseline; exit 3 on a regression");
  cmd->add_option("--write-baseline", o->write_baseline, "Write this run's figures as a baseline");
  cmd->add_option("--params", o->params_file,
                  "The pipeline's open parameters from a file (what `vwc tune` writes)");
  cmd->add_option("--set", o->settings,
                  "NAME=VALUE: an open parameter (vwc params), after --params; repeatable");
  cmd->add_option("--window", o->window, "Hough window: thesis (Eq. 3.1, default) or geometric")
      ->check(CLI::IsMember({"thesis", "geometric"}));
  cmd->add_option("--noise", o->noise, "Sensor noise on or off")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--sensor", o->sensor,
                  "Sensor profile (phab2pro, realistic or a profile file) for every scene, "
                  "instead of each scene's own");
  cmd->add_option("--timing", o->timing,
                  "The device's stage times for the warning timing (virtual clock): phab2pro "
                  "(Tables 5.1/5.2, default), desktop (measured with vwc bench) or zero (no "
                  "latency, the lockstep run). Adds warning latency, distance at warning, frames "
                  "dropped and timed missed warnings; the floor IoU figures do not change")
      ->check(CLI::IsMember(core::TimingProfileNames()));
  cmd->add_flag("--ablate-sensor", o->ablate_sensor,
                "The sensitivity report: the sweep again with each sensor effect off in turn; the "
                "change in pooled floor IoU and warnings per method (report.json "
                "\"sensor_ablation\", report.html)");
  cmd->add_flag("--thesis", o->thesis,
                "The thesis side by side: §5.1 claims and Tables 5.1/5.2 (default scenes: §5.1's)");
  CLI::Option* real =
      cmd->add_option("--real", o->real_manifest,
                      "Also score every method, and a gravity-RANSAC peer that is not a device "
                      "method, on the real recordings of a manifest (default "
                      "eval/real/recordings.json; eval/real/README.md): report.json \"real\", "
                      "real.csv, report.html, the baselines. Without a value put it last or "
                      "before another option, or write --real=FILE")
          ->expected(0, 1);
  return {cmd, [o, real] {
            o->real = real->count() > 0;
            return RunEval(*o);
          }};
}

Command AddReportCommand(CLI::App& app) {
  auto inputs = std::make_shared<std::vector<std::string>>();
  auto report_dir = std::make_shared<std::string>("report");
  CLI::App* cmd = app.add_subcommand("report", "Work with evaluation reports");
  cmd->require_subcommand(1);
  CLI::App* merge = cmd->add_subcommand(
      "merge",
      "Merge the report.json of shards (vwc eval --shard i/N) into the whole sweep's report");
  merge->add_option("reports", *inputs, "report.json of every shard")
      ->required()
      ->check(CLI::ExistingFile);
  merge->add_option("--report", *report_dir, "Report folder (replaced whole on success)");
  auto pair = std::make_shared<std::vector<std::string>>();
  CLI::App* compare = cmd->add_subcommand(
      "compare",
      "Exit 0 when two report.json are identical apart from the recorded times, else 1 naming "
      "the first field that differs");
  compare->add_option("reports", *pair, "Two report.json")
      ->required()
      ->expected(2)
      ->check(CLI::ExistingFile);
  return {cmd, [inputs, report_dir, compare, pair] {
            if (compare->parsed()) return RunCompare((*pair)[0], (*pair)[1]);
            return RunMerge(*inputs, *report_dir);
          }};
}

Command AddCalibrateCommand(CLI::App& app) {
  auto o = std::make_shared<CalibrateCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate", "Fit Eq. 3.1 (Hough angle = k * tilt + d) over the tilt sweep (§3.1)");
  cmd->add_option("--scene", o->scene, "The empty-room tilt sweep (library scene or file)");
  cmd->add_flag("--json", o->json, "Print {\"k\", \"d\", \"r2\", \"thesis\"}");
  cmd->add_flag("--samples", o->samples,
                "With --json: the (tilt, angle) sample of every frame too");
  cmd->add_option("--noise", o->noise, "Sensor noise on (like the phone) or off")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--seed", o->seed, "Seed of the sensor noise")->check(SeedValue());
  cmd->add_option("--frames", o->frames, "Only the first N frames")->check(CountUpTo(kMaxCount));
  cmd->add_option("--profile-file", o->profile_file,
                  "A sensor profile YAML of yours that takes the fitted hough_k, hough_d_deg "
                  "(e.g. a copy of renderer/profiles/phab2pro.yaml); without it the fit is only "
                  "printed");
  return {cmd, [o] { return RunCalibrate(*o); }};
}

}  // namespace vwc::sim
