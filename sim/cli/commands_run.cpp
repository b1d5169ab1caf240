// `vwc run`: the device pipeline over a scene, a folder of rendered frames, a PCD or a depth PNG.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "core/input/input_checks.h"
#include "core/method_registry.h"
#include "core/pipeline.h"
#include "core/runtime.h"
#include "core/virtual_clock_runtime.h"
#include "core/warnings.h"
#include "sim/cli/cli.h"
#include "sim/io/atomic_output.h"
#include "sim/io/frame_io.h"
#include "sim/io/frame_source.h"
#include "sim/io/overlay.h"
#include "sim/io/pcd_reader.h"
#include "sim/io/report_json.h"
#include "sim/io/vtk_export.h"

namespace vwc::sim {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct RunOptions {
  std::string source;      // scene name, scene file or frames folder
  std::string cloud;       // or a PCD
  std::string depth;       // or a 16-bit depth PNG
  double depth_scale = 0;  // the PNG's stored units per metre (TUM RGB-D: 5000)
  std::string intrinsics, gravity, size;
  std::string method{core::MethodName(core::DefaultMethod())};
  std::string window;  // thesis | geometric; empty: what the source's camera calls for
  std::string out_dir;
  int frames = 0;
  std::uint64_t seed = 1;
  std::string sensor;               // --sensor: overrides the scene's profile
  std::string timing = "phab2pro";  // the device's stage times (core/virtual_clock_runtime.h)
  bool vtk = false;                 // also the walk for ParaView (sim/io/vtk_export.h)
};

// The acoustic module's events, kept for the JSON (the audio sinks come with `vwc audio`).
class RecordingSink : public core::AudioSink {
 public:
  void Play(const core::SoundEvent& e, const core::DeviceState&) override { events.push_back(e); }
  std::vector<core::SoundEvent> events;
};

// The options of a camera input given without one: an error, not silently ignored.
void CheckCameraOptions(const RunOptions& o) {
  const bool camera = !o.cloud.empty() || !o.depth.empty();
  if (!o.intrinsics.empty() && !camera)
    throw InputError("--intrinsics: only with --cloud or --depth (a scene has its sensor)");
  if (!o.gravity.empty() && !camera)
    throw InputError("--gravity: only with --cloud or --depth (a scene has its poses)");
  if (!o.size.empty() && o.cloud.empty())
    throw InputError("--size: only with --cloud (a depth PNG and a scene bring their own size)");
  if (o.depth_scale != 0 && o.depth.empty()) throw InputError("--depth-scale: only with --depth");
}

// One input per run: a scene or frames folder, --cloud or --depth; any two is an error, not one
// of them silently ignored.
void CheckOneInput(const RunOptions& o) {
  if (!o.cloud.empty() && !o.depth.empty())
    throw InputError("--depth: not together with --cloud (one input per run)");
  const std::string& option = o.cloud.empty() ? o.depth : o.cloud;
  if (!o.source.empty() && !option.empty())
    throw InputError(std::string(o.cloud.empty() ? "--depth" : "--cloud") +
                     ": not together with a scene or frames folder ('" +
                     input::Printable(o.source) + "'; one input per run)");
}

std::unique_ptr<FrameSource> Open(const RunOptions& o) {
  CheckOneInput(o);
  CheckCameraOptions(o);
  if (!o.cloud.empty()) {
    if (o.intrinsics.empty()) throw InputError("--cloud needs --intrinsics fx,fy,cx,cy[,...]");
    if (o.gravity.empty()) throw InputError("--cloud needs --gravity gx,gy,gz");
    return OpenCloud(o.cloud, ParseIntrinsicsOption(o.intrinsics), ParseGravityOption(o.gravity),
                     o.size);
  }
  if (!o.depth.empty()) {
    if (o.intrinsics.empty()) throw InputError("--depth needs --intrinsics fx,fy,cx,cy[,...]");
    if (o.gravity.empty()) throw InputError("--depth needs --gravity gx,gy,gz");
    if (o.depth_scale == 0) throw InputError("--depth needs --depth-scale (units per metre)");
    return OpenDepthPng(o.depth, o.depth_scale, ParseIntrinsicsOption(o.intrinsics),
                        ParseGravityOption(o.gravity));
  }
  if (o.source.empty())
    throw InputError("give a scene, a frames folder, --cloud FILE.pcd or --depth FILE.png");
  return OpenSceneOrFrames(o.source, {o.seed, true, o.frames, true, o.sensor});
}

std::vector<std::uint8_t> LabelBytes(const std::vector<core::PointLabel>& labels) {
  std::vector<std::uint8_t> out(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) out[i] = static_cast<std::uint8_t>(labels[i]);
  return out;
}

// The walk for ParaView: vtk/cloud_NNNN.vtp per frame (world frame, labels, the true surface
// where known), vtk/scene.vtp (a scene's meshes), and walk.pvd that plays them over time.
class VtkWalk {
 public:
  VtkWalk(const fs::path& dir, const scenes::Scene* scene) : dir_(dir), has_scene_(scene) {
    fs::create_directories(dir_ / "vtk");
    if (scene) WriteSceneVtp(dir_ / "vtk" / "scene.vtp", *scene);
  }
  void Add(const SourceFrame& f, const core::GroundDetectionResult& ground) {
    VtkCloud cloud{WorldPoints(f.frame), LabelBytes(ground.labels), {}};
    for (const renderer::PointTruth& t : f.truth)
      cloud.truth.push_back(static_cast<std::uint8_t>(t.semantic));
    const std::string file = "vtk/" + FrameFileName("cloud", f.index, "vtp");
    WriteCloudVtp(dir_ / file, cloud);
    entries_.push_back({f.frame.timestamp_s, file});
  }
  // walk.pvd: the clouds as part 0, the scene as part 1 at every time step
  void Finish() const {
    std::vector<PvdEntry> entries;
    for (const PvdEntry& e : entries_) {
      entries.push_back(e);
      if (has_scene_) entries.push_back({e.time_s, "vtk/scene.vtp", 1});
    }
    WriteFile(dir_ / "walk.pvd", PvdText(entries));
  }

