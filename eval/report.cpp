// The report's JSON form, both ways (eval/report.h).
#include "eval/report.h"

#include <cmath>
#include <stdexcept>

#include "core/input/input_checks.h"
#include "core/input/input_limits.h"
#include "core/input/json_file.h"
#include "eval/baseline.h"
#include "eval/thesis.h"

namespace vwc::eval {

using json = nlohmann::ordered_json;
using In = input::OrderedJsonIn;

namespace {

// What `vwc eval` can have written (sim/cli/cli.h: --frames and --seeds at most 1 000 000, --jobs
// at most 1 024).
constexpr std::int64_t kMaxRunCount = 1'000'000;
constexpr std::int64_t kMaxJobs = 1'024;

json Opt(const std::optional<double>& x) { return x ? json(*x) : json(); }

// +inf (an empty sector) is written as null.
json Distances(const std::vector<double>& d) {
  json out = json::array();
  for (double x : d) out.push_back(std::isfinite(x) ? json(x) : json());
  return out;
}

// A number, or null where there is none.
std::optional<double> OptionalFrom(const In& j) {
  if (j.value.is_null()) return std::nullopt;
  return j.Number();
}

std::vector<double> NumbersFrom(const In& j) {
  std::vector<double> out;
  for (std::size_t i = 0; i < j.Size(); ++i) out.push_back(j.At(i).Number());
  return out;
}

// null (an empty sector) is read back as +inf.
std::vector<double> DistancesFrom(const In& j) {
  std::vector<double> out;
  for (std::size_t i = 0; i < j.Size(); ++i)
    out.push_back(OptionalFrom(j.At(i)).value_or(INFINITY));
  return out;
}

std::vector<std::uint64_t> SeedsFrom(const In& j) {
  std::vector<std::uint64_t> out;
  for (std::size_t i = 0; i < j.Size(); ++i) out.push_back(j.At(i).Unsigned());
  return out;
}

core::Method MethodOf(const In& j) {
  const std::string name = j.String();
  const auto m = core::MethodFromName(name);
  if (!m) {
    // the registered methods (core/method.h)
    std::string known;
    for (const std::string& n : core::MethodNames()) known += (known.empty() ? "" : ", ") + n;
    j.Fail("unknown method \"" + name + "\" (" + known + ")");
  }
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

ErrorHistogram HistogramFrom(const In& j) {
  // the last bin ErrorHistogram::Add fills
  const auto last = static_cast<std::int64_t>(ErrorHistogram::kMaxM / ErrorHistogram::kResolutionM);
  ErrorHistogram h;
  for (std::size_t i = 0; i < j.Size(); ++i) {
    const In pair = j.At(i);
    if (pair.Size() != 2) pair.Fail("expected [bin, count]");
    const auto bin = static_cast<std::size_t>(pair.At(std::size_t{0}).Integer(0, last));
    if (h.counts.size() <= bin) h.counts.resize(bin + 1, 0);
    h.counts[bin] = pair.At(1).Count();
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
          {"warning_causes",
           {{"missed_unseen", c.warning_causes.missed_unseen},
            {"missed_boundary", c.warning_causes.missed_boundary},
            {"missed_farther", c.warning_causes.missed_farther},
            {"false_phantom", c.warning_causes.false_phantom},
            {"false_nearer", c.warning_causes.false_nearer}}},
          {"pipeline_ms", c.pipeline_ms}};
}

Counts CountsFrom(const In& j) {
  Counts c;
  auto get = [&j](const char* key) { return j.At(key).Count(); };
  c.frames = get("frames");
  c.valid_points = get("valid_points");
  c.excluded_points = get("excluded_points");
  c.floor_tp = get("floor_tp"), c.floor_fp = get("floor_fp");
  c.floor_fn = get("floor_fn"), c.floor_tn = get("floor_tn");
  c.obstacles_near = get("obstacles_near");
  c.obstacles_near_detected = get("obstacles_near_detected");
  c.steps = get("steps"), c.steps_detected = get("steps_detected");
  c.cph_error = HistogramFrom(j.At("cph_error_histogram"));
  c.missed_warnings = get("missed_warnings"), c.false_warnings = get("false_warnings");
  c.warning_frames_gt = get("warning_frames_gt"), c.warning_frames_on = get("warning_frames_on");
  const In causes = j.At("warning_causes");
  WarningCauses& w = c.warning_causes;
  w.missed_unseen = causes.At("missed_unseen").Count();
  w.missed_boundary = causes.At("missed_boundary").Count();
  w.missed_farther = causes.At("missed_farther").Count();
  w.false_phantom = causes.At("false_phantom").Count();
  w.false_nearer = causes.At("false_nearer").Count();
  c.pipeline_ms = j.At("pipeline_ms").Number();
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
          {"approach_latency_s",
           {{"p50", Opt(f.approach_p50_s)},
            {"p95", Opt(f.approach_p95_s)},
            {"max", Opt(f.approach_max_s)}}},
          {"distance_at_warning_m", {{"min", Opt(f.distance_min_m)}, {"p5", Opt(f.distance_p5_m)}}},
          {"frames_dropped", c.frames_dropped},
          {"missed_warnings", c.missed_warnings},
          {"episodes", c.episodes},
          {"missed_episodes", c.missed_episodes},
          {"approaches", c.approaches},
          {"early_warnings", c.early_warnings},
          {"missed_approaches", c.missed_approaches},
          {"samples",
           {{"latency_s", c.latency_s},
            {"approach_latency_s", c.approach_latency_s},
            {"distance_at_warning_m", c.distance_at_warning_m}}}};
}

TimingCounts TimingFrom(const In& j) {
  TimingCounts c;
  c.frames_dropped = j.At("frames_dropped").Count();
  c.missed_warnings = j.At("missed_warnings").Count();
  c.episodes = j.At("episodes").Count();
  c.missed_episodes = j.At("missed_episodes").Count();
  c.approaches = j.At("approaches").Count();
  c.early_warnings = j.At("early_warnings").Count();
  c.missed_approaches = j.At("missed_approaches").Count();
  const In samples = j.At("samples");
  c.latency_s = NumbersFrom(samples.At("latency_s"));
  c.approach_latency_s = NumbersFrom(samples.At("approach_latency_s"));
  c.distance_at_warning_m = NumbersFrom(samples.At("distance_at_warning_m"));
  return c;
}

// Drop-offs and stairs: the figures, then the counts and samples they come from.
json HazardJson(const HazardCounts& c) {
  const HazardFigures f = FiguresOf(c);
  return {{"recall", Opt(f.recall)},
          {"false_rate", Opt(f.false_rate)},
          {"goal_fraction", Opt(f.goal_fraction)},
          {"first_warning_m",
           {{"median", Opt(f.first_warning_median_m)}, {"min", Opt(f.first_warning_min_m)}}},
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

HazardCounts HazardFrom(const In& j) {
  HazardCounts c;
  auto get = [&j](const char* key) { return j.At(key).Count(); };
  c.frames_gt = get("frames_gt"), c.frames_detected = get("frames_detected");
  c.frames_clear = get("frames_clear"), c.false_frames = get("false_frames");
  c.approaches = get("approaches"), c.approaches_warned = get("approaches_warned");
  c.goal_approaches = get("goal_approaches"), c.goal_met = get("goal_met");
  const In samples = j.At("samples");
  c.first_warning_m = NumbersFrom(samples.At("first_warning_m"));
  c.distance_error_m = NumbersFrom(samples.At("distance_error_m"));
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

WorstFrame WorstFrom(const In& j) {
  WorstFrame w;
  w.seed = j.At("seed").Unsigned();
  w.frame = static_cast<int>(j.At("frame").Integer(0, input::kMaxFrames));
  w.floor_iou = j.At("floor_iou").Number();
  w.heading_deg = j.At("heading_deg").Number();
  w.cph_m = DistancesFrom(j.At("cph_m"));
  w.true_m = DistancesFrom(j.At("true_m"));
  w.overlay_png = j.At("overlay_png").RelativePath();
  w.vdisparity_png = j.At("vdisparity_png").RelativePath();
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

// One method's per-frame floor IoU (null: no value that frame).
std::vector<std::optional<double>> IouSeriesFrom(const In& j) {
  std::vector<std::optional<double>> values;
  for (std::size_t i = 0; i < j.Size(); ++i) values.push_back(OptionalFrom(j.At(i)));
  return values;
}

std::vector<SeedSeries> SeriesFrom(const In& j, const std::vector<core::Method>& methods) {
  std::vector<SeedSeries> out;
  for (std::size_t i = 0; i < j.Size(); ++i) {
    const In s = j.At(i);
    SeedSeries series;
    series.seed = s.At("seed").Unsigned();
    for (core::Method m : methods) series.floor_iou.push_back(IouSeriesFrom(s.At(Key(m).c_str())));
    out.push_back(std::move(series));
  }
  return out;
}

StageMedians StagesFrom(const In& j) {
  StageMedians m;
  m.frames = static_cast<int>(j.At("frames").Integer(0, input::kMaxFrames));
  m.points = j.At("points").Number();
  m.cph_points = j.At("cph_points").Number();
  const In ms = j.At("ms");
  m.vdisparity_ms = ms.At("vdisparity").Number();
  m.hough_ms = ms.At("hough").Number();
  m.filter_ms = ms.At("filter").Number();
  m.vdisparity_complete_ms = ms.At("vdisparity_complete").Number();
  m.ransac_ms = ms.At("ransac").Number();
  m.ransac_transformations_ms = ms.At("ransac_transformations").Number();
  m.cph_ms = ms.At("cph").Number();
  m.complete_ms = ms.At("complete").Number();
  m.hazard_ms = ms.At("hazard").Number();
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

MethodResult MethodFrom(const In& j, core::Method method) {
  MethodResult r;
  r.method = method;
  r.counts = CountsFrom(j.At("counts"));
  r.counts.timing = TimingFrom(j.At("timing"));
  r.counts.hazard = HazardFrom(j.At("hazard"));
  if (const In worst = j.At("worst_frame"); !worst.value.is_null()) r.worst = WorstFrom(worst);
  return r;
}

// The summary's pooled figures, checked as a scene's are (a count within 2^53, ...); they are
// the sums of the scenes, so nothing of them is kept.
void CheckSummary(const In& j, const std::vector<core::Method>& methods) {
  for (core::Method m : methods) {
    const In pooled = j.At(Key(m).c_str());
    CountsFrom(pooled.At("counts"));
    TimingFrom(pooled.At("timing"));
    HazardFrom(pooled.At("hazard"));
  }
}

SceneReport SceneFrom(const In& j, const std::vector<core::Method>& methods) {
  SceneReport s;
  s.scene = j.At("scene").String();
  // a scene's name as the scene reader allows it (it names the pictures)
  if (const std::string why = input::FileNameProblem(s.scene, input::kMaxNameChars); !why.empty())
    j.At("scene").Fail(why);
  s.seeds = SeedsFrom(j.At("seeds"));
  const In by_method = j.At("methods");
  for (core::Method m : methods) s.methods.push_back(MethodFrom(by_method.At(Key(m).c_str()), m));
  s.series = SeriesFrom(j.At("floor_iou_series"), methods);
  return s;
}

json RunJson(const Report& r) {
  json stages = json::object();
  for (const SceneReport& s : r.scenes) stages[s.scene] = ToJson(s.stages);
  return {{"wall_s", r.run.wall_s}, {"peak_rss_mb", r.run.peak_rss_mb}, {"jobs", r.run.jobs},
          {"shard", r.run.shard},   {"sources", r.run.sources},         {"stages", stages}};
}

ProtocolParams ProtocolFrom(const In& j) {
  ProtocolParams p;
  p.near_radius_m = j.At("near_radius_m").Number();
  p.tactile.distance_m = j.At("warning_distance_m").Number();
  p.tactile.sector_half_width_deg = j.At("sector_half_width_deg").Number();
  p.warning_margin_m = j.At("warning_margin_m").Number();
  p.floor_band_m = j.At("floor_band_m").Number();
  p.hazard.goal_drop_m = j.At("hazard_goal_drop_m").Number();
  p.hazard.goal_distance_m = j.At("hazard_goal_distance_m").Number();
  p.hazard.false_range_margin_m = j.At("hazard_false_range_margin_m").Number();
  p.hazard.false_sector_margin_deg = j.At("hazard_false_sector_margin_deg").Number();
  return p;
}

// The scenes, each with its stage times from run.stages where the run measured them.
std::vector<SceneReport> ScenesFrom(const In& j, const In& stages,
                                    const std::vector<core::Method>& methods) {
  if (!stages.value.is_object()) stages.Fail("expected an object of scenes");
  std::vector<SceneReport> out;
  for (std::size_t i = 0; i < j.Size(); ++i) {
    out.push_back(SceneFrom(j.At(i), methods));
    const std::string& scene = out.back().scene;
    if (stages.Has(scene.c_str())) out.back().stages = StagesFrom(stages.At(scene.c_str()));
  }
  return out;
}

// The fields of the sensor validation (eval/sensor_validation.h ValidationJson) that merging and
// the HTML page read: per profile its name, seed, frames, the Kinect floor, and its cases (a
// case's figures may be null; a band is [low, high] or null).
void CheckValidationJson(const In& j) {
  for (std::size_t i = 0; i < j.Size(); ++i) {
    const In v = j.At(i);
    v.At("sensor").String();
    v.At("seed").Unsigned();
    v.At("frames").Integer(0, kMaxRunCount);
    v.At("kinect_height_m").Number();
    v.At("kinect_tilt_deg").Number();
    const In cases = v.At("cases");
    for (std::size_t c = 0; c < cases.Size(); ++c) {
      const In one = cases.At(c);
      one.At("name").String();
      for (const char* key : {"distance_m", "real_sigma_mm", "sim_sigma_mm", "real_valid",
                              "sim_valid", "sim_within_datasheet", "sigma_inside", "valid_inside"})
        one.At(key);  // present: a figure or null
      for (const char* key : {"sigma_band_mm", "valid_band"})
        if (const In band = one.At(key); band.value.is_array() && band.Size() != 2)
          band.Fail("expected [low, high] or null");
    }
  }
}

RunInfo RunFrom(const In& j) {
  RunInfo run;
  run.wall_s = j.At("wall_s").Number();
  run.peak_rss_mb = j.At("peak_rss_mb").Number();
  run.jobs = static_cast<int>(j.At("jobs").Integer(0, kMaxJobs));
  run.shard = j.At("shard").String();
  run.sources = j.At("sources").String();
  return run;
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

// The protocol of the floor, obstacle and CPH scores.
json ScoringProtocol() {
  return {
      {"points",
       "Only valid returns are scored: the points of the frame's cloud with finite coordinates and "
       "z > 0 (a pixel without a return is not a point and counts for nothing)."},
      {"floor",
       "The true floor is the walkable floor the user stands on: surfaces of class floor or ramp "
       "(scenes::IsWalkable), and a hit of any class within floor_band_m of the height of the "
       "floor under the device on an object none of whose hits in view rises higher (a flush "
       "kerb or pit edge, not the foot of a wall). Stair steps, up or down, and every other class "
       "are obstacles. Floor is the positive class of IoU, precision, recall and F1."},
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
       "<= the sensor's max range and more than floor_band_m above the floor under the device "
       "(the faces of a drop below it are a hazard, not a tactile obstacle), at its clean depth, "
       "in the translated OpenGL frame of the "
       "frame's pose (core::RotationGlCamera), binned by beta = atan2(z, x) into the CPH's 5 deg "
       "sectors (§3.3.1); per sector the smallest ground distance (exact, not quantised)."},
      {"cph_error",
       "cph_error_m: the median absolute difference between the CPH's nearest distance (Eq. 3.5) "
       "and the true one, over the sectors occupied in both, pooled over frames; resolved to "
       "cph_error_resolution_m (a histogram, so that shards merge exactly)."},
  };
}

// The protocol of the warning figures, untimed and on the virtual clock.
json WarningProtocol() {
  return {
      {"warnings",
       "The tactile rule of core::TactileTriggered (bin centre within sector_half_width_deg of "
       "the heading, ground distance <= warning_distance_m) is applied to the pipeline's "
       "centroids and to the true histogram. warning_frames_gt: frames where the truth asks for a "
       "warning; missed_warnings: of those, frames where the tactile module is off; "
       "false_warnings: frames where it is on while the truth is clear within warning_distance_m "
       "+ warning_margin_m in the front sector: no obstacle and no drop (a hit more than "
       "floor_band_m below the floor under the device, any class) there. warning_causes: each "
       "missed warning by where the device's own CPH puts the nearest obstacle in its front "
       "sector: nowhere (missed_unseen), "
       "within 1 m + warning_margin_m (missed_boundary), beyond (missed_farther); each false one "
       "by the truth's front: nothing in the sector (false_phantom) or an obstacle beyond 1 m + "
       "warning_margin_m (false_nearer)."},
      {"timing",
       "timing: the tactile warning as the device gives it, on a virtual clock with the stage "
       "times of params.timing (core/virtual_clock_runtime.h): frames every 0.2 s, the ground "
       "worker takes the newest frame when idle (frames_dropped: those it never took), the "
       "warning worker polls every poll_interval_s and warns after the CPH time with the newest "
       "pose (§4.3.5). An episode: a run of frames where the truth asks a warning; its onset is "
       "where the true front distance crosses warning_distance_m, linear between the first such "
       "frame and the one before (else the frame's time). warning_latency_s: onset to vibration "
       "on (0 if already on), per episode, nearest-rank p50/p95/max. approach_latency_s: the "
       "same over the approaches only: episodes whose last frame before the onset with the true "
       "front beyond 1.5 m (approaches) comes after 1 s of frames with the vibrator off; a "
       "vibration between that frame and the onset plus the profile's shortest capture-to-"
       "vibration time (ground + CPH stage times: it comes from a frame taken before the "
       "crossing) is an early warning (early_warnings, not a latency), none before the next "
       "onset a missed approach (missed_approaches). "
       "missed_episodes: no "
       "vibration before the next episode's onset or the end. distance_at_warning_m: the true "
       "front distance at vibration on, linear between the frames around it, min and p5. "
       "missed_warnings: frames where the truth asks and the timed vibrator is off at the "
       "frame's capture time. The floor and CPH scores above use every frame, whatever the "
       "timing."},
  };
}

// The protocol of the hazard figures, and how scores are pooled.
json HazardProtocol() {
  return {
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
  };
}

// The scoring protocol: its text, then the numbers it uses.
json ProtocolJson(const ProtocolParams& p) {
  json j = ScoringProtocol();
  j.update(WarningProtocol());
  j.update(HazardProtocol());
  j.update(json{
      {"near_radius_m", p.near_radius_m},
      {"warning_distance_m", p.tactile.distance_m},
      {"sector_half_width_deg", p.tactile.sector_half_width_deg},
      {"warning_margin_m", p.warning_margin_m},
      {"floor_band_m", p.floor_band_m},
      {"cph_error_resolution_m", ErrorHistogram::kResolutionM},
      {"hazard_goal_drop_m", p.hazard.goal_drop_m},
      {"hazard_goal_distance_m", p.hazard.goal_distance_m},
      {"hazard_false_range_margin_m", p.hazard.false_range_margin_m},
      {"hazard_false_sector_margin_deg", p.hazard.false_sector_margin_deg},
  });
  return j;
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

Report ReportFromJson(const input::OrderedJsonIn& j) {
  Report r;
  r.protocol = ProtocolFrom(j.At("protocol"));
  const In params = j.At("params");
  r.params = nlohmann::json(params.value);
  r.timing_profile = params.At("timing").At("name").String();
  r.seed = j.At("seed").Unsigned();
  r.seeds = static_cast<int>(j.At("seeds").Integer(1, kMaxRunCount));
  // seed .. seed + seeds - 1 must not wrap past 2^64 - 1
  if (const std::string why = input::SeedSpanProblem(r.seed, r.seeds); !why.empty())
    j.At("seeds").Fail(why);
  r.frames_limit = static_cast<int>(j.At("frames_limit").Integer(0, kMaxRunCount));
  const In methods = j.At("methods");
  for (std::size_t i = 0; i < methods.Size(); ++i) r.methods.push_back(MethodOf(methods.At(i)));
  const In order = j.At("scene_order");
  for (std::size_t i = 0; i < order.Size(); ++i) r.scene_order.push_back(order.At(i).String());
  // reports written before the sensor validation have none
  if (j.Has("sensor_validation")) {
    CheckValidationJson(j.At("sensor_validation"));
    r.sensor_validation = nlohmann::json(j.At("sensor_validation").value);
  }
  if (j.Has("sensor_ablation")) {
    CheckAblationJson(j.At("sensor_ablation"));
    r.sensor_ablation = nlohmann::json(j.At("sensor_ablation").value);
  }
  // reports written before the real recordings have none
  if (j.Has("real")) {
    const In real = j.At("real");
    for (std::size_t i = 0; i < real.Size(); ++i)
      r.real.push_back(RealResultFromJson(real.At(i), r.methods));
  }
  const In run = j.At("run");
  r.scenes = ScenesFrom(j.At("scenes"), run.At("stages"), r.methods);
  // the summary is derived (nothing of it is kept), so one without it is still a report
  if (j.Has("summary")) CheckSummary(j.At("summary"), r.methods);
  r.run = RunFrom(run);
  return r;
}

Report ReportFromJson(const nlohmann::ordered_json& json, const std::filesystem::path& file) {
  return ReportFromJson(input::OrderedJsonIn(json, file));
}

Report ReadReport(const std::filesystem::path& file) {
  const input::JsonDocument document = input::ReadJsonDocument(file);
  return ReportFromJson(document.In());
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

std::string CsvCell(std::string_view text) {
  const bool quoted = text.find_first_of(",\"\r\n") != std::string_view::npos ||
                      (!text.empty() && (text.front() == ' ' || text.back() == ' '));
  if (!quoted) return std::string(text);
  // in quotes, each quote doubled
  std::string cell = "\"";
  for (const char c : text) cell += c == '"' ? std::string("\"\"") : std::string(1, c);
  return cell + "\"";
}

}  // namespace vwc::eval
