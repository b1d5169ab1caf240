// The evaluation report as a value: what `vwc eval` measured, scene by scene and method by method,
// pooled as counts (so shards merge exactly), and its JSON and CSV forms.
//
// report.json: {"protocol", "params", "seed", "seeds", "frames_limit", "methods", "scene_order",
//   "scenes": [{"scene", "frames", "seeds", "methods": {"combined": {<Metrics>, "counts",
//   "timing", "worst_frame"}, ...}, "floor_iou_series"}], "summary": {"combined": {<Metrics>,
//   "counts", "timing"}}, "thesis": {"claims"}, "sensor_validation": [{"sensor", "cases": [...]}],
//   "real": [{"recording", "methods": {"combined": {"floor_iou", ...}}, "peer"}], "run": {timing}}.
//   Timing lives in "run" and in the "ms_per_frame" and "pipeline_ms" fields only (WithoutTiming
//   drops them); everything else is identical for a seed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/ground_detection.h"
#include "core/input/json_file.h"
#include "eval/bench.h"
#include "eval/metrics.h"
#include "eval/real_recordings.h"

namespace vwc::eval {

// The frame of a scene and method with the lowest floor IoU, for the pictures of the report.
struct WorstFrame {
  std::uint64_t seed = 0;
  int frame = 0;
  double floor_iou = 0;
  double heading_deg = 0;
  std::vector<double> cph_m;   // per sector, the pipeline's nearest distance (+inf: empty)
  std::vector<double> true_m;  // per sector, the true nearest distance (+inf: empty)
  std::string overlay_png;     // paths relative to report.json, empty when not drawn
  std::string vdisparity_png;
};
// Whether a is the worse frame: lower IoU, then lower seed, then earlier frame.
bool WorseThan(const WorstFrame& a, const WorstFrame& b);

struct MethodResult {
  core::Method method;
  Counts counts;
  std::optional<WorstFrame> worst;
};

// Per frame floor IoU of one seed's run of a scene, one series per method (Report::methods).
struct SeedSeries {
  std::uint64_t seed = 0;
  std::vector<std::vector<std::optional<double>>> floor_iou;
};

struct SceneReport {
  std::string scene;
  std::vector<std::uint64_t> seeds;   // the seeds pooled here, ascending
  std::vector<MethodResult> methods;  // in Report::methods order
  std::vector<SeedSeries> series;     // ascending seed
  StageMedians stages;  // timing: Tables 5.1/5.2 rows of the combined method (first seed here)
  std::int64_t Frames() const { return methods.empty() ? 0 : methods.front().counts.frames; }
};

// How the run went (timing, not compared between runs).
struct RunInfo {
  double wall_s = 0;
  double peak_rss_mb = 0;
  int jobs = 1;
  std::string shard = "0/1";
  std::string sources;  // the reports a merge read, "" for a run
};

struct Report {
  ProtocolParams protocol;
  nlohmann::json params;   // the full parameter set (pipeline, tactile, sensor, ...)
  std::uint64_t seed = 1;  // the first seed
  int seeds = 1;           // seeds seed .. seed + seeds - 1
  int frames_limit = 0;    // --frames (0: whole scenes)
  std::vector<core::Method> methods;
  std::vector<std::string> scene_order;  // every scene of the sweep, in report order
  std::vector<SceneReport> scenes;       // the ones this report holds, in scene_order
  // the simulated sensor against real frames, one eval::ValidationJson per sensor profile of the
  // scenes, by profile name (eval/sensor_validation.h; vwc eval fills it, empty otherwise)
  nlohmann::json sensor_validation = nlohmann::json::array();
  // the sensitivity report of `--ablate-sensor` (eval/sensor_ablation.h); null when not run
  nlohmann::json sensor_ablation;
  // the real recordings of `--real` (eval/real_recordings.h), in manifest order; empty when not run
  std::vector<RealResult> real;
  std::string timing_profile;  // the virtual clock's profile (params.timing.name)
  RunInfo run;
};

// Pooled over every scene of the report, per method (Report::methods order).
std::vector<Counts> SummaryCounts(const Report& report);

// The protocol as words and numbers, as it is written into every report.
nlohmann::ordered_json ProtocolJson(const ProtocolParams& protocol);

// The Tables 5.1/5.2 rows of a bench measurement: {"frames", "points", "cph_points", "ms": {...}}.
nlohmann::json ToJson(const StageMedians& medians);

// Keys in the order above (report.json is read by people too).
nlohmann::ordered_json ToJson(const Report& report);
// Reads a report written by ToJson, every field typed and checked (core/input/json_file.h). Throws
// input::InputError "FILE:LINE:COL: field: what is wrong"; for a report made in memory (no
// text) "FILE: field: what is wrong", FILE the name given.
Report ReportFromJson(const input::JsonAt<nlohmann::ordered_json>& json);
Report ReportFromJson(const nlohmann::ordered_json& json,
                      const std::filesystem::path& file = "report.json");
// Reads and checks a report.json. Throws input::InputError as above.
Report ReadReport(const std::filesystem::path& file);
// The report without its timing fields ("run", "ms_per_frame", "pipeline_ms", "ms").
nlohmann::ordered_json WithoutTiming(nlohmann::ordered_json json);

// Pools reports of shards of one sweep into the report of the whole sweep. Throws
// std::runtime_error when they are not shards of one sweep (protocol, params, seeds, scenes
// differ) or a scene and seed is missing or repeated.
Report MergeReports(const std::vector<Report>& shards);

// One row per scene and method: the metrics and the counts they come from.
std::string ReportCsv(const Report& report);

// A text as one CSV cell (RFC 4180): as it is, or in double quotes (a quote doubled) when it holds
// a comma, a quote, a line break or a leading or trailing space. Every cell of a name is one.
std::string CsvCell(std::string_view text);

}  // namespace vwc::eval
