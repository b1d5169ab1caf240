// Google Benchmark of the simulator's and the pipeline's stages, on frames of a library scene
// rendered once. `vwc bench` gives the Table 5.1 view; this gives per-stage statistics:
//   build/vwc_benchmarks --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "core/pipeline.h"
#include "renderer/gl_renderer.h"
#include "renderer/simulator.h"
#include "scenes/scene_file.h"

namespace vwc::eval {
namespace {

constexpr int kFrames = 20;  // spread over the scene

// office_clutter, rendered once for every benchmark (the thesis's Table 5.1 scene type).
struct Fixture {
  scenes::Scene scene = scenes::LoadScene("office_clutter");
  renderer::SensorProfile profile = renderer::LoadSensorProfile(scene, "");
  std::vector<renderer::SimFrame> frames;

  Fixture() {
    renderer::Simulator sim(scene, profile, {});
    for (int i = 0; i < kFrames; ++i) frames.push_back(sim.Frame(i * sim.FrameCount() / kFrames));
  }
  static Fixture& Get() {
    static Fixture fixture;
    return fixture;
  }
};

core::PipelineParams Params(core::Method method) {
  const Fixture& f = Fixture::Get();
  core::PipelineParams p;
  p.ground.method = method;
  p.ground.line.k = f.profile.hough_k;
  p.ground.line.d_deg = f.profile.hough_d_deg;
  return p;
}

void BM_GlRender(benchmark::State& state) {
  Fixture& f = Fixture::Get();
  renderer::GlRenderer gl(f.scene, f.profile);
  int i = 0;
  for (auto _ : state) {
    const renderer::SimFrame& frame = f.frames[i++ % kFrames];
    benchmark::DoNotOptimize(gl.Render(frame.pose.T_world_camera, frame.frame.timestamp_s));
  }
}
BENCHMARK(BM_GlRender)->Unit(benchmark::kMillisecond);

void BM_ToFModel(benchmark::State& state) {
  Fixture& f = Fixture::Get();
  const renderer::ToFModel tof(f.profile, renderer::SurfaceTable(f.scene));
  int i = 0;
  for (auto _ : state) {
    const renderer::SimFrame& frame = f.frames[i % kFrames];
    benchmark::DoNotOptimize(tof.Apply(frame.truth.clean, true, 1, i++));
  }
}
BENCHMARK(BM_ToFModel)->Unit(benchmark::kMillisecond);

// The points alone, without the ground truth (what a pipeline run with nothing to score needs).
void BM_ToFPoints(benchmark::State& state) {
  Fixture& f = Fixture::Get();
  const renderer::ToFModel tof(f.profile, renderer::SurfaceTable(f.scene));
  int i = 0;
  for (auto _ : state) {
    const renderer::SimFrame& frame = f.frames[i % kFrames];
    benchmark::DoNotOptimize(tof.Points(frame.truth.clean, true, 1, i++));
  }
}
BENCHMARK(BM_ToFPoints)->Unit(benchmark::kMillisecond);

// One simulated frame (render, end-of-exposure render, ToF model) per sensor profile: what
// `vwc render --bench` measures, the effects' cost side by side.
// `without` names an effect switched off (the effect's cost is the difference).
void BM_SimulatorFrame(benchmark::State& state, const char* sensor, const char* without) {
  const Fixture& f = Fixture::Get();
  renderer::SensorProfile profile = renderer::LoadSensorProfile(f.scene, sensor);
  if (*without != '\0') profile = renderer::WithoutEffect(profile, without);
  renderer::Simulator sim(f.scene, profile, {});
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(sim.Frame(i++ % sim.FrameCount()));
}
BENCHMARK_CAPTURE(BM_SimulatorFrame, phab2pro, "phab2pro", "")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulatorFrame, realistic, "realistic", "")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulatorFrame, realistic_without_multipath, "realistic", "multipath")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulatorFrame, realistic_without_motion, "realistic", "motion")
    ->Unit(benchmark::kMillisecond);

void BM_Organize(benchmark::State& state) {
  Fixture& f = Fixture::Get();
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(core::OrganizeFrame(f.frames[i++ % kFrames].frame));
}
BENCHMARK(BM_Organize)->Unit(benchmark::kMicrosecond);

// One run per registered method (the benchmark's argument: its index, core/method.h).
void EveryMethod(benchmark::internal::Benchmark* b) {
  for (const core::Method m : core::AllMethods()) b->Arg(m.Index());
}

void BM_DetectGround(benchmark::State& state) {
  Fixture& f = Fixture::Get();
  const core::PipelineParams p = Params(core::AllMethods().at(state.range(0)));
  state.SetLabel(std::string(core::MethodName(p.ground.method)));
  int i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(core::DetectGround(f.frames[i++ % kFrames].frame, p.ground));
}
BENCHMARK(BM_DetectGround)->Apply(EveryMethod)->Unit(benchmark::kMillisecond);

void BM_PolarHistogram(benchmark::State& state) {
  Fixture& f = Fixture::Get();
  std::vector<std::vector<Eigen::Vector3f>> obstacles;
  for (const renderer::SimFrame& frame : f.frames)
    obstacles.push_back(
        core::DetectGround(frame.frame, Params(core::MethodNamed("combined")).ground).obstacles_gl);
  int i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(core::ComputePolarHistogram(obstacles[i++ % kFrames]));
}
BENCHMARK(BM_PolarHistogram)->Unit(benchmark::kMicrosecond);

// The drop-off and stairs detector alone (beyond the thesis, core/hazard.h), on each frame's
// ground result from the method (the v-disparity method's trimmed plane fit is its own cost).
void BM_DetectHazard(benchmark::State& state) {
  Fixture& f = Fixture::Get();
  const core::PipelineParams p = Params(core::AllMethods().at(state.range(0)));
  state.SetLabel(std::string(core::MethodName(p.ground.method)));
  std::vector<core::GroundDetectionResult> grounds;
  for (const renderer::SimFrame& frame : f.frames)
    grounds.push_back(core::DetectGround(frame.frame, p.ground));
  int i = 0;
  for (auto _ : state) {
    const int k = i++ % kFrames;
    benchmark::DoNotOptimize(core::DetectHazard(f.frames[k].frame, grounds[k], p.hazard));
  }
}
BENCHMARK(BM_DetectHazard)->Apply(EveryMethod)->Unit(benchmark::kMicrosecond);

// The detector on one frame again and again: its arithmetic alone, the caches warm (against
// BM_DetectHazard's cold caches; `vwc bench` times it in the pipeline, in between).
void BM_DetectHazardWarm(benchmark::State& state) {
  Fixture& f = Fixture::Get();
  const core::PipelineParams p = Params(core::AllMethods().at(state.range(0)));
  state.SetLabel(std::string(core::MethodName(p.ground.method)));
  const core::SensorFrame& frame = f.frames[kFrames / 2].frame;
  const core::GroundDetectionResult ground = core::DetectGround(frame, p.ground);
  for (auto _ : state) benchmark::DoNotOptimize(core::DetectHazard(frame, ground, p.hazard));
}
BENCHMARK(BM_DetectHazardWarm)->Apply(EveryMethod)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace vwc::eval

BENCHMARK_MAIN();
