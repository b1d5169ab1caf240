// `vwc bench`: per-stage times of the device pipeline on rendered frames (rendering excluded),
// in the rows of the thesis's Tables 5.1 and 5.2, beside plain PCL RANSAC on the full cloud.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/input/input_checks.h"
#include "core/pipeline.h"
#include "eval/bench.h"
#include "eval/report.h"
#include "sim/cli/cli.h"
#include "sim/io/frame_source.h"

namespace vwc::sim {

namespace {

struct BenchOptions {
  std::string scene = "office_clutter";
  int frames = 50;
  int repeat = 5;  // runs per frame: the thesis averaged 1000 runs of one static scene
  std::string method{core::MethodName(core::DefaultMethod())};
  std::uint64_t seed = 1;
  bool json = false;
  bool method_only = false;  // without the speed ratios of every method
};

// One run of a frame: the stages (eval/bench.h, as the report measures them) and the peer.
void Measure(const core::SensorFrame& frame, const core::PipelineParams& params,
             core::MethodState& state, eval::StageSamples& s) {
  s.Add(core::RunPipeline(frame, params, &state));
  s.peer.push_back(eval::PclRansacFullCloudMs(frame, params.ground.ransac));
}

void PrintTable(const nlohmann::json& j) {
  const auto& ms = j["ms"];
  std::printf("vwc bench: %s, %d frames, %.0f points per frame (median ms per frame)\n",
              input::Shown(j["scene"].get<std::string>()).c_str(), j["frames"].get<int>(),
              j["points_mean"].get<double>());
  std::printf("%-26s %12s %16s\n", "stage", "this machine", "phone (Tab. 5.1)");
  for (const eval::PhoneFigure& f : eval::PhoneFigures())
    std::printf("%-26s %12.3f %16s\n", f.row, ms[f.row].get<double>(), f.phone);
  std::printf("%-26s %12.1f %16s\n", "fps", j["fps"].get<double>(), "7.0");
  std::printf("%-26s %12.3f %16s\n", "hazard (beyond the thesis)", ms["hazard"].get<double>(), "-");
  std::printf("%-26s %12.3f\n", "peer: PCL RANSAC, full cloud",
              j["peer"]["ransac_full_cloud_ms"].get<double>());
  std::printf("%-26s %12.1f\n", "peak RSS (MB)", j["peak_rss_mb"].get<double>());
  if (!j.contains("speed")) return;
  // the speed ratios: complete, every method against the reference, side by side
  const auto& speed = j["speed"];
  for (const auto& [method, ratio] : speed["ratio"].items())
    std::printf("%-26s %12.2fx %s (%.3f ms)\n", ("complete, " + method).c_str(),
                ratio.get<double>(), speed["reference"].get<std::string>().c_str(),
                speed["complete_ms"][method].get<double>());
}

// The frames of a scene, rendered before any timing, its name and its camera's line search.
struct RenderedFrames {
  std::vector<core::SensorFrame> frames;
  std::string scene;
  core::LineSearchParams line;
};
RenderedFrames Render(const std::string& scene, std::uint64_t seed, int frames) {
  std::unique_ptr<FrameSource> source = OpenScene(scene, {seed, true, frames, true, {}});
  RenderedFrames out{{}, source->Name(), source->LineSearch()};
  for (int i = 0; i < source->Count(); ++i) out.frames.push_back(source->Frame(i).frame);
  return out;
}

int Run(const BenchOptions& o) {
  if (!core::MethodFromName(o.method)) throw std::runtime_error("--method: unknown " + o.method);
  // render first: the timings exclude the simulator
  const RenderedFrames rendered = Render(o.scene, o.seed, o.frames);
  const std::vector<core::SensorFrame>& frames = rendered.frames;
  core::PipelineParams params;
  params.ground.method = *core::MethodFromName(o.method);
  params.ground.line = rendered.line;
  double points = 0;
  for (const core::SensorFrame& f : frames) points += f.points.size();
  std::fprintf(stderr, "bench %s: %zu frames rendered, timing %d runs each\n",
               input::Shown(o.scene).c_str(), frames.size(), o.repeat);
  // every stage of every frame, `repeat` times, side by side with the peer
  eval::StageSamples s;
  for (int r = 0; r < o.repeat; ++r) {
    core::MethodState state;  // each run walks the scene from its start, in frame order
    for (const core::SensorFrame& f : frames) Measure(f, params, state, s);
  }
  const eval::StageMedians m = eval::Medians(s);
  nlohmann::json j = {
      {"scene", rendered.scene},
      {"method", o.method},
      {"frames", frames.size()},
      {"points_mean", frames.empty() ? 0.0 : points / frames.size()},
      {"ms", eval::ToJson(m)["ms"]},
      {"fps", m.complete_ms > 0 ? 1000.0 / m.complete_ms : 0.0},
      {"peak_rss_mb", eval::PeakRssMb()},
      {"peer", {{"ransac_full_cloud_ms", m.peer_ms}}},
  };
  // every method's complete time against the plain RANSAC method's, on the same frames
  if (!o.method_only) {
    eval::SpeedOptions speed;
    speed.scene = o.scene, speed.frames = static_cast<int>(frames.size()), speed.repeat = o.repeat;
    j["speed"] = eval::ToJson(eval::MeasureSpeedRatios(frames, params, speed));
  }
  if (o.json)
    std::cout << j.dump() << std::endl;
  else
    PrintTable(j);
  return 0;
}

}  // namespace

std::optional<eval::SpeedRatios> MeasureSpeed(const eval::SpeedOptions& options) {
#ifdef VWC_SANITIZED
  std::fprintf(stderr,
               "speed: not measured (a sanitized build: its times are not the release's)\n");
  static_cast<void>(options);
  return std::nullopt;
#else
  const RenderedFrames rendered = Render(options.scene, 1, options.frames);
  core::PipelineParams params;
  params.ground.line = rendered.line;
  return eval::MeasureSpeedRatios(rendered.frames, params, options);
#endif
}

Command AddBenchCommand(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Time the pipeline's stages on a scene's rendered frames (Tables 5.1, 5.2)");
  cmd->add_option("--scene", o->scene, "Library scene or scene file");
  cmd->add_option("--frames", o->frames, "Frames to render and time")->check(CountUpTo(kMaxCount));
  cmd->add_option("--repeat", o->repeat, "Runs per frame")->check(CountUpTo(kMaxCount));
  AddMethodOption(cmd, o->method);
  cmd->add_option("--seed", o->seed, "Seed of the sensor noise")->check(SeedValue());
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->add_flag("--method-only", o->method_only,
                "Time --method alone (no \"speed\": every method's complete time as a ratio to "
                "the plain RANSAC method's, measured side by side)");
  return {cmd, [o] { return Run(*o); }};
}

}  // namespace vwc::sim
