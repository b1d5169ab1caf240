// The scene x method x seed runner of `vwc eval` (issue 4 §2): every frame is rendered once and
// every method runs on it; work is spread over threads by (scene, seed), each thread with its
// own simulator (an OSMesa context per renderer); the report is the same for any --jobs.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/pipeline.h"
#include "core/virtual_clock_runtime.h"
#include "eval/metrics.h"
#include "eval/report.h"
#include "renderer/sensor_profile.h"
#include "renderer/simulator.h"
#include "scenes/scene.h"

namespace vwc::eval {

struct EvalOptions {
  // Which methods run on every frame: every registered one (core/method_registry.h; §5.1
  // compares the thesis's three, adaptive is ours).
  std::vector<core::Method> methods = core::AllMethods();
  // The first N frames of every scene; 0: every frame of the scene's duration at 5 FPS.
  int frames = 0;
  // The sensor noise seeds: seed, seed + 1, ..., seed + seeds - 1; each is a run of every scene.
  std::uint64_t seed = 1;
  int seeds = 1;
  bool noise = true;  // off: the clean returns (range limits and specular holes still apply)
  // The sensor profile instead of each scene's own (`--sensor`); empty: the scene's.
  std::string sensor;
  // One effect of the profile switched off (renderer::SensorEffectNames), for the sensitivity
  // report (`--ablate-sensor`); empty: none.
  std::string sensor_effect_off;
  // Threads, each with its own simulator; 0: one per core.
  int jobs = 0;
  // A deterministic slice of the (scene, seed) list: unit u runs when u % shard_count ==
  // shard_index, unit u = scene_index * seeds + seed_index.
  int shard_index = 0;
  int shard_count = 1;
  bool progress = true;  // one line per finished (scene, seed) on stderr
  // The pipeline's parameters; per scene the Eq. 3.1 k, d come from its sensor profile.
  core::PipelineParams pipeline;
  ProtocolParams protocol;
  // The device's stage times for the warning timing (core/virtual_clock_runtime.h); the floor
  // and CPH scores of every frame do not depend on it.
  core::TimingProfile timing = core::Phab2ProTiming();

  bool IsValid(std::string* error) const;
};

// How the worst frames are drawn: the report's pictures come from sim/ (sim/io/overlay.h), which
// eval may not include; empty functions draw nothing.
struct PictureHooks {
  std::function<std::string(const core::GroundDetectionResult&)> overlay_png;
  std::function<std::string(const core::GroundDetectionResult&)> vdisparity_png;
};

struct Picture {
  std::string path;  // relative to the report folder
  std::string png;
};

struct EvalOutput {
  Report report;
  std::vector<Picture> pictures;  // the worst frames' pictures the report refers to
};

// The scenes of a run: library names or scene files; none: the whole built-in library.
// Throws scenes::SceneError naming the file and field of a bad scene.
std::vector<scenes::Scene> LoadScenes(const std::vector<std::string>& names_or_paths);

// The sensor profile a scene is rendered with under these options.
renderer::SensorProfile ProfileOf(const scenes::Scene& scene, const EvalOptions& options);

// The line search of a sensor: the base parameters with the profile's Eq. 3.1 k and d.
core::LineSearchParams LineSearchFor(const renderer::SensorProfile& profile,
                                     core::LineSearchParams base = {});

// The frame's pose and gravity as they truly are (the delivered ones carry the profile's pose
// errors): the truth is scored in the true frame. Only what MakeFrameTruth reads, no points.
core::SensorFrame TruePoseOf(const renderer::SimFrame& f);

// The full parameter set of a sweep, as recorded in its report.
nlohmann::json SweepParams(const std::vector<scenes::Scene>& scenes, const EvalOptions& options);

// Runs the options' shard of the sweep over the scenes. Throws std::invalid_argument for
// invalid options, and what a scene or the renderer throws.
EvalOutput RunEvaluation(const std::vector<scenes::Scene>& scenes, const EvalOptions& options,
                         const PictureHooks& hooks = {});

}  // namespace vwc::eval
