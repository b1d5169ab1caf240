// `vwc methods`: the registered ground methods (core/method_registry.h), one line each.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/method_registry.h"
#include "sim/cli/cli.h"

namespace vwc::sim {

namespace {

// A list of names as one comma-separated string ("" for none).
std::string Joined(const std::vector<std::string_view>& names) {
  std::string out;
  for (std::string_view n : names) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

// One method as `vwc methods --json` gives it.
nlohmann::ordered_json MethodJson(const core::GroundMethod& m) {
  nlohmann::ordered_json groups = nlohmann::ordered_json::array();
  for (std::string_view g : m.parameter_groups) groups.push_back(g);
  return {{"name", m.name},
          {"description", m.description},
          {"parameter_groups", groups},
          {"state", m.state},
          {"vdisparity_image", m.vdisparity_image}};
}

}  // namespace

Command AddMethodsCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "methods", "List the registered ground methods and the parameter groups each reads");
  auto json_out = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json_out, "Print the list as JSON: {\"methods\":[{\"name\", ...}]}");
  return {cmd, [json_out] {
            const std::vector<const core::GroundMethod*>& methods = core::RegisteredMethods();
            if (*json_out) {
              nlohmann::ordered_json list = nlohmann::ordered_json::array();
              for (const core::GroundMethod* m : methods) list.push_back(MethodJson(*m));
              std::cout << nlohmann::ordered_json{{"methods", list}}.dump(2) << "\n";
              return 0;
            }
            // name, description, then what it reads and keeps
            for (const core::GroundMethod* m : methods) {
              std::printf("%-12s %s\n", std::string(m->name).c_str(),
                          std::string(m->description).c_str());
              std::printf("%-12s reads: %s\n", "", Joined(m->parameter_groups).c_str());
              std::printf("%-12s keeps: %s\n", "",
                          m->state.empty() ? "nothing (stateless)" : std::string(m->state).c_str());
            }
            return 0;
          }};
}

}  // namespace vwc::sim
