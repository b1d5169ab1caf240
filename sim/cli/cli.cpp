#include "sim/cli/cli.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iostream>
#include <new>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "core/input/input_checks.h"
#include "core/method.h"
#include "scenes/scene_file.h"

namespace vwc::sim {

namespace {

// A message as one printable line: no raw bytes of the input, no runaway length.
std::string OneLine(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return input::Printable(text, 600);
}

// "Too many levels of symbolic links" -> "too many ...", as the other messages read.
std::string LowerFirst(std::string text) {
  if (!text.empty()) text[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(text[0])));
  return text;
}

// The what() of std::stoi, stoull, stod, ...: the function's name alone.
bool IsLibraryConversion(const std::string& what) {
  return what.size() <= 6 && what.rfind("sto", 0) == 0;
}

}  // namespace

int RunCli(int argc, char** argv) {
  CLI::App app{
      "vwc: the Virtual White Cane workbench (simulated ToF sensor, device pipeline, "
      "evaluation)"};
  app.require_subcommand(1);
  const std::vector<Command> commands = {
      AddScenesCommand(app),    AddRenderCommand(app), AddRunCommand(app),
      AddBenchCommand(app),     AddEvalCommand(app),   AddReportCommand(app),
      AddCalibrateCommand(app), AddAudioCommand(app),  AddValidateCommand(app),
      AddTuneCommand(app),      AddSimCommand(app),    AddSoakCommand(app),
      AddMethodsCommand(app),
      AddParamsCommand(app),
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help is not an error; any other is one line of ours
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "vwc: " << OneLine(e.what()) << " (see --help)\n";
    return 1;
  }
  try {
    for (const Command& command : commands)
      if (command.cli->parsed()) return command.run();
  } catch (const std::bad_alloc&) {
    std::cerr << "vwc: out of memory: an input is larger than this machine can hold (docs/"
                 "limits-and-errors.md)\n";
    return 1;
  } catch (const std::length_error&) {
    std::cerr << "vwc: an input asks for more memory than any machine has (docs/limits-and-"
                 "errors.md)\n";
    return 1;
  } catch (const nlohmann::json::exception&) {
    std::cerr << "vwc: a JSON input has a value of the wrong type or lacks a field\n";
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    // the path and the system's reason, not the library's "filesystem error: status: ..."
    std::cerr << "vwc: " << OneLine(e.path1().string() + ": " + LowerFirst(e.code().message()))
              << "\n";
    return 1;
  } catch (const std::exception& e) {
    // one clear message; the scene and input errors already name the file, line and field (a
    // bare "stoull" or "stod" of the standard library says nothing: a number did not convert)
    const std::string what = e.what();
    std::cerr << "vwc: "
              << (IsLibraryConversion(what) ? "an input's number is not a number or out of range"
                                            : OneLine(what))
              << "\n";
    return 1;
  }
  return 1;
}

namespace {

// A validator from a check that throws InputError "FIELD: what": CLI11 prefixes the option.
CLI::Validator Checked(const std::string& description,
                       std::function<void(const std::string&)> check) {
  return CLI::Validator(
      [check](std::string& text) -> std::string {
        try {
          check(text);
          return "";
        } catch (const input::InputError& e) {
          const std::string what = e.what();
          return what.substr(what.find(": ") + 2);
        }
      },
      description);
}

}  // namespace

CLI::Validator SeedValue() {
  return Checked("UINT", [](const std::string& text) { input::ParseUnsigned(text, "seed"); });
}

CLI::Validator CountUpTo(std::int64_t max) {
  return Checked("INT in [1, " + std::to_string(max) + "]",
                 [max](const std::string& text) { input::ParseInteger(text, "count", 1, max); });
}

CLI::Validator PositiveUpTo(double max) {
  return Checked("NUMBER in (0, " + input::ShortNumber(max) + "]", [max](const std::string& text) {
    const double v = input::ParseDouble(text, "number", max);
    if (!(v > 0)) throw input::InputError("number: must be > 0, got " + input::Printable(text, 24));
  });
}

std::string MethodList() {
  const std::vector<std::string> names = core::MethodNames();
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i)
    list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return list;
}

CLI::Option* AddMethodOption(CLI::App* cmd, std::string& method) {
  method = std::string(core::MethodName(core::DefaultMethod()));
  return cmd
      ->add_option("--method", method,
                   "Ground method: " + MethodList() + " (`vwc methods`; default " + method + ")")
      ->check(CLI::IsMember(core::MethodNames()));
}

core::TimingProfile TimingOption(const std::string& name) {
  const std::optional<core::TimingProfile> profile = core::TimingProfileByName(name);
  if (!profile)
    throw std::runtime_error("--timing: unknown profile '" + name + "' (phab2pro, desktop, zero)");
  return *profile;
}

}  // namespace vwc::sim
