// Hand-made reports for the tests: scenes with hand-set counts, no rendering.
#pragma once

#include <cmath>

#include "eval/params_json.h"
#include "eval/report.h"

namespace vwc::eval::testing {

// Counts with floor TP/FP/FN/TN as given (the rest small and fixed), over `frames` frames.
inline Counts CountsOf(std::int64_t tp, std::int64_t fp, std::int64_t fn, std::int64_t tn,
                       std::int64_t frames = 10) {
  Counts c;
  c.frames = frames;
  c.floor_tp = tp, c.floor_fp = fp, c.floor_fn = fn, c.floor_tn = tn;
  c.valid_points = tp + fp + fn + tn + 3;
  c.excluded_points = 3;
  c.obstacles_near = tn / 2 + fp / 2, c.obstacles_near_detected = tn / 2;
  c.cph_error.Add(0.04), c.cph_error.Add(0.12);
  c.warning_frames_gt = 2, c.missed_warnings = 1, c.warning_frames_on = 3, c.false_warnings = 1;
  c.pipeline_ms = 1.5 * static_cast<double>(frames);
  // the warning timing: two warned episodes of three, a frame dropped
  c.timing.latency_s = {0.1, 0.25}, c.timing.distance_at_warning_m = {0.7, 0.85};
  c.timing.episodes = 3, c.timing.missed_episodes = 1;
  c.timing.frames_dropped = 1, c.timing.missed_warnings = 2;
  return c;
}

// A scene of one seed where every method has the counts given.
inline SceneReport SceneOf(const std::string& name, std::uint64_t seed,
                           const std::vector<Counts>& per_method,
                           const std::vector<core::Method>& methods) {
  SceneReport s;
  s.scene = name;
  s.seeds = {seed};
  SeedSeries series{seed, {}};
  for (std::size_t m = 0; m < methods.size(); ++m) {
    MethodResult r{methods[m], per_method[m], std::nullopt};
    WorstFrame w;
    w.seed = seed, w.frame = 3, w.floor_iou = 0.25 + 0.1 * m, w.heading_deg = 270;
    w.cph_m.assign(72, INFINITY), w.true_m.assign(72, INFINITY);
    w.cph_m[54] = 1.0, w.true_m[54] = 0.95;
    w.overlay_png = "pictures/" + name + "_overlay.png";
    r.worst = w;
    s.methods.push_back(r);
    series.floor_iou.push_back({0.5, std::nullopt, 0.75});
  }
  s.series = {series};
  s.stages.frames = 10, s.stages.complete_ms = 1.25;
  return s;
}

inline Report ReportOf(const std::vector<SceneReport>& scenes,
                       const std::vector<core::Method>& methods) {
  Report r;
  r.methods = methods;
  // the full parameter set, as eval::SweepParams records it
  nlohmann::json pipeline = ToJson(core::PipelineParams{});
  pipeline.erase("method");
  r.params = {{"pipeline", pipeline},
              {"tactile", ToJson(core::TactileParams{})},
              {"simulator", {{"noise", true}, {"period_s", 0.2}}},
              {"sensors", {{"phab2pro", ToJson(renderer::Phab2ProProfile())}}},
              {"timing", ToJson(core::Phab2ProTiming())}};
  r.timing_profile = "phab2pro";
  for (const SceneReport& s : scenes) r.scene_order.push_back(s.scene);
  r.scenes = scenes;
  r.run.wall_s = 1.0, r.run.peak_rss_mb = 100.0;
  return r;
}

inline const std::vector<core::Method>& AllMethods() {
  static const std::vector<core::Method> m = {
      core::MethodNamed("combined"), core::MethodNamed("vdisparity"), core::MethodNamed("ransac")};
  return m;
}

}  // namespace vwc::eval::testing
