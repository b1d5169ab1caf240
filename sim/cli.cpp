#include "sim/cli.h"

#include <iostream>
#include <optional>
#include <stdexcept>

#include "scenes/scene_file.h"

namespace vwc::sim {

int RunCli(int argc, char** argv) {
  CLI::App app{
      "vwc: the Virtual White Cane workbench (simulated ToF sensor, device pipeline, "
      "evaluation)"};
  app.require_subcommand(1);
  const std::vector<Command> commands = {
      AddScenesCommand(app),    AddRenderCommand(app), AddRunCommand(app),
      AddBenchCommand(app),     AddEvalCommand(app),   AddReportCommand(app),
      AddCalibrateCommand(app), AddAudioCommand(app),  AddValidateCommand(app),
      AddTuneCommand(app),      AddSimCommand(app),
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }
  try {
    for (const Command& command : commands)
      if (command.cli->parsed()) return command.run();
  } catch (const std::exception& e) {
    // one clear message; the scene and input errors already name the file, line and field
    std::cerr << "vwc: " << e.what() << "\n";
    return 1;
  }
  return 1;
}

core::TimingProfile TimingOption(const std::string& name) {
  const std::optional<core::TimingProfile> profile = core::TimingProfileByName(name);
  if (!profile)
    throw std::runtime_error("--timing: unknown profile '" + name + "' (phab2pro, desktop, zero)");
  return *profile;
}

}  // namespace vwc::sim