 private:
  fs::path dir_;
  bool has_scene_;
  std::vector<PvdEntry> entries_;
};

int Run(const RunOptions& o) {
  if (!core::MethodFromName(o.method)) throw InputError("--method: unknown method " + o.method);
  std::unique_ptr<FrameSource> source = Open(o);
  const core::PipelineParams params = PipelineParamsFor(o.method, *source, o.window);
  StagedDir staged(o.out_dir);
  core::TactileWarning tactile;
  RecordingSink sink;
  core::AcousticWarning acoustic(&sink);
  // the device's runtime on the virtual clock: ground detection, then per warning cycle the CPH
  // and each warning module in turn (§3.4.3), with the newest pose (zero: the lockstep run)
  core::VirtualClockRuntime runtime({&tactile, &acoustic}, TimingOption(o.timing), params.cph,
                                    source->NewestPose());
  json summary = json::array();
  core::MethodState state;  // what the method carries from frame to frame (adaptive's floor)
  std::optional<VtkWalk> vtk;
  if (o.vtk) vtk.emplace(staged.Path(), source->SourceScene());
  const int n = source->Count();
  double end_s = 0;
  for (int i = 0; i < n; ++i) {
    const SourceFrame f = source->Frame(i);
    sink.events.clear();
    // the frame's pipeline result, and the frame at the runtime: the warnings below are those
    // the device gave since the previous frame (zero: this frame's own)
    const core::FrameResult r = core::RunPipeline(f.frame, params, &state);
    runtime.Publish(f.frame.timestamp_s, f.frame.points.size(), core::WarningInputOf(r),
                    f.frame.has_pose);
    end_s = f.frame.timestamp_s + 0.2;
    json j = FrameJson(r, true);
    // the floor profile the hazard was read from (core/hazard.h), pixels per 0.1 m bin ahead
    const core::FloorProfile& profile = r.floor_profile;
    j["hazard"]["profile"] = {{"expected", profile.expected},
                              {"floor", profile.floor},
                              {"below", profile.below},
                              {"above", profile.above}};
    j["index"] = i;
    j["timestamp"] = f.frame.timestamp_s;
    j["warnings"] = {{"vibration", tactile.IsOn()}, {"sound_events", json::array()}};
    for (const core::SoundEvent& e : sink.events)
      j["warnings"]["sound_events"].push_back(ToJson(e));
    WriteFile(staged.Path() / FrameFileName("frame", i, "json"), j.dump());
    // the pictures: labelled image in the thesis's colours, and the v-disparity map
    WriteFile(staged.Path() / FrameFileName("overlay", i, "png"), OverlayPng(r.ground));
    if (core::MethodInfo(params.ground.method).vdisparity_image)
      WriteFile(staged.Path() / FrameFileName("vdisparity", i, "png"), VDisparityPng(r.ground));
    if (vtk) vtk->Add(f, r.ground);
    // a PCD input gets its own points back with their labels
    if (!o.cloud.empty())
      WriteLabelledPcd(o.cloud, LabelBytes(r.ground.labels),
                       staged.Path() / (fs::path(o.cloud).stem().string() + "_labelled.pcd"));
    summary.push_back({{"index", i},
                       {"verdict", core::VerdictName(r.ground.plane.verdict)},
                       {"floor_points", j["floor_points"]},
                       {"obstacle_points", j["obstacle_points"]},
                       {"vibration", tactile.IsOn()}});
    if ((i + 1) % 25 == 0 || i + 1 == n)
      std::fprintf(stderr, "run %s: %d/%d frames\n", input::Shown(source->Name()).c_str(), i + 1,
                   n);
  }
  // the warning cycles still under way after the last frame (5 FPS: 0.2 s, §3.1)
  runtime.AdvanceTo(end_s);
  json changes = json::array();
  for (const core::VibrationChange& c : tactile.Changes())
    changes.push_back({{"time_s", c.time_s}, {"on", c.on}});
  const json run = {{"source", source->Name()}, {"params", ToJson(params)},
                    {"seed", o.seed},           {"timing", o.timing},
                    {"frames", summary},        {"vibration_changes", changes}};
  WriteFile(staged.Path() / "run.json", run.dump(2));
  if (vtk) vtk->Finish();
  staged.Commit();
  return 0;
}

}  // namespace

