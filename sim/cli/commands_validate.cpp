// `vwc validate-sensor`: the simulated ToF sensor against real frames, side by side (issue 10 §0;
// eval/sensor_validation.h).
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "eval/sensor_validation.h"
#include "renderer/sensor_profile.h"
#include "sim/cli/cli.h"

namespace vwc::sim {

namespace {

struct ValidateOptions {
  std::string sensor = "phab2pro";  // profile name or YAML file
  std::uint64_t seed = 1;
  int frames = 4;
  bool json = false;
};

int RunValidate(const ValidateOptions& o) {
  // the profile, then every case on the real frames and the simulated ones
  const renderer::SensorProfile profile = renderer::LoadSensorProfile(o.sensor);
  eval::ValidationOptions options;
  options.seed = o.seed;
  options.frames = o.frames;
  const eval::SensorValidation v = eval::ValidateSensor(profile, options);
  if (o.json)
    std::cout << eval::ValidationJson(v).dump(2) << "\n";
  else
    std::cout << eval::ValidationTable(v);
  return 0;
}

}  // namespace

Command AddValidateCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "validate-sensor",
      "Compare the simulated ToF sensor with real frames (Tango Zenfone AR wall, Kinect v2 "
      "floor): plane-fit sigma(r) and valid(r) by the same estimator, with the bands they "
      "should lie in");
  auto o = std::make_shared<ValidateOptions>();
  cmd->add_option("--sensor", o->sensor, "Sensor profile: phab2pro or a profile YAML file")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the simulated frames' noise")
      ->capture_default_str()
      ->check(SeedValue());
  cmd->add_option("--frames", o->frames, "Simulated frames pooled per case")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "Print the cases as JSON");
  return {cmd, [o] { return RunValidate(*o); }};
}

}  // namespace vwc::sim
