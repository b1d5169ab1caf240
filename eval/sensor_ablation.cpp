#include "eval/sensor_ablation.h"

#include "renderer/sensor_profile.h"

namespace vwc::eval {

namespace {

// Whether some scene's profile has the effect acting: switching it off changes the run.
bool ActiveSomewhere(const std::vector<scenes::Scene>& scenes, const EvalOptions& o,
                     const std::string& effect) {
  for (const scenes::Scene& s : scenes)
    if (renderer::EffectActive(ProfileOf(s, o), effect)) return true;
  return false;
}

nlohmann::ordered_json FiguresJson(const AblationFigures& f) {
  return {{"floor_iou", f.floor_iou ? nlohmann::json(*f.floor_iou) : nlohmann::json(nullptr)},
          {"missed_warnings", f.missed_warnings},
          {"false_warnings", f.false_warnings},
          {"timed_missed_warnings", f.timed_missed_warnings}};
}

}  // namespace

std::vector<AblationFigures> AblationFiguresOf(const Report& report) {
  std::vector<AblationFigures> out;
  for (const Counts& c : SummaryCounts(report)) {
    const Metrics m = MetricsOf(c);
    out.push_back({m.floor_iou, m.missed_warnings, m.false_warnings, m.timed_missed_warnings});
  }
  return out;
}

SensorAblation AblateSensor(const std::vector<scenes::Scene>& scenes, const EvalOptions& options,
                            const Report& full) {
  SensorAblation out;
  out.full = AblationFiguresOf(full);
  for (const std::string& effect : renderer::SensorEffectNames()) {
    AblationRow row;
    row.effect = effect;
    row.active = ActiveSomewhere(scenes, options, effect);
    if (row.active) {
      // the same sweep with this one effect off
      EvalOptions o = options;
      o.sensor_effect_off = effect;
      o.progress = false;
      row.methods = AblationFiguresOf(RunEvaluation(scenes, o).report);
    }
    out.rows.push_back(std::move(row));
  }
  return out;
}

nlohmann::ordered_json ToJson(const SensorAblation& a, const std::vector<core::Method>& methods) {
  nlohmann::ordered_json full = nlohmann::ordered_json::object();
  for (std::size_t m = 0; m < methods.size() && m < a.full.size(); ++m)
    full[std::string(core::MethodName(methods[m]))] = FiguresJson(a.full[m]);
  nlohmann::ordered_json effects = nlohmann::ordered_json::array();
  for (const AblationRow& row : a.rows) {
    nlohmann::ordered_json per_method = nlohmann::ordered_json::object();
    for (std::size_t m = 0; m < row.methods.size() && m < a.full.size(); ++m) {
      // the figures with the effect off, and their change from the full profile
      const AblationFigures& off = row.methods[m];
      const AblationFigures& on = a.full[m];
      nlohmann::ordered_json j = FiguresJson(off);
      j["delta_floor_iou"] = off.floor_iou && on.floor_iou
                                 ? nlohmann::json(*off.floor_iou - *on.floor_iou)
                                 : nlohmann::json(nullptr);
      j["delta_missed_warnings"] = off.missed_warnings - on.missed_warnings;
      j["delta_false_warnings"] = off.false_warnings - on.false_warnings;
      j["delta_timed_missed_warnings"] = off.timed_missed_warnings - on.timed_missed_warnings;
      per_method[std::string(core::MethodName(methods[m]))] = j;
    }
    effects.push_back({{"effect", row.effect}, {"active", row.active}, {"methods", per_method}});
  }
  return {{"full", full}, {"effects", effects}};
}

}  // namespace vwc::eval
