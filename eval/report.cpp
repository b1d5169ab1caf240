// The report's JSON form, both ways (eval/report.h).
#include "eval/report.h"

#include <cmath>
#include <stdexcept>

#include "eval/thesis.h"

namespace vwc::eval {

using json = nlohmann::ordered_json;

namespace {

json Opt(const std::optional<double>& x) { return x ? json(*x) : json(); }

// +inf (an empty sector) is written as null.
json Distances(const std::vector<double>& d) {
  json out = json::array();
  for (double x : d) out.push_back(std::isfinite(x) ? json(x) : json());
  return out;
}

std::vector<double> DistancesFrom(const json& j) {
  std::vector<double> out;
  for (const json& x : j) out.push_back(x.is_null() ? INFINITY : x.get<double>());
  return out;
}

// A required field, with a message naming it when it is missing.
const json& Field(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key))
    throw std::runtime_error(std::string("report: missing field \"") + key + "\"");
  return j.at(key);
}

core::Method MethodOf(const std::string& name) {
  const auto m = core::MethodFromName(name);
  if (!m) throw std::runtime_error("report: unknown method \"" + name + "\"");
  return *m;
}

std::string Key(core::Method m) { return std::string(core::MethodName(m)); }

// --- counts and metrics ----------------------------------------------------------------------

json ToJson(const ErrorHistogram& h) {
  json bins = json::array();  // sparse: [bin, count] where count > 0
  for (std::size_t b = 0; b < h.counts.size(); ++b)
    if (h.counts[b] > 0) bins.push_back({b, h.counts[b]});
  return bins;
}

ErrorHistogram HistogramFrom(const json& j) {
  ErrorHistogram h;
  for (const json& pair : j) {
    const auto bin = pair.at(0).get<std::size_t>();
    if (h.counts.size() <= bin) h.counts.resize(bin + 1, 0);
    h.counts[bin] = pair.at(1).get<std::int64_t>();
  }
  return h;
}

json ToJson(const Counts& c) {
  return {{"frames", c.frames},
          {"valid_points", c.valid_points},
          {"excluded_points", c.excluded_points},
          {"floor_tp", c.floor_tp},
          {"floor_fp", c.floor_fp},
          {"floor_fn", c.floor_fn},
          {"floor_tn", c.floor_tn},
          {"obstacles_near", c.obstacles_near},
          {"obstacles_near_detected", c.obstacles_near_detected},
          {"steps", c.steps},
          {"steps_detected", c.steps_detected},
          {"cph_error_histogram", ToJson(c.cph_error)},
          {"missed_warnings", c.missed_warnings},
          {"false_warnings", c.false_warnings},
          {"warning_frames_gt", c.warning_frames_gt},
          {"warning_frames_on", c.warning_frames_on},
          {"pipeline_ms", c.pipeline_ms}};
}

Counts CountsFrom(const json& j) {
  Counts c;
  auto get = [&j](const char* key) { return Field(j, key).get<std::int64_t>(); };
  c.frames = get("frames");
  c.valid_points = get("valid_points");
  c.excluded_points = get("excluded_points");
  c.floor_tp = get("floor_tp"), c.floor_fp = get("floor_fp");
  c.floor_fn = get("floor_fn"), c.floor_tn = get("floor_tn");
  c.obstacles_near = get("obstacles_near");
  c.obstacles_near_detected = get("obstacles_near_detected");
  c.steps = get("steps"), c.steps_detected = get("steps_detected");
  c.cph_error = HistogramFrom(Field(j, "cph_error_histogram"));
  c.missed_warnings = get("missed_warnings"), c.false_warnings = get("false_warnings");
  c.warning_frames_gt = get("warning_frames_gt"), c.warning_frames_on = get("warning_frames_on");
  c.pipeline_ms = Field(j, "pipeline_ms").get<double>();
  return c;
}

