// The `vwc` command line: one executable, a subcommand per job, `--help` on each.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "core/virtual_clock_runtime.h"

namespace vwc::sim {

// Runs `vwc` with its arguments; returns the exit status (0 ok, 1 bad input or failure,
// 3 regression below baseline). Messages go to stderr.
int RunCli(int argc, char** argv);

// Each subcommand registers itself and the action to run when it is chosen.
struct Command {
  CLI::App* cli = nullptr;
  std::function<int()> run;
};
Command AddScenesCommand(CLI::App& app);
Command AddRenderCommand(CLI::App& app);
Command AddRunCommand(CLI::App& app);
Command AddBenchCommand(CLI::App& app);
Command AddEvalCommand(CLI::App& app);
Command AddReportCommand(CLI::App& app);
Command AddCalibrateCommand(CLI::App& app);
Command AddAudioCommand(CLI::App& app);
Command AddValidateCommand(CLI::App& app);
Command AddTuneCommand(CLI::App& app);
Command AddSimCommand(CLI::App& app);

// The --timing option of eval, run and audio: a profile of core/virtual_clock_runtime.h by name.
// Throws std::runtime_error naming the option for another name.
core::TimingProfile TimingOption(const std::string& name);

}  // namespace vwc::sim