Command AddRunCommand(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run the device pipeline on a scene, a folder written by `vwc render`, a PCD or a depth PNG");
  cmd->add_option("source", o->source, "Library scene, scene file, or frames folder");
  cmd->add_option("--cloud", o->cloud, "A PCD file from any depth camera (organized or not)");
  cmd->add_option("--depth", o->depth,
                  "A 16-bit grey depth PNG from any depth camera (0 = no reading), with "
                  "--depth-scale, --intrinsics and --gravity");
  cmd->add_option("--depth-scale", o->depth_scale,
                  "With --depth: stored units per metre (TUM RGB-D 5000, millimetres 1000)");
  cmd->add_option("--intrinsics", o->intrinsics,
                  "With --cloud or --depth: fx,fy,cx,cy[,k1,k2,p1,p2,k3]");
  cmd->add_option("--gravity", o->gravity,
                  "With --cloud or --depth: gravity in the camera frame gx,gy,gz (pointing down, "
                  "any length)");
  cmd->add_option("--size", o->size, "With an unorganized --cloud: image size WxH");
  AddMethodOption(cmd, o->method);
  cmd->add_option("--window", o->window, "Hough angle window: thesis (Eq. 3.1) or geometric")
      ->check(CLI::IsMember({"thesis", "geometric"}));
  cmd->add_option("--out", o->out_dir, "Output folder (replaced whole on success)")->required();
  cmd->add_option("--frames", o->frames, "Only the first N frames")->check(CountUpTo(kMaxCount));
  cmd->add_option("--seed", o->seed, "Seed of the sensor noise (scenes)")->check(SeedValue());
  cmd->add_option("--sensor", o->sensor,
                  "Sensor profile (phab2pro, realistic or a profile file), instead of the scene's");
  cmd->add_option("--timing", o->timing,
                  "The device's stage times for the warnings: phab2pro (Tables 5.1/5.2, default), "
                  "desktop, or zero (every frame's own warning at its capture time, as before)")
      ->check(CLI::IsMember(core::TimingProfileNames()));
  cmd->add_flag("--vtk", o->vtk,
                "Also write the walk for ParaView: vtk/cloud_NNNN.vtp (world frame, point arrays "
                "label and truth), vtk/scene.vtp (the scene's meshes) and walk.pvd (open this)");
  return {cmd, [o] { return Run(*o); }};
}

}  // namespace vwc::sim
