#include "eval/baseline.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/input/input_checks.h"

namespace vwc::eval {

using nlohmann::json;

namespace {

// The metric of a method's counts by name.
std::optional<double> MetricByName(const Metrics& m, const std::string& name) {
  if (name == "floor_iou") return m.floor_iou;
  if (name == "floor_f1") return m.floor_f1;
  if (name == "obstacle_recall") return m.obstacle_recall;
  if (name == "obstacle_recall_2m") return m.obstacle_recall_2m;
  if (name == "cph_error_m") return m.cph_error_m;
  if (name == "missed_warnings") return static_cast<double>(m.missed_warnings);
  if (name == "false_warnings") return static_cast<double>(m.false_warnings);
  if (name == "timed_missed_warnings") return static_cast<double>(m.timed_missed_warnings);
  if (name == "min_distance_at_warning_m") return m.timing.distance_min_m;
  if (name == "approach_latency_p95_s") return m.timing.approach_p95_s;
  if (name == "missed_approaches") return static_cast<double>(m.missed_approaches);
  if (name == "hazard_recall") return m.hazard.recall;
  if (name == "false_hazard_frames") return static_cast<double>(m.false_hazard_frames);
  return std::nullopt;
}

std::string Num(double x) {
  char s[32];
  std::snprintf(s, sizeof(s), "%.4g", x);
  return s;
}

// "--frames 8 --seed 1 --seeds 1" ("--frames all" for whole scenes).
std::string SweepText(int frames, std::uint64_t seed, int seeds) {
  return "--frames " + (frames > 0 ? std::to_string(frames) : std::string("all")) + " --seed " +
         std::to_string(seed) + " --seeds " + std::to_string(seeds);
}

// One metric of one scene and method against its baseline value.
std::optional<Regression> Compare(const std::string& scene, const std::string& method,
                                  const BaselineMetric& metric, std::optional<double> value,
                                  double base, double tolerance) {
  Regression r{scene, method, metric.name, value, base, tolerance, metric.higher_is_better};
  if (!value) return r;
  const bool worse =
      metric.higher_is_better ? *value < base - tolerance : *value > base + tolerance;
  return worse ? std::optional<Regression>(r) : std::nullopt;
}

}  // namespace

namespace {

std::optional<double> RealMetricByName(const Metrics& m, const std::string& name) {
  if (name == "floor_iou") return m.floor_iou;
  if (name == "floor_precision") return m.floor_precision;
  if (name == "floor_recall") return m.floor_recall;
  return std::nullopt;
}

// The real recordings against the baseline's: every device method both hold, each metric in the
// bad direction beyond floor_iou's tolerance; what one side lacks is a note.
void CompareReal(const Report& report, const Baseline& b, BaselineComparison& c) {
  if (report.real.empty()) {
    if (!b.real.empty()) c.notes.push_back("real recordings: not run (the baseline has them)");
    return;
  }
  const auto tol = b.tolerance.find("floor_iou");
  const double tolerance = tol != b.tolerance.end() ? tol->second : BaselineMetrics()[0].tolerance;
  const BaselineMetric metric{"", true, tolerance};
  for (const RealResult& r : report.real) {
    const auto recording = b.real.find(r.recording);
    if (recording == b.real.end()) {
      c.uncovered.push_back("real " + r.recording + ": not in the baseline");
      continue;
    }
    for (std::size_t m = 0; m < report.methods.size() && m < r.methods.size(); ++m) {
      const std::string method(core::MethodName(report.methods[m]));
      const auto values = recording->second.find(method);
      if (values == recording->second.end()) {
        c.uncovered.push_back("real " + r.recording + " " + method + ": not in the baseline");
        continue;
      }
      const Metrics metrics = MetricsOf(r.methods[m].counts);
      for (const auto& [name, base] : values->second) {
        if (!base) continue;
        BaselineMetric named = metric;
        named.name = name.c_str();
        ++c.compared;
        if (auto x = Compare("real " + r.recording, method, named, RealMetricByName(metrics, name),
                             *base, tolerance))
          c.regressions.push_back(*x);
      }
    }
  }
}

}  // namespace

Baseline BaselineOf(const Report& report) {
  Baseline b;
  b.frames_limit = report.frames_limit;
  b.seed = report.seed;
  b.seeds = report.seeds;
  b.timing = report.timing_profile;
  b.sensor_ablation = report.sensor_ablation;
  for (const BaselineMetric& m : BaselineMetrics()) b.tolerance[m.name] = m.tolerance;
  for (const SceneReport& s : report.scenes)
    for (const MethodResult& mr : s.methods) {
      const Metrics metrics = MetricsOf(mr.counts);
      for (const BaselineMetric& m : BaselineMetrics())
        b.values[s.scene][std::string(core::MethodName(mr.method))][m.name] =
            MetricByName(metrics, m.name);
    }
  for (const RealResult& r : report.real)
    for (std::size_t m = 0; m < report.methods.size() && m < r.methods.size(); ++m) {
      const Metrics metrics = MetricsOf(r.methods[m].counts);
      for (const std::string& name : RealBaselineMetrics())
        b.real[r.recording][std::string(core::MethodName(report.methods[m]))][name] =
            RealMetricByName(metrics, name);
    }
  return b;
}

std::string Regression::Message() const {
  const std::string what = scene + " " + method + " " + metric + " ";
  if (!value) return what + "is undefined, baseline " + Num(baseline);
  return what + Num(*value) + (higher_is_better ? " < baseline " : " > baseline ") + Num(baseline) +
         (higher_is_better ? " - " : " + ") + Num(tolerance);
}

std::string BaselineComparison::BriefReport() const {
  if (Passed()) return "baseline: ok (" + std::to_string(compared) + " values compared)";
  std::string out = "baseline: " + std::to_string(regressions.size()) + " regression(s) in " +
                    std::to_string(compared) + " values compared";
  if (!uncovered.empty())
    out += ", " + std::to_string(uncovered.size()) + " part(s) of the run not in the baseline";
  return out;
}

std::string BaselineComparison::FullReport() const {
  std::string out = BriefReport() + "\n";
  for (const Regression& r : regressions) out += "  regression: " + r.Message() + "\n";
  for (const std::string& u : uncovered)
    out += "  unguarded: " + u + " (vwc eval --write-baseline writes one that has it)\n";
  for (const std::string& n : notes) out += "  note: " + n + "\n";
  return out;
}

namespace {

// The sensitivity report against the baseline's: a note per effect and method whose floor IoU
// change moved by more than kAblationNoteIoU (both must have one).
void AblationNotes(const Report& report, const Baseline& b, BaselineComparison& c) {
  if (b.sensor_ablation.is_null() || report.sensor_ablation.is_null()) return;
  for (const json& now : report.sensor_ablation.at("effects"))
    for (const json& then : b.sensor_ablation.at("effects")) {
      if (then.at("effect") != now.at("effect")) continue;
      for (const auto& [method, f] : now.at("methods").items()) {
        if (!then.at("methods").contains(method)) continue;
        const json& d_now = f.at("delta_floor_iou");
        const json& d_then = then.at("methods").at(method).at("delta_floor_iou");
        if (d_now.is_null() || d_then.is_null()) continue;
        if (std::abs(d_now.get<double>() - d_then.get<double>()) > kAblationNoteIoU)
          c.notes.push_back("sensor_ablation " + now.at("effect").get<std::string>() + " " +
                            method + ": floor IoU change " + Num(d_now.get<double>()) +
                            ", baseline " + Num(d_then.get<double>()));
      }
    }
}

}  // namespace

std::vector<std::string> BaselineGaps(const Baseline& b, const std::vector<std::string>& scenes,
                                      const std::vector<std::string>& methods) {
  std::vector<std::string> gaps;
  // every scene, every method, every metric of every family
  for (const std::string& scene : scenes) {
    const auto s = b.values.find(scene);
    if (s == b.values.end()) {
      gaps.push_back(scene + ": not in the baseline");
      continue;
    }
    for (const std::string& method : methods) {
      const auto m = s->second.find(method);
      if (m == s->second.end()) {
        gaps.push_back(scene + " " + method + ": not in the baseline");
        continue;
      }
      for (const BaselineFamily& family : BaselineFamilies())
        for (const std::string& metric : family.metrics)
          if (!m->second.count(metric))
            gaps.push_back(scene + " " + method + ": no " + metric + " (" + family.name + ")");
    }
  }
  // a family that no scene measured guards nothing
  for (const BaselineFamily& family : BaselineFamilies()) {
    bool measured = false;
    for (const auto& [scene, by_method] : b.values)
      for (const auto& [method, values] : by_method)
        for (const std::string& metric : family.metrics) {
          const auto v = values.find(metric);
          measured = measured || (v != values.end() && v->second.has_value());
        }
    if (!measured) gaps.push_back(std::string(family.name) + ": no measured value in any scene");
  }
  if (b.timing.empty()) gaps.push_back("timing: no timing profile (the timed metrics are skipped)");
  // the real recordings, every method
  if (b.real.empty()) gaps.push_back("real: no real recordings");
  for (const auto& [recording, by_method] : b.real)
    for (const std::string& method : methods)
      if (!by_method.count(method))
        gaps.push_back("real " + recording + " " + method + ": missing");
  // the speed ratios, every method
  if (!b.speed) gaps.push_back("speed: no speed ratios");
  for (const std::string& method : methods)
    if (b.speed && !b.speed->ratio.count(method)) gaps.push_back("speed " + method + ": no ratio");
  return gaps;
}

void CheckSweep(const Baseline& b, int frames_limit, std::uint64_t seed, int seeds) {
  if (b.frames_limit != frames_limit || b.seed != seed || b.seeds != seeds)
    throw std::runtime_error("baseline: written for " + SweepText(b.frames_limit, b.seed, b.seeds) +
                             ", this run is " + SweepText(frames_limit, seed, seeds));
}

BaselineComparison CompareToBaseline(const Report& report, const Baseline& b) {
  CheckSweep(b, report.frames_limit, report.seed, report.seeds);
  BaselineComparison c;
  // the timed metrics hold for the timing profile they were measured with
  const bool same_timing = b.timing == report.timing_profile;
  if (!same_timing && !b.timing.empty())
    c.notes.push_back("timed metrics not compared: baseline timing " + b.timing + ", this run " +
                      report.timing_profile);
  for (const SceneReport& s : report.scenes) {
    const auto scene = b.values.find(s.scene);
    if (scene == b.values.end()) {
      c.uncovered.push_back(s.scene + ": not in the baseline");
      continue;
    }
    for (const MethodResult& mr : s.methods) {
      const std::string method(core::MethodName(mr.method));
      const auto values = scene->second.find(method);
      if (values == scene->second.end()) {
        c.uncovered.push_back(s.scene + " " + method + ": not in the baseline");
        continue;
      }
      const Metrics metrics = MetricsOf(mr.counts);
      // every metric the baseline defines, in the bad direction beyond its tolerance
      for (const auto& [name, base] : values->second) {
        const BaselineMetric* metric = FindBaselineMetric(name);
        if (!metric || !base || (metric->timed && !same_timing)) continue;
        const auto tol = b.tolerance.find(name);
        const double tolerance = tol != b.tolerance.end() ? tol->second : metric->tolerance;
        ++c.compared;
        if (auto r =
                Compare(s.scene, method, *metric, MetricByName(metrics, name), *base, tolerance))
          c.regressions.push_back(*r);
      }
    }
  }
  CompareReal(report, b, c);
  AblationNotes(report, b, c);
  // a baseline that shares nothing with the run checks nothing: that is not a pass
  if (c.compared == 0 && !(report.scenes.empty() && report.real.empty()))
    throw input::InputError(
        "baseline: none of this run's scenes, methods or recordings is in "
        "it (0 values compared); a baseline for other scenes?");
  return c;
}

}  // namespace vwc::eval