// The warning timing: the figures, then the samples they come from.
json TimingJson(const TimingCounts& c, const std::string& profile) {
  const TimingFigures f = FiguresOf(c);
  return {{"profile", profile},
          {"warning_latency_s",
           {{"p50", Opt(f.latency_p50_s)},
            {"p95", Opt(f.latency_p95_s)},
            {"max", Opt(f.latency_max_s)}}},
          {"distance_at_warning_m", {{"min", Opt(f.distance_min_m)}, {"p5", Opt(f.distance_p5_m)}}},
          {"frames_dropped", c.frames_dropped},
          {"missed_warnings", c.missed_warnings},
          {"episodes", c.episodes},
          {"missed_episodes", c.missed_episodes},
          {"samples",
           {{"latency_s", c.latency_s}, {"distance_at_warning_m", c.distance_at_warning_m}}}};
}

TimingCounts TimingFrom(const json& j) {
  TimingCounts c;
  c.frames_dropped = Field(j, "frames_dropped").get<std::int64_t>();
  c.missed_warnings = Field(j, "missed_warnings").get<std::int64_t>();
  c.episodes = Field(j, "episodes").get<std::int64_t>();
  c.missed_episodes = Field(j, "missed_episodes").get<std::int64_t>();
  const json& samples = Field(j, "samples");
  c.latency_s = Field(samples, "latency_s").get<std::vector<double>>();
  c.distance_at_warning_m = Field(samples, "distance_at_warning_m").get<std::vector<double>>();
  return c;
}

// Drop-offs and stairs: the figures, then the counts and samples they come from.
json HazardJson(const HazardCounts& c) {
  const HazardFigures f = FiguresOf(c);
  return {{"recall", Opt(f.recall)},
          {"false_rate", Opt(f.false_rate)},
          {"goal_fraction", Opt(f.goal_fraction)},
          {"first_warning_m", {{"median", Opt(f.first_warning_median_m)}, {"min", Opt(f.first_warning_min_m)}}},
          {"distance_error_m", Opt(f.distance_error_m)},
          {"frames_gt", c.frames_gt},
          {"frames_detected", c.frames_detected},
          {"frames_clear", c.frames_clear},
          {"false_frames", c.false_frames},
          {"approaches", c.approaches},
          {"approaches_warned", c.approaches_warned},
          {"goal_approaches", c.goal_approaches},
          {"goal_met", c.goal_met},
          {"samples",
           {{"first_warning_m", c.first_warning_m}, {"distance_error_m", c.distance_error_m}}}};
}

HazardCounts HazardFrom(const json& j) {
  HazardCounts c;
  auto get = [&j](const char* key) { return Field(j, key).get<std::int64_t>(); };
  c.frames_gt = get("frames_gt"), c.frames_detected = get("frames_detected");
  c.frames_clear = get("frames_clear"), c.false_frames = get("false_frames");
  c.approaches = get("approaches"), c.approaches_warned = get("approaches_warned");
  c.goal_approaches = get("goal_approaches"), c.goal_met = get("goal_met");
  const json& samples = Field(j, "samples");
  c.first_warning_m = Field(samples, "first_warning_m").get<std::vector<double>>();
  c.distance_error_m = Field(samples, "distance_error_m").get<std::vector<double>>();
  return c;
}

// The metric keys first, then the counts they come from, then the warning timing and
// the hazards.
json MetricsJson(const Counts& c, const std::string& profile) {
  const Metrics m = MetricsOf(c);
  return {{"floor_iou", Opt(m.floor_iou)},
          {"floor_precision", Opt(m.floor_precision)},
          {"floor_recall", Opt(m.floor_recall)},
          {"floor_f1", Opt(m.floor_f1)},
          {"obstacle_recall", Opt(m.obstacle_recall)},
          {"obstacle_recall_2m", Opt(m.obstacle_recall_2m)},
          {"cph_error_m", Opt(m.cph_error_m)},
          {"missed_warnings", m.missed_warnings},
          {"false_warnings", m.false_warnings},
          {"warning_frames_gt", m.warning_frames_gt},
          {"ms_per_frame", m.ms_per_frame},
          {"steps_obstacle_fraction", Opt(m.steps_obstacle_fraction)},
          {"counts", ToJson(c)},
          {"timing", TimingJson(c.timing, profile)},
          {"hazard", HazardJson(c.hazard)}};
}

