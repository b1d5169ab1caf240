// `vwc params`: the parameter registry (core/parameters.h), one line each, as JSON, or as the
// reference table docs/parameters.md.
#include <iostream>
#include <nlohmann/json.hpp>

#include "eval/params_table.h"
#include "sim/cli/cli.h"

namespace vwc::sim {

Command AddParamsCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "params", "List every parameter: name, type, range, default, unit and source");
  auto json_out = std::make_shared<bool>(false);
  auto markdown = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json_out,
                "Print {\"parameters\":[{name, type, unit, min, max, default, source}]}");
  cmd->add_flag("--markdown", *markdown, "Print the reference table docs/parameters.md");
  return {cmd, [json_out, markdown] {
            if (*json_out)
              std::cout << eval::ParametersJson().dump(2) << "\n";
            else if (*markdown)
              std::cout << eval::ParametersMarkdown();
            else
              std::cout << eval::ParametersText();
            return 0;
          }};
}

}  // namespace vwc::sim
