// The baseline file (eval/baseline.h): the metrics it holds and its JSON, read through the
// checked reader of core/input/json_file.h. Apart from the comparison so that the JSON side builds
// alone (the fuzz target tests/fuzz/fuzz_json.cpp).
#include <cmath>
#include <stdexcept>

#include "core/input/input_checks.h"
#include "core/input/json_file.h"
#include "eval/baseline.h"

namespace vwc::eval {

using nlohmann::json;

const std::vector<BaselineMetric>& BaselineMetrics() {
  // ratios may drop by 0.01, the CPH error grow by 2 cm, the warnings by one frame; with the
  // device's timing the missed warnings by one frame, the closest warning come 2 cm nearer, the
  // approaches' p95 latency grow by half a frame (0.1 s) and one more approach go unwarned;
  // the hazards' recall by 0.02 and their false frames by one
  static const std::vector<BaselineMetric> metrics = {
      {"floor_iou", true, 0.01},
      {"floor_f1", true, 0.01},
      {"obstacle_recall", true, 0.01},
      {"obstacle_recall_2m", true, 0.01},
      {"cph_error_m", false, 0.02},
      {"missed_warnings", false, 1},
      {"false_warnings", false, 1},
      {"timed_missed_warnings", false, 1, true},
      {"min_distance_at_warning_m", true, 0.02, true},
      {"approach_latency_p95_s", false, 0.1, true},
      {"missed_approaches", false, 1, true},
      {"hazard_recall", true, 0.02},
      {"false_hazard_frames", false, 1},
  };
  return metrics;
}

const std::vector<BaselineFamily>& BaselineFamilies() {
  static const std::vector<BaselineFamily> families = {
      {"floor", {"floor_iou", "floor_f1"}},
      {"safety",
       {"obstacle_recall", "obstacle_recall_2m", "cph_error_m", "missed_warnings",
        "false_warnings"}},
      {"timing",
       {"timed_missed_warnings", "min_distance_at_warning_m", "approach_latency_p95_s",
        "missed_approaches"}},
      {"hazards", {"hazard_recall", "false_hazard_frames"}},
  };
  return families;
}

const std::vector<std::string>& RealBaselineMetrics() {
  static const std::vector<std::string> metrics = {"floor_iou", "floor_precision", "floor_recall"};
  return metrics;
}

const BaselineMetric* FindBaselineMetric(const std::string& name) {
  for (const BaselineMetric& m : BaselineMetrics())
    if (name == m.name) return &m;
  return nullptr;
}

bool IsRealBaselineMetric(const std::string& name) {
  for (const std::string& m : RealBaselineMetrics())
    if (m == name) return true;
  return false;
}

json ToJson(const Baseline& b) {
  json scenes = json::object();
  for (const auto& [scene, methods] : b.values)
    for (const auto& [method, metrics] : methods)
      for (const auto& [name, value] : metrics)
        scenes[scene][method][name] = value ? json(*value) : json();
  json out = {{"comment",
               "vwc eval regression baseline: written by `vwc eval --write-baseline`; a run of "
               "the same frames, seed and seeds fails (exit 3) when a metric is worse than its "
               "value by more than its tolerance"},
              {"frames_limit", b.frames_limit},
              {"seed", b.seed},
              {"seeds", b.seeds},
              {"timing", b.timing},
              {"tolerance", b.tolerance},
              {"scenes", scenes}};
  if (!b.real.empty()) {
    json real = json::object();
    for (const auto& [recording, methods] : b.real)
      for (const auto& [method, metrics] : methods)
        for (const auto& [name, value] : metrics)
          real[recording][method][name] = value ? json(*value) : json();
    out["real"] = real;
  }
  if (!b.sensor_ablation.is_null()) out["sensor_ablation"] = b.sensor_ablation;
  if (b.speed) out["speed"] = ToJson(*b.speed);
  return out;
}

namespace {

// A metric's value: a number, or null where the baseline run had none.
std::optional<double> MetricValue(const input::JsonIn& v) {
  if (v.value.is_null()) return std::nullopt;
  return v.Number();
}

// scene (or recording) -> method -> metric -> value, each name checked by `known`.
template <typename Known>
void ReadValues(
    const input::JsonIn& table, Known known,
    std::map<std::string, std::map<std::string, std::map<std::string, std::optional<double>>>>&
        out) {
  if (!table.value.is_object()) table.Fail("expected an object");
  for (const auto& [scene, methods] : table.value.items()) {
    const input::JsonIn m = table.At(scene.c_str());
    if (!methods.is_object()) m.Fail("expected an object of methods");
    for (const auto& [method, metrics] : methods.items()) {
      const input::JsonIn values = m.At(method.c_str());
      if (!metrics.is_object()) values.Fail("expected an object of metrics");
      for (const auto& [name, value] : metrics.items()) {
        if (!known(name)) values.At(name.c_str()).Fail("unknown metric");
        out[scene][method][name] = MetricValue(values.At(name.c_str()));
      }
    }
  }
}

}  // namespace

template <typename Json>
void CheckAblationJson(const input::JsonAt<Json>& ablation) {
  if (ablation.value.is_null()) return;
  const input::JsonAt<Json> effects = ablation.At("effects");
  for (std::size_t i = 0; i < effects.Size(); ++i) {
    // an effect: its name, whether the profile has it, the changes per method
    const input::JsonAt<Json> row = effects.At(i);
    row.At("effect").String();
    row.At("active").Bool();
    const input::JsonAt<Json> methods = row.At("methods");
    if (!methods.value.is_object()) methods.Fail("expected an object of methods");
    for (const auto& [name, figures] : methods.value.items()) {
      const input::JsonAt<Json> m = methods.At(name.c_str());
      if (const input::JsonAt<Json> iou = m.At("delta_floor_iou"); !iou.value.is_null())
        iou.Number();
      for (const char* key :
           {"delta_missed_warnings", "delta_false_warnings", "delta_timed_missed_warnings"})
        m.At(key).Integer(-input::kMaxJsonCount, input::kMaxJsonCount);
    }
  }
}

template void CheckAblationJson(const input::JsonAt<nlohmann::json>&);
template void CheckAblationJson(const input::JsonAt<nlohmann::ordered_json>&);

Baseline BaselineFromJson(const json& j, const std::filesystem::path& file, std::string_view text) {
  const input::JsonIn top{j, file, text};
  Baseline b;
  b.frames_limit = static_cast<int>(top.At("frames_limit").Integer(0, 1'000'000'000));
  b.seed = top.At("seed").Unsigned();
  b.seeds = static_cast<int>(top.At("seeds").Integer(1, 1'000'000));
  // seed .. seed + seeds - 1 must not wrap past 2^64 - 1
  if (const std::string why = input::SeedSpanProblem(b.seed, b.seeds); !why.empty())
    top.At("seeds").Fail(why);
  // older baselines have no timed metrics
  if (top.Has("timing")) b.timing = top.At("timing").String();
  if (top.Has("sensor_ablation")) {
    CheckAblationJson(top.At("sensor_ablation"));
    b.sensor_ablation = j.at("sensor_ablation");
  }
  const input::JsonIn tolerance = top.At("tolerance");
  if (!tolerance.value.is_object()) tolerance.Fail("expected an object");
  for (const auto& [name, tol] : tolerance.value.items()) {
    if (!FindBaselineMetric(name)) tolerance.At(name.c_str()).Fail("unknown metric");
    b.tolerance[name] = tolerance.At(name.c_str()).Number(1e9);
  }
  ReadValues(
      top.At("scenes"), [](const std::string& name) { return FindBaselineMetric(name) != nullptr; },
      b.values);
  // older baselines have no real recordings, nor speed ratios
  if (top.Has("real")) ReadValues(top.At("real"), IsRealBaselineMetric, b.real);
  if (top.Has("speed")) b.speed = SpeedRatiosFromJson(j.at("speed"), file, text);
  return b;
}

}  // namespace vwc::eval
