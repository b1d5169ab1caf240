// `vwc scenes`: the built-in scene library, one line each.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/input/input_checks.h"
#include "scenes/scene_file.h"
#include "sim/cli/cli.h"

namespace vwc::sim {

Command AddScenesCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("scenes", "List the built-in scene library");
  auto json_out = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json_out, "Print the list as JSON");
  return {
      cmd, [json_out] {
        const std::vector<scenes::LibraryEntry> entries = scenes::ListLibrary();
        if (*json_out) {
          nlohmann::json list = nlohmann::json::array();
          for (const auto& e : entries)
            list.push_back({{"name", e.name}, {"description", e.description}, {"path", e.path}});
          std::cout << list.dump(2) << "\n";
          return 0;
        }
        for (const auto& e : entries)
          std::printf("%-16s %s\n", input::Shown(e.name).c_str(),
                      input::Printable(e.description, 1024).c_str());
        return 0;
      }};
}

}  // namespace vwc::sim