// --- worst frames, series, stages ------------------------------------------------------------

json ToJson(const WorstFrame& w) {
  return {{"seed", w.seed},
          {"frame", w.frame},
          {"floor_iou", w.floor_iou},
          {"heading_deg", w.heading_deg},
          {"cph_m", Distances(w.cph_m)},
          {"true_m", Distances(w.true_m)},
          {"overlay_png", w.overlay_png},
          {"vdisparity_png", w.vdisparity_png}};
}

WorstFrame WorstFrom(const json& j) {
  WorstFrame w;
  w.seed = Field(j, "seed").get<std::uint64_t>();
  w.frame = Field(j, "frame").get<int>();
  w.floor_iou = Field(j, "floor_iou").get<double>();
  w.heading_deg = Field(j, "heading_deg").get<double>();
  w.cph_m = DistancesFrom(Field(j, "cph_m"));
  w.true_m = DistancesFrom(Field(j, "true_m"));
  w.overlay_png = Field(j, "overlay_png").get<std::string>();
  w.vdisparity_png = Field(j, "vdisparity_png").get<std::string>();
  return w;
}

json SeriesJson(const SceneReport& s, const std::vector<core::Method>& methods) {
  json out = json::array();
  for (const SeedSeries& series : s.series) {
    json j = {{"seed", series.seed}};
    for (std::size_t m = 0; m < methods.size() && m < series.floor_iou.size(); ++m) {
      json values = json::array();
      for (const std::optional<double>& x : series.floor_iou[m]) values.push_back(Opt(x));
      j[Key(methods[m])] = values;
    }
    out.push_back(j);
  }
  return out;
}

std::vector<SeedSeries> SeriesFrom(const json& j, const std::vector<core::Method>& methods) {
  std::vector<SeedSeries> out;
  for (const json& s : j) {
    SeedSeries series;
    series.seed = Field(s, "seed").get<std::uint64_t>();
    for (core::Method m : methods) {
      std::vector<std::optional<double>> values;
      for (const json& x : Field(s, Key(m).c_str()))
        values.push_back(x.is_null() ? std::nullopt : std::optional<double>(x.get<double>()));
      series.floor_iou.push_back(std::move(values));
    }
    out.push_back(std::move(series));
  }
  return out;
}

StageMedians StagesFrom(const json& j) {
  StageMedians m;
  m.frames = Field(j, "frames").get<int>();
  m.points = Field(j, "points").get<double>();
  m.cph_points = Field(j, "cph_points").get<double>();
  const json& ms = Field(j, "ms");
  m.vdisparity_ms = Field(ms, "vdisparity").get<double>();
  m.hough_ms = Field(ms, "hough").get<double>();
  m.filter_ms = Field(ms, "filter").get<double>();
  m.vdisparity_complete_ms = Field(ms, "vdisparity_complete").get<double>();
  m.ransac_ms = Field(ms, "ransac").get<double>();
  m.ransac_transformations_ms = Field(ms, "ransac_transformations").get<double>();
  m.cph_ms = Field(ms, "cph").get<double>();
  m.complete_ms = Field(ms, "complete").get<double>();
  m.hazard_ms = Field(ms, "hazard").get<double>();
  return m;
}

// --- scenes and the whole ----------------------------------------------------------------------

json SceneJson(const SceneReport& s, const std::vector<core::Method>& methods,
               const std::string& profile) {
  json by_method = json::object();
  for (const MethodResult& m : s.methods) {
    json j = MetricsJson(m.counts, profile);
    j["worst_frame"] = m.worst ? ToJson(*m.worst) : json();
    by_method[Key(m.method)] = j;
  }
  return {{"scene", s.scene},
          {"frames", s.Frames()},
          {"seeds", s.seeds},
          {"methods", by_method},
          {"floor_iou_series", SeriesJson(s, methods)}};
}

