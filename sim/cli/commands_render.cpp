// `vwc render`: play a scene through the simulated ToF sensor and write what the phone delivers.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/input/input_checks.h"
#include "renderer/simulator.h"
#include "scenes/scene_file.h"
#include "sim/cli/cli.h"
#include "sim/io/atomic_output.h"
#include "sim/io/frame_io.h"

namespace vwc::sim {

namespace fs = std::filesystem;

namespace {

struct RenderOptions {
  std::string scene;  // library name, path to a scene file, or "all"
  std::string out_dir;
  int frames = 0;  // 0: the whole scene
  std::uint64_t seed = 1;
  std::string noise = "on";
  std::string sensor;  // --sensor: overrides the scene's profile
  bool bench = false;
};

std::vector<std::string> SceneNames(const std::string& scene) {
  if (scene != "all") return {scene};
  std::vector<std::string> names;
  for (const scenes::LibraryEntry& e : scenes::ListLibrary()) names.push_back(e.name);
  return names;
}

int FrameCount(const RenderOptions& o, const renderer::Simulator& sim) {
  return o.frames > 0 ? std::min(o.frames, sim.FrameCount()) : sim.FrameCount();
}

// Renders one scene into `dir`, with progress on stderr.
void RenderToDir(const RenderOptions& o, const scenes::Scene& scene, const fs::path& dir) {
  renderer::Simulator sim(scene, renderer::LoadSensorProfile(scene, o.sensor),
                          {o.seed, o.noise == "on", 0.2});
  FrameWriter writer(dir, {scene.name, o.seed, o.noise == "on", sim.Profile()});
  const int n = FrameCount(o, sim);
  for (int i = 0; i < n; ++i) {
    writer.Add(sim.Frame(i));
    if ((i + 1) % 25 == 0 || i + 1 == n)
      std::fprintf(stderr, "render %s: %d/%d frames\n", input::Shown(scene.name).c_str(), i + 1, n);
  }
  writer.Finish();
}

// Renders without writing and prints one JSON line (render + noise, per frame).
void Bench(const RenderOptions& o, const scenes::Scene& scene) {
  renderer::Simulator sim(scene, renderer::LoadSensorProfile(scene, o.sensor),
                          {o.seed, o.noise == "on", 0.2});
  const int n = FrameCount(o, sim);
  const double pixels =
      static_cast<double>(sim.Profile().intrinsics.width_px) * sim.Profile().intrinsics.height_px;
  double valid = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) valid += sim.Frame(i).frame.points.size() / pixels;
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const nlohmann::json line = {
      {"scene", scene.name}, {"frames", n}, {"fps", n / elapsed_s}, {"valid_fraction", valid / n}};
  std::cout << line.dump() << std::endl;
}

int Run(const RenderOptions& o) {
  const std::vector<std::string> names = SceneNames(o.scene);
  // every scene is read first, so a bad file stops the run before anything is written
  std::vector<scenes::Scene> loaded;
  for (const std::string& name : names) loaded.push_back(scenes::LoadScene(name));
  if (o.bench) {
    for (const scenes::Scene& scene : loaded) Bench(o, scene);
    return 0;
  }
  if (o.out_dir.empty()) throw CLI::RequiredError("--out");
  StagedDir staged(o.out_dir);
  for (const scenes::Scene& scene : loaded) {
    const fs::path dir = o.scene == "all" ? staged.Path() / scene.name : staged.Path();
    fs::create_directories(dir);
    RenderToDir(o, scene, dir);
  }
  staged.Commit();
  return 0;
}

}  // namespace

Command AddRenderCommand(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render a scene through the simulated ToF sensor: per frame a PCD, depth and "
      "label PNGs, and frames.json");
  cmd->add_option("scene", o->scene, "Library scene name, path to a scene file, or 'all'")
      ->required();
  cmd->add_option("--out", o->out_dir, "Output folder (replaced whole on success)");
  cmd->add_option("--frames", o->frames, "Render only the first N frames")
      ->check(CountUpTo(kMaxCount));
  cmd->add_option("--seed", o->seed, "Seed of the sensor noise")->check(SeedValue());
  cmd->add_option("--sensor", o->sensor,
                  "Sensor profile (phab2pro, realistic or a profile file), instead of the scene's");
  cmd->add_option("--noise", o->noise, "Sensor noise on or off")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_flag("--bench", o->bench,
                "Render without writing and print {scene, frames, fps, valid_fraction}");
  return {cmd, [o] { return Run(*o); }};
}

}  // namespace vwc::sim
