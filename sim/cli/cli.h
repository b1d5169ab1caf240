// The `vwc` command line: one executable, a subcommand per job, `--help` on each.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "core/virtual_clock_runtime.h"
#include "eval/bench.h"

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
Command AddSoakCommand(CLI::App& app);
Command AddMethodsCommand(CLI::App& app);
Command AddParamsCommand(CLI::App& app);

// Checks of option values before CLI11 converts them (core/input/input_checks.h), with short
// messages: a seed is a whole number >= 0 ("-1" is refused, not wrapped to 2^64 - 1), a count a
// whole number in [1, max], a length of time a finite number in (0, max].
inline constexpr std::int64_t kMaxCount = 1'000'000;  // --frames, --seeds, --repeat: at most
inline constexpr std::int64_t kMaxJobs = 1'024;       // --jobs: threads
CLI::Validator SeedValue();
CLI::Validator CountUpTo(std::int64_t max);
CLI::Validator PositiveUpTo(double max);

// The speed ratios of eval/bench.h on the frames of options.scene (rendered first, seed 1, with
// noise): `vwc bench --json`'s "speed" and the baselines'. Empty in a sanitized build, whose
// times say nothing about the release build's (a line on stderr says so).
std::optional<eval::SpeedRatios> MeasureSpeed(const eval::SpeedOptions& options);

// The --method option of run, bench, audio and sim: one of the registered ground methods
// (core/method.h, `vwc methods`), the default one unless chosen.
CLI::Option* AddMethodOption(CLI::App* cmd, std::string& method);
// The registered methods' names as a sentence: "combined, vdisparity, ransac or adaptive".
std::string MethodList();

// The --timing option of eval, run and audio: a profile of core/virtual_clock_runtime.h by name.
// Throws std::runtime_error naming the option for another name.
core::TimingProfile TimingOption(const std::string& name);

}  // namespace vwc::sim