SceneReport SceneFrom(const json& j, const std::vector<core::Method>& methods) {
  SceneReport s;
  s.scene = Field(j, "scene").get<std::string>();
  s.seeds = Field(j, "seeds").get<std::vector<std::uint64_t>>();
  const json& by_method = Field(j, "methods");
  for (core::Method m : methods) {
    const json& mj = Field(by_method, Key(m).c_str());
    MethodResult r;
    r.method = m;
    r.counts = CountsFrom(Field(mj, "counts"));
    r.counts.timing = TimingFrom(Field(mj, "timing"));
    r.counts.hazard = HazardFrom(Field(mj, "hazard"));
    if (!Field(mj, "worst_frame").is_null()) r.worst = WorstFrom(mj.at("worst_frame"));
    s.methods.push_back(std::move(r));
  }
  s.series = SeriesFrom(Field(j, "floor_iou_series"), methods);
  return s;
}

json RunJson(const Report& r) {
  json stages = json::object();
  for (const SceneReport& s : r.scenes) stages[s.scene] = ToJson(s.stages);
  return {{"wall_s", r.run.wall_s}, {"peak_rss_mb", r.run.peak_rss_mb}, {"jobs", r.run.jobs},
          {"shard", r.run.shard},   {"sources", r.run.sources},         {"stages", stages}};
}

ProtocolParams ProtocolFrom(const json& j) {
  ProtocolParams p;
  p.near_radius_m = Field(j, "near_radius_m").get<double>();
  p.tactile.distance_m = Field(j, "warning_distance_m").get<double>();
  p.tactile.sector_half_width_deg = Field(j, "sector_half_width_deg").get<double>();
  p.warning_margin_m = Field(j, "warning_margin_m").get<double>();
  p.hazard.goal_drop_m = Field(j, "hazard_goal_drop_m").get<double>();
  p.hazard.goal_distance_m = Field(j, "hazard_goal_distance_m").get<double>();
  p.hazard.false_range_margin_m = Field(j, "hazard_false_range_margin_m").get<double>();
  p.hazard.false_sector_margin_deg = Field(j, "hazard_false_sector_margin_deg").get<double>();
  return p;
}

}  // namespace

nlohmann::json ToJson(const StageMedians& m) {
  return {{"frames", m.frames},
          {"points", m.points},
          {"cph_points", m.cph_points},
          {"ms",
           {{"vdisparity", m.vdisparity_ms},
            {"hough", m.hough_ms},
            {"filter", m.filter_ms},
            {"vdisparity_complete", m.vdisparity_complete_ms},
            {"ransac", m.ransac_ms},
            {"ransac_transformations", m.ransac_transformations_ms},
            {"cph", m.cph_ms},
            {"complete", m.complete_ms},
            {"hazard", m.hazard_ms}}}};
}

bool WorseThan(const WorstFrame& a, const WorstFrame& b) {
  if (a.floor_iou != b.floor_iou) return a.floor_iou < b.floor_iou;
  if (a.seed != b.seed) return a.seed < b.seed;
  return a.frame < b.frame;
}

std::vector<Counts> SummaryCounts(const Report& report) {
  std::vector<Counts> out(report.methods.size());
  for (const SceneReport& s : report.scenes)
    for (std::size_t m = 0; m < out.size() && m < s.methods.size(); ++m)
      out[m].Add(s.methods[m].counts);
  return out;
}

