#include "eval/params_json.h"

#include <cmath>
#include <cstdint>
#include <string_view>
#include <vector>

#include "core/parameters.h"
#include "renderer/sensor_parameters.h"

namespace vwc::eval {

using nlohmann::json;

namespace {

// A parameter's value as JSON: a bool, a whole number, a choice's name or a number.
json ValueJson(const core::ParamInfo& info, double v) {
  switch (info.type) {
    case core::ParamType::kBool:
      return v != 0;
    case core::ParamType::kInt:
      return static_cast<std::int64_t>(std::llround(v));
    case core::ParamType::kChoice:
      return core::FormatValue(info, v);
    case core::ParamType::kReal:
      break;
  }
  return v;
}

// Every parameter of `table` in `root`, nested by its dotted name less `prefix`.
template <typename Root>
json TableJson(const std::vector<core::Param<Root>>& table, const Root& root,
               std::string_view prefix) {
  json out = json::object();
  for (const core::Param<Root>& p : table) {
    const std::string path = p.info.name.substr(prefix.size());
    json* node = &out;
    for (std::size_t start = 0, dot; (dot = path.find('.', start)) != std::string::npos;
         start = dot + 1)
      node = &(*node)[path.substr(start, dot - start)];
    (*node)[path.substr(path.rfind('.') + 1)] = ValueJson(p.info, p.get(root));
  }
  return out;
}

}  // namespace

json ToJson(const core::PipelineParams& p) {
  json out = TableJson(core::PipelineParamTable(), p, "");
  out["method"] = core::MethodName(p.ground.method);
  return out;
}

json ToJson(const core::TimingProfile& p) {
  return {{"name", p.name},
          {"frame_period_s", p.frame_period_s},
          {"ground_fixed_s", p.ground_fixed_s},
          {"ground_per_point_s", p.ground_per_point_s},
          {"cph_fixed_s", p.cph_fixed_s},
          {"cph_per_point_s", p.cph_per_point_s},
          {"poll_interval_s", p.poll_interval_s}};
}

json ToJson(const core::TactileParams& p) {
  return TableJson(core::TactileParamTable(), p, "tactile.");
}

json ToJson(const core::Intrinsics& K) {
  renderer::SensorProfile s;
  s.intrinsics = K;
  return TableJson(renderer::SensorParamTable(), s, "sensor.")["intrinsics"];
}

json ToJson(const renderer::SensorProfile& s) {
  json out = TableJson(renderer::SensorParamTable(), s, "sensor.");
  out["name"] = s.name;
  return out;
}

}  // namespace vwc::eval
