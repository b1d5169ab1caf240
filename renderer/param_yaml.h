// Registry parameters (core/parameters.h) in the YAML files the workbench reads: a sensor
// profile's sections (renderer/sensor_profile.cpp) and a params file (eval/params_file.cpp). A
// value is read as its type and checked with core::ValueProblem, so that a file refuses it with
// the message the command line and the window give, at the value's line and column.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/parameters.h"
#include "scenes/yaml_reader.h"

namespace vwc::renderer {

// The node as the parameter's value (a bool or a choice as its index); throws
// scenes::SceneError "FILE:LINE:COL: field: what" when it is none.
inline double ParamValueOf(const scenes::YamlNode& n, const core::ParamInfo& info) {
  double v = 0;
  switch (info.type) {
    case core::ParamType::kBool:
      v = n.AsBool() ? 1 : 0;
      break;
    case core::ParamType::kChoice: {
      const std::string name = n.AsString();
      std::string listed;
      for (std::size_t i = 0; i < info.choices.size(); ++i) {
        if (info.choices[i] == name) return static_cast<double>(i);
        listed += (i == 0 ? "" : i + 1 == info.choices.size() ? " or " : ", ") + info.choices[i];
      }
      n.Fail("expected " + listed + ", got '" + name + "'");
    }
    case core::ParamType::kInt:
      v = n.AsInt();
      break;
    case core::ParamType::kReal:
      v = n.AsDouble();
      break;
  }
  if (const std::string why = core::ValueProblem(info, v); !why.empty()) n.Fail(why);
  return v;
}

// The keys a section may hold: the parameters named `prefix` + key that `allowed` lets in.
template <typename Root, typename Allowed>
std::vector<std::string> SectionKeys(const std::vector<core::Param<Root>>& table,
                                     std::string_view prefix, Allowed allowed) {
  std::vector<std::string> keys;
  for (const core::Param<Root>& p : table) {
    const std::string_view name = p.info.name;
    if (!name.starts_with(prefix) || !allowed(p.info)) continue;
    const std::string_view key = name.substr(prefix.size());
    if (key.find('.') == std::string_view::npos) keys.emplace_back(key);
  }
  return keys;
}

// Reads the keys of the map `n` that are parameters named `prefix` + key (SectionKeys) into
// `root`; the parameters it omits keep root's values. Other keys are the caller's to allow.
template <typename Root, typename Allowed>
void ReadSection(const scenes::YamlNode& n, const std::vector<core::Param<Root>>& table,
                 std::string_view prefix, Allowed allowed, Root& root) {
  for (const std::string& key : SectionKeys(table, prefix, allowed))
    if (const auto child = n.Optional(key)) {
      const core::Param<Root>& p = *core::FindParam(table, std::string(prefix) + key);
      p.set(root, ParamValueOf(*child, p.info));
    }
}

// The same for a map that holds nothing else: any other key is refused.
template <typename Root, typename Allowed>
void ReadMap(const scenes::YamlNode& n, const std::vector<core::Param<Root>>& table,
             std::string_view prefix, Allowed allowed, Root& root) {
  const std::vector<std::string> keys = SectionKeys(table, prefix, allowed);
  n.AllowKeys(std::vector<std::string_view>(keys.begin(), keys.end()));
  ReadSection(n, table, prefix, allowed, root);
}

}  // namespace vwc::renderer