json ProtocolJson(const ProtocolParams& p) {
  return {
      {"points",
       "Only valid returns are scored: the points of the frame's cloud with finite coordinates and "
       "z > 0 (a pixel without a return is not a point and counts for nothing)."},
      {"floor",
       "The true floor is the walkable floor the user stands on: surfaces of class floor or ramp "
       "(scenes::IsWalkable). Stair steps, up or down, and every other class are obstacles. Floor "
       "is the positive class of IoU, precision, recall and F1."},
      {"flying_pixels",
       "Flying (mixed) pixels, whose depth lies between two surfaces, and returns whose pixel hits "
       "no surface in the clean geometry are excluded from the floor and obstacle scores "
       "(counted as excluded_points). They stay in the pipeline's cloud, so they do reach its "
       "CPH and the warning figures."},
      {"obstacles",
       "obstacle_recall: true obstacle points not labelled floor. obstacle_recall_2m: the same "
       "for true obstacle points whose clean hit is within near_radius_m of the device on the "
       "ground (|(x, z)| in the translated OpenGL frame)."},
      {"cph_truth",
       "The true polar histogram: every pixel whose clean ray hits a non-walkable surface at depth "
       "<= the sensor's max range, at its clean depth, in the translated OpenGL frame of the "
       "frame's pose (core::RotationGlCamera), binned by beta = atan2(z, x) into the CPH's 5 deg "
       "sectors (§3.3.1); per sector the smallest ground distance (exact, not quantised)."},
      {"cph_error",
       "cph_error_m: the median absolute difference between the CPH's nearest distance (Eq. 3.5) "
       "and the true one, over the sectors occupied in both, pooled over frames; resolved to "
       "cph_error_resolution_m (a histogram, so that shards merge exactly)."},
      {"warnings",
       "The tactile rule of core::TactileTriggered (bin centre within sector_half_width_deg of "
       "the heading, ground distance <= warning_distance_m) is applied to the pipeline's "
       "centroids and to the true histogram. warning_frames_gt: frames where the truth asks for a "
       "warning; missed_warnings: of those, frames where the tactile module is off; "
       "false_warnings: frames where it is on while the truth is clear within warning_distance_m "
       "+ warning_margin_m in the front sector."},
      {"timing",
       "timing: the tactile warning as the device gives it, on a virtual clock with the stage "
       "times of params.timing (core/virtual_clock_runtime.h): frames every 0.2 s, the ground "
       "worker takes the newest frame when idle (frames_dropped: those it never took), the "
       "warning worker polls every poll_interval_s and warns after the CPH time with the newest "
       "pose (§4.3.5). An episode: a run of frames where the truth asks a warning; its onset is "
       "where the true front distance crosses warning_distance_m, linear between the first such "
       "frame and the one before (else the frame's time). warning_latency_s: onset to vibration "
       "on (0 if already on), per episode, nearest-rank p50/p95/max; missed_episodes: no "
       "vibration before the next episode's onset or the end. distance_at_warning_m: the true "
       "front distance at vibration on, linear between the frames around it, min and p5. "
       "missed_warnings: frames where the truth asks and the timed vibrator is off at the "
       "frame's capture time. The floor and CPH scores above use every frame, whatever the "
       "timing."},
      {"hazards",
       "Drop-offs and stairs (issue 14). The truth comes from the scene's geometry, not the "
       "frame: a height map of the surfaces one can stand on (floor, ramps, stair treads, below "
       "0.5 m), blocked where another solid cuts 0.5 m or 1.0 m; rays fan over the tactile sector "
       "from the device's place along its heading, and the floor ends where the next 2 cm cell "
       "lies more than 0.1 m lower or has no floor (a drop) or more than 0.1 m higher (a step "
       "up), within the detector's range. recall: frames with a true hazard the device reported "
       "one in (core::DetectHazard, any kind). false_rate: frames with a report while the truth "
       "has none within the range + hazard_false_range_margin_m and the sector + "
       "hazard_false_sector_margin_deg. An approach: a run of frames with a true hazard; "
       "first_warning_m: the true distance to the edge at the approach's first report. "
       "goal_fraction: of the approaches to drops of at least hazard_goal_drop_m that start "
       "beyond hazard_goal_distance_m, those first reported at hazard_goal_distance_m or more. "
       "distance_error_m: median |reported - true distance| where both have one."},
      {"pooling",
       "Per scene, counts are summed over every frame and seed and the ratios taken of the sums "
       "(not averaged over frames); the summary sums over every scene. ms_per_frame is the "
       "pipeline's time (ground detection + CPH), rendering excluded."},
      {"near_radius_m", p.near_radius_m},
      {"warning_distance_m", p.tactile.distance_m},
      {"sector_half_width_deg", p.tactile.sector_half_width_deg},
      {"warning_margin_m", p.warning_margin_m},
      {"cph_error_resolution_m", ErrorHistogram::kResolutionM},
      {"hazard_goal_drop_m", p.hazard.goal_drop_m},
      {"hazard_goal_distance_m", p.hazard.goal_distance_m},
      {"hazard_false_range_margin_m", p.hazard.false_range_margin_m},
      {"hazard_false_sector_margin_deg", p.hazard.false_sector_margin_deg},
  };
}

