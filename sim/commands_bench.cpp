// `vwc bench`: per-stage times of the device pipeline on rendered frames (rendering excluded),
// in the rows of the thesis's Tables 5.1 and 5.2, beside plain PCL RANSAC on the full cloud.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/pipeline.h"
#include "eval/bench.h"
#include "eval/report.h"
#include "scenes/input_checks.h"
#include "sim/cli.h"
#include "sim/frame_source.h"

namespace vwc::sim {

namespace {

struct BenchOptions {
  std::string scene = "office_clutter";
  int frames = 50;
  int repeat = 5;  // runs per frame: the thesis averaged 1000 runs of one static scene
  std::string method = "combined";
  std::uint64_t seed = 1;
  bool json = false;
};

// One run of a frame: the stages (eval/bench.h, as the report measures them) and the peer.
void Measure(const core::SensorFrame& frame, const core::PipelineParams& params,
             core::FloorTracker& tracker, eval::StageSamples& s) {
  s.Add(core::RunPipeline(frame, params, &tracker));
  s.peer.push_back(eval::PclRansacFullCloudMs(frame, params.ground.ransac));
}

void PrintTable(const nlohmann::json& j) {
  const auto& ms = j["ms"];
  std::printf("vwc bench: %s, %d frames, %.0f points per frame (median ms per frame)\n",
              scenes::Shown(j["scene"].get<std::string>()).c_str(), j["frames"].get<int>(),
              j["points_mean"].get<double>());
  std::printf("%-26s %12s %16s\n", "stage", "this machine", "phone (Tab. 5.1)");
  for (const eval::PhoneFigure& f : eval::PhoneFigures())
    std::printf("%-26s %12.3f %16s\n", f.row, ms[f.row].get<double>(), f.phone);
  std::printf("%-26s %12.1f %16s\n", "fps", j["fps"].get<double>(), "7.0");
  std::printf("%-26s %12.3f %16s\n", "hazard (beyond the thesis)", ms["hazard"].get<double>(), "-");
  std::printf("%-26s %12.3f\n", "peer: PCL RANSAC, full cloud",
              j["peer"]["ransac_full_cloud_ms"].get<double>());
  std::printf("%-26s %12.1f\n", "peak RSS (MB)", j["peak_rss_mb"].get<double>());
}

int Run(const BenchOptions& o) {
  if (!core::MethodFromName(o.method)) throw std::runtime_error("--method: unknown " + o.method);
  // render first: the timings exclude the simulator
  std::unique_ptr<FrameSource> source = OpenScene(o.scene, {o.seed, true, o.frames, true, {}});
  core::PipelineParams params;
  params.ground.method = *core::MethodFromName(o.method);
  params.ground.line = source->LineSearch();
  std::vector<core::SensorFrame> frames;
  double points = 0;
  for (int i = 0; i < source->Count(); ++i) {
    frames.push_back(source->Frame(i).frame);
    points += frames.back().points.size();
  }
  std::fprintf(stderr, "bench %s: %zu frames rendered, timing %d runs each\n",
               scenes::Shown(o.scene).c_str(), frames.size(), o.repeat);
  // every stage of every frame, `repeat` times, side by side with the peer
  eval::StageSamples s;
  for (int r = 0; r < o.repeat; ++r) {
    core::FloorTracker tracker;  // each run walks the scene from its start, in frame order
    for (const core::SensorFrame& f : frames) Measure(f, params, tracker, s);
  }
  const eval::StageMedians m = eval::Medians(s);
  const nlohmann::json j = {
      {"scene", source->Name()},
      {"method", o.method},
      {"frames", frames.size()},
      {"points_mean", frames.empty() ? 0.0 : points / frames.size()},
      {"ms", eval::ToJson(m)["ms"]},
      {"fps", m.complete_ms > 0 ? 1000.0 / m.complete_ms : 0.0},
      {"peak_rss_mb", eval::PeakRssMb()},
      {"peer", {{"ransac_full_cloud_ms", m.peer_ms}}},
  };
  if (o.json)
    std::cout << j.dump() << std::endl;
  else
    PrintTable(j);
  return 0;
}

}  // namespace

Command AddBenchCommand(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Time the pipeline's stages on a scene's rendered frames (Tables 5.1, 5.2)");
  cmd->add_option("--scene", o->scene, "Library scene or scene file");
  cmd->add_option("--frames", o->frames, "Frames to render and time")->check(CountUpTo(kMaxCount));
  cmd->add_option("--repeat", o->repeat, "Runs per frame")->check(CountUpTo(kMaxCount));
  cmd->add_option("--method", o->method, "combined, vdisparity, ransac or adaptive")
      ->check(CLI::IsMember({"combined", "vdisparity", "ransac", "adaptive"}));
  cmd->add_option("--seed", o->seed, "Seed of the sensor noise")->check(SeedValue());
  cmd->add_flag("--json", o->json, "Print one JSON object");
  return {cmd, [o] { return Run(*o); }};
}

}  // namespace vwc::sim
