// Merging the reports of shards, and the CSV form (eval/report.h).
#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>

#include "eval/report.h"

namespace vwc::eval {

namespace {

// The shards must be slices of one sweep: same protocol, parameters, seeds, methods and scenes.
void CheckSameSweep(const Report& a, const Report& b) {
  auto fail = [](const char* what) {
    throw std::runtime_error(std::string("report merge: the reports are not shards of one sweep "
                                         "(their ") +
                             what + " differ)");
  };
  if (ProtocolJson(a.protocol) != ProtocolJson(b.protocol)) fail("protocols");
  if (a.params != b.params) fail("parameters");
  if (a.seed != b.seed || a.seeds != b.seeds) fail("seeds");
  if (a.frames_limit != b.frames_limit) fail("frame limits");
  if (a.methods != b.methods) fail("methods");
  if (a.scene_order != b.scene_order) fail("scene lists");
}

// Pools the parts of one scene from several shards, as the runner pools its seeds.
SceneReport PoolScene(const std::string& name, const std::vector<const SceneReport*>& parts,
                      const Report& sweep) {
  SceneReport out;
  out.scene = name;
  out.methods.resize(sweep.methods.size());
  for (std::size_t m = 0; m < sweep.methods.size(); ++m) out.methods[m].method = sweep.methods[m];
  std::uint64_t stages_seed = UINT64_MAX;
  for (const SceneReport* p : parts) {
    for (std::size_t m = 0; m < out.methods.size(); ++m) {
      MethodResult& mr = out.methods[m];
      mr.counts.Add(p->methods[m].counts);
      const std::optional<WorstFrame>& w = p->methods[m].worst;
      if (w && (!mr.worst || WorseThan(*w, *mr.worst))) mr.worst = w;
    }
    out.seeds.insert(out.seeds.end(), p->seeds.begin(), p->seeds.end());
    out.series.insert(out.series.end(), p->series.begin(), p->series.end());
    // the stage timings of the lowest seed, as in an unsharded run
    if (!p->seeds.empty() && p->seeds.front() < stages_seed) {
      stages_seed = p->seeds.front();
      out.stages = p->stages;
    }
  }
  std::sort(out.seeds.begin(), out.seeds.end());
  std::sort(out.series.begin(), out.series.end(),
            [](const SeedSeries& a, const SeedSeries& b) { return a.seed < b.seed; });
  return out;
}

// Every seed of the sweep exactly once.
void CheckSeeds(const SceneReport& s, const Report& sweep) {
  for (std::size_t j = 0; j < s.seeds.size(); ++j)
    if (s.seeds[j] != sweep.seed + j || j >= static_cast<std::size_t>(sweep.seeds))
      throw std::runtime_error("report merge: scene " + s.scene + " has seed " +
                               std::to_string(s.seeds[j]) + " twice or out of the sweep");
  if (s.seeds.size() != static_cast<std::size_t>(sweep.seeds))
    throw std::runtime_error("report merge: scene " + s.scene + " misses seeds (" +
                             std::to_string(s.seeds.size()) + " of " + std::to_string(sweep.seeds) +
                             "): a shard is missing");
}

std::string Cell(const std::optional<double>& x) {
  if (!x) return "";
  char s[32];
  std::snprintf(s, sizeof(s), "%.6g", *x);
  return s;
}

std::string Row(const std::string& scene, core::Method method, const Counts& c) {
  const Metrics m = MetricsOf(c);
  std::string row =
      CsvCell(scene) + "," + std::string(core::MethodName(method)) + "," + std::to_string(c.frames);
  for (const std::optional<double>& x : {m.floor_iou, m.floor_precision, m.floor_recall, m.floor_f1,
                                         m.obstacle_recall, m.obstacle_recall_2m, m.cph_error_m})
    row += "," + Cell(x);
  for (std::int64_t x : {m.missed_warnings, m.false_warnings, m.warning_frames_gt})
    row += "," + std::to_string(x);
  row += "," + Cell(m.ms_per_frame) + "," + Cell(m.steps_obstacle_fraction);
  for (std::int64_t x : {c.valid_points, c.excluded_points, c.floor_tp, c.floor_fp, c.floor_fn,
                         c.floor_tn, c.obstacles_near, c.obstacles_near_detected})
    row += "," + std::to_string(x);
  // the warning timing on the virtual clock
  const TimingFigures& t = m.timing;
  for (const std::optional<double>& x :
       {t.latency_p50_s, t.latency_p95_s, t.latency_max_s, t.distance_min_m, t.distance_p5_m})
    row += "," + Cell(x);
  for (std::int64_t x : {c.timing.frames_dropped, c.timing.missed_warnings, c.timing.episodes,
                         c.timing.missed_episodes})
    row += "," + std::to_string(x);
  // drop-offs and stairs
  const HazardFigures& h = m.hazard;
  for (const std::optional<double>& x : {h.recall, h.false_rate, h.goal_fraction,
                                         h.first_warning_median_m, h.first_warning_min_m,
                                         h.distance_error_m})
    row += "," + Cell(x);
  for (std::int64_t x : {c.hazard.frames_gt, c.hazard.frames_detected, c.hazard.frames_clear,
                         c.hazard.false_frames, c.hazard.approaches, c.hazard.approaches_warned,
                         c.hazard.goal_approaches, c.hazard.goal_met})
    row += "," + std::to_string(x);
  // the approaches' latency (eval/timing_metrics.h)
  for (const std::optional<double>& x : {t.approach_p50_s, t.approach_p95_s, t.approach_max_s})
    row += "," + Cell(x);
  for (std::int64_t x : {c.timing.approaches, c.timing.early_warnings, c.timing.missed_approaches})
    row += "," + std::to_string(x);
  return row + "\n";
}

}  // namespace

Report MergeReports(const std::vector<Report>& shards) {
  if (shards.empty()) throw std::runtime_error("report merge: no reports");
  for (const Report& r : shards) CheckSameSweep(shards.front(), r);
  Report out = shards.front();
  out.scenes.clear();
  // each scene of the sweep, pooled over the shards that ran a part of it
  for (const std::string& name : out.scene_order) {
    std::vector<const SceneReport*> parts;
    for (const Report& r : shards)
      for (const SceneReport& s : r.scenes)
        if (s.scene == name) parts.push_back(&s);
    if (parts.empty())
      throw std::runtime_error("report merge: no report holds scene " + name +
                               ": a shard is missing");
    out.scenes.push_back(PoolScene(name, parts, out));
    CheckSeeds(out.scenes.back(), out);
  }
  // each sensor profile's validation once, in profile-name order (every shard computes the same)
  std::map<std::string, nlohmann::json> validations;
  for (const Report& r : shards)
    for (const nlohmann::json& v : r.sensor_validation) {
      const auto [it, inserted] = validations.emplace(v.at("sensor").get<std::string>(), v);
      if (!inserted && it->second != v)
        throw std::runtime_error("report merge: the shards' sensor validations of " + it->first +
                                 " differ");
    }
  out.sensor_validation = nlohmann::json::array();
  for (const auto& [name, v] : validations) out.sensor_validation.push_back(v);
  // the real recordings: run by one shard (vwc eval runs them in shard 0)
  out.real.clear();
  for (const Report& r : shards)
    if (out.real.empty()) out.real = r.real;
  // how the shards ran, summed
  out.run = {};
  out.run.shard = "merged";
  for (const Report& r : shards) {
    out.run.wall_s += r.run.wall_s;
    out.run.peak_rss_mb = std::max(out.run.peak_rss_mb, r.run.peak_rss_mb);
    out.run.jobs = std::max(out.run.jobs, r.run.jobs);
    out.run.sources += (out.run.sources.empty() ? "" : " ") + r.run.shard;
  }
  return out;
}

std::string ReportCsv(const Report& report) {
  std::string csv =
      "scene,method,frames,floor_iou,floor_precision,floor_recall,floor_f1,obstacle_recall,"
      "obstacle_recall_2m,cph_error_m,missed_warnings,false_warnings,warning_frames_gt,"
      "ms_per_frame,steps_obstacle_fraction,valid_points,excluded_points,floor_tp,floor_fp,"
      "floor_fn,floor_tn,obstacles_near,obstacles_near_detected,warning_latency_p50_s,"
      "warning_latency_p95_s,warning_latency_max_s,distance_at_warning_min_m,"
      "distance_at_warning_p5_m,frames_dropped,timed_missed_warnings,warning_episodes,"
      "missed_episodes,hazard_recall,hazard_false_rate,hazard_goal_fraction,"
      "hazard_first_warning_median_m,hazard_first_warning_min_m,hazard_distance_error_m,"
      "hazard_frames_gt,hazard_frames_detected,hazard_frames_clear,hazard_false_frames,"
      "hazard_approaches,hazard_approaches_warned,hazard_goal_approaches,hazard_goal_met,"
      "approach_latency_p50_s,approach_latency_p95_s,approach_latency_max_s,approaches,"
      "early_warnings,missed_approaches\n";
  // one row per scene and method, then the pooled rows of the summary (scene "summary")
  for (const SceneReport& s : report.scenes)
    for (const MethodResult& m : s.methods) csv += Row(s.scene, m.method, m.counts);
  const std::vector<Counts> pooled = SummaryCounts(report);
  for (std::size_t m = 0; m < report.methods.size(); ++m)
    csv += Row("summary", report.methods[m], pooled[m]);
  return csv;
}

}  // namespace vwc::eval