json ToJson(const Report& r) {
  json methods = json::array(), scenes = json::array(), summary = json::object();
  for (core::Method m : r.methods) methods.push_back(Key(m));
  for (const SceneReport& s : r.scenes) scenes.push_back(SceneJson(s, r.methods, r.timing_profile));
  const std::vector<Counts> pooled = SummaryCounts(r);
  for (std::size_t m = 0; m < r.methods.size(); ++m)
    summary[Key(r.methods[m])] = MetricsJson(pooled[m], r.timing_profile);
  json real = json::array();
  for (const RealResult& x : r.real) real.push_back(ToJson(x, r.methods));
  const ClaimRules rules;
  return {{"protocol", ProtocolJson(r.protocol)},
          {"params", json(r.params)},
          {"seed", r.seed},
          {"seeds", r.seeds},
          {"frames_limit", r.frames_limit},
          {"methods", methods},
          {"scene_order", r.scene_order},
          {"scenes", scenes},
          {"summary", summary},
          {"thesis", ToJson(ThesisClaims(r, rules), rules)},
          {"sensor_validation", json(r.sensor_validation)},
          {"sensor_ablation", json(r.sensor_ablation)},
          {"real", real},
          {"run", RunJson(r)}};
}

Report ReportFromJson(const json& j) {
  Report r;
  r.protocol = ProtocolFrom(Field(j, "protocol"));
  r.params = nlohmann::json(Field(j, "params"));
  r.timing_profile = Field(Field(Field(j, "params"), "timing"), "name").get<std::string>();
  r.seed = Field(j, "seed").get<std::uint64_t>();
  r.seeds = Field(j, "seeds").get<int>();
  r.frames_limit = Field(j, "frames_limit").get<int>();
  for (const json& m : Field(j, "methods")) r.methods.push_back(MethodOf(m.get<std::string>()));
  r.scene_order = Field(j, "scene_order").get<std::vector<std::string>>();
  // reports written before the sensor validation have none
  if (j.contains("sensor_validation")) r.sensor_validation = nlohmann::json(j["sensor_validation"]);
  if (j.contains("sensor_ablation")) r.sensor_ablation = nlohmann::json(j["sensor_ablation"]);
  // reports written before the real recordings have none
  if (j.contains("real"))
    for (const json& x : j["real"]) r.real.push_back(RealResultFromJson(x, r.methods));
  const json& run = Field(j, "run");
  for (const json& s : Field(j, "scenes")) {
    r.scenes.push_back(SceneFrom(s, r.methods));
    const json& stages = Field(run, "stages");
    if (stages.contains(r.scenes.back().scene))
      r.scenes.back().stages = StagesFrom(stages.at(r.scenes.back().scene));
  }
  r.run.wall_s = Field(run, "wall_s").get<double>();
  r.run.peak_rss_mb = Field(run, "peak_rss_mb").get<double>();
  r.run.jobs = Field(run, "jobs").get<int>();
  r.run.shard = Field(run, "shard").get<std::string>();
  r.run.sources = Field(run, "sources").get<std::string>();
  return r;
}

json WithoutTiming(json j) {
  // the timing fields, wherever they are
  if (j.is_object()) {
    j.erase("run");
    j.erase("ms_per_frame");
    j.erase("pipeline_ms");
    j.erase("ms");
    for (auto& [key, value] : j.items()) value = WithoutTiming(value);
  } else if (j.is_array()) {
    for (json& value : j) value = WithoutTiming(value);
  }
  return j;
}

}  // namespace vwc::eval
