#include "eval/runner.h"

#include "eval/hazard_truth.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include "core/input/input_checks.h"
#include "core/method_registry.h"
#include "eval/hazard_truth.h"
#include "eval/params_json.h"
#include "renderer/simulator.h"
#include "scenes/scene_file.h"

namespace vwc::eval {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPeriodS = 0.2;  // 5 FPS (§3.1)

// One (scene, seed) of the sweep.
struct Unit {
  int scene = 0;
  std::uint64_t seed = 0;
};

// What one unit measured, per method in EvalOptions::methods order.
struct UnitResult {
  std::vector<Counts> counts;
  std::vector<std::optional<WorstFrame>> worst;
  std::vector<std::vector<std::optional<double>>> series;
  std::vector<Picture> pictures;
  StageSamples stages;
};

// The worst frame so far of one method, with its pipeline result for the pictures.
struct WorstCandidate {
  std::optional<WorstFrame> frame;
  core::GroundDetectionResult ground;
};

std::string MethodKey(core::Method m) { return std::string(core::MethodName(m)); }

std::string PicturePath(const std::string& scene, core::Method m, const WorstFrame& w,
                        const char* what) {
  char name[256];
  std::snprintf(name, sizeof(name), "pictures/%s_%s_s%llu_f%04d_%s.png", scene.c_str(),
                MethodKey(m).c_str(), static_cast<unsigned long long>(w.seed), w.frame, what);
  return name;
}

// Keeps the frame if it is the method's worst so far.
void TrackWorst(const FrameScore& score, const FrameTruth& truth, const core::FrameResult& r,
                std::uint64_t seed, int frame, WorstCandidate& worst) {
  const std::optional<double> iou = MetricsOf(score.counts).floor_iou;
  if (!iou) return;  // no floor in the truth nor in the prediction: nothing went wrong
  WorstFrame w;
  w.seed = seed, w.frame = frame, w.floor_iou = *iou, w.heading_deg = truth.heading_deg;
  if (worst.frame && !WorseThan(w, *worst.frame)) return;
  w.cph_m = score.cph_m;
  w.true_m = truth.cph.nearest_m;
  worst.frame = std::move(w);
  worst.ground = r.ground;
}

// The pictures of a method's worst frame, drawn by the hooks.
void DrawWorst(const std::string& scene, core::Method m, const PictureHooks& hooks,
               WorstCandidate& worst, std::vector<Picture>& pictures) {
  if (!worst.frame) return;
  if (hooks.overlay_png) {
    worst.frame->overlay_png = PicturePath(scene, m, *worst.frame, "overlay");
    pictures.push_back({worst.frame->overlay_png, hooks.overlay_png(worst.ground)});
  }
  if (hooks.vdisparity_png && core::MethodInfo(m).vdisparity_image) {
    worst.frame->vdisparity_png = PicturePath(scene, m, *worst.frame, "vdisparity");
    pictures.push_back({worst.frame->vdisparity_png, hooks.vdisparity_png(worst.ground)});
  }
}

// The hazard truth's reach: the detector's range and sector (core::HazardParams), from where the
// device goes (its keyframes, the sway and a metre of margin around them) out to the widest range
// asked for (TrueHazardsOf's lenient one).
HazardTruthParams HazardTruthOf(const scenes::Scene& scene, const EvalOptions& o) {
  HazardTruthParams p;
  p.range_m = o.pipeline.hazard.range_m;
  p.sector_half_width_deg = o.pipeline.hazard.sector_half_width_deg;
  for (const scenes::DeviceKeyframe& k : scene.trajectory.keyframes)
    p.device_positions_m.push_back(k.position_m);
  p.reach_m = p.range_m + o.protocol.hazard.false_range_margin_m +
              scene.trajectory.walking.sway_amplitude_m + 1.0;
  return p;
}

// The true hazard ahead of a frame's true pose: within the detector's reach (recall), and within
// a widened reach (false alarms: a report just outside the reach is not a false one).
std::pair<TrueHazard, TrueHazard> TrueHazardsOf(const HazardMap& map, const renderer::SimFrame& f,
                                                const FrameTruth& truth, const EvalOptions& o) {
  const Eigen::Vector2d at = TruePoseOf(f).T_world_device.block<2, 1>(0, 3);
  const HazardProtocol& p = o.protocol.hazard;
  return {map.Ahead(at, truth.heading_deg),
          map.Ahead(at, truth.heading_deg, o.pipeline.hazard.range_m + p.false_range_margin_m,
                    o.pipeline.hazard.sector_half_width_deg + p.false_sector_margin_deg)};
}

// The world height of the floor the user stands on: the walkable surface under the device, the
// scene's floor (z = 0, core/frames.h) where there is none (over a drop's edge).
double UserFloorZ(const HazardMap& map, const core::SensorFrame& true_pose) {
  const Eigen::Vector2d at = true_pose.T_world_device.block<2, 1>(0, 3);
  return map.SupportAt(at).value_or(0.0);
}

// The approaches as the device's timing allows them: its shortest capture-to-vibration time.
ApproachParams ApproachOf(const core::TimingProfile& timing) {
  ApproachParams p;
  p.min_delay_s = timing.GroundTimeS(0) + timing.CphTimeS(0);
  return p;
}

// Tables 5.1 and 5.2 time the stages of the thesis's method (Report::stages).
bool TimesTheStages(core::Method m) { return core::MethodName(m) == "combined"; }

// Renders every frame of one (scene, seed) once and scores every method on it.
UnitResult RunUnit(const scenes::Scene& scene, std::uint64_t seed, const EvalOptions& o,
                   const PictureHooks& hooks) {
  const renderer::SensorProfile profile = ProfileOf(scene, o);
  renderer::Simulator sim(scene, profile, {seed, o.noise, kPeriodS});
  const RayTable rays = MakeRayTable(profile.intrinsics);
  const int frames = o.frames > 0 ? std::min(o.frames, sim.FrameCount()) : sim.FrameCount();
  // per method the pipeline's parameters, with this camera's Eq. 3.1 calibration
  const std::size_t methods = o.methods.size();
  std::vector<core::PipelineParams> params(methods, o.pipeline);
  for (std::size_t m = 0; m < methods; ++m) {
    params[m].ground.method = o.methods[m];
    params[m].ground.line = LineSearchFor(profile, o.pipeline.ground.line);
  }
  UnitResult u;
  u.counts.resize(methods), u.series.resize(methods);
  std::vector<WorstCandidate> worst(methods);
  // per method the device's runtime on the virtual clock, with the newest pose as Tango reports
  // it (§4.3.5; the profile's pose errors and latency, renderer::PoseNoiseParams), and its
  // vibrator
  const core::PoseAt pose_at = [&sim](double t_s) { return sim.ReportedDevicePose(t_s); };
  std::vector<std::unique_ptr<core::TactileWarning>> tactile;
  std::vector<std::unique_ptr<core::VirtualClockRuntime>> runtimes;
  for (std::size_t m = 0; m < methods; ++m) {
    tactile.push_back(std::make_unique<core::TactileWarning>(o.protocol.tactile));
    runtimes.push_back(std::make_unique<core::VirtualClockRuntime>(
        std::vector<core::WarningModule*>{tactile.back().get()}, o.timing, o.pipeline.cph,
        pose_at));
  }
  // per method its state over this (scene, seed) run (adaptive's floor), fed the frames in order
  std::vector<core::MethodState> states(methods);
  std::vector<TruthSample> truth_series;
  // where the walkable floor ends, from the scene's geometry (issue 14), and per method the
  // frames' hazards against it
  const HazardMap hazard_map(scene, HazardTruthOf(scene, o));
  std::vector<std::vector<HazardSample>> hazards(methods);
  double end_s = 0;
  for (int i = 0; i < frames; ++i) {
    // render once, then the truth the methods are scored against
    const renderer::SimFrame f = sim.Frame(i);
    const core::SensorFrame true_pose = TruePoseOf(f);
    const FrameTruth truth =
        MakeFrameTruth(true_pose, f.truth, rays, profile.max_range_m, o.pipeline.cph, o.protocol,
                       UserFloorZ(hazard_map, true_pose));
    truth_series.push_back({f.frame.timestamp_s, truth.asks_warning, truth.front_m});
    const auto [hazard_truth, hazard_lenient] = TrueHazardsOf(hazard_map, f, truth, o);
    end_s = f.frame.timestamp_s + kPeriodS;
    for (std::size_t m = 0; m < methods; ++m) {
      // the device pipeline, scored
      const core::FrameResult r = core::RunPipeline(f.frame, params[m], &states[m]);
      const FrameScore score = ScoreFrame(r, truth, o.pipeline.cph, o.protocol);
      u.counts[m].Add(score.counts);
      u.series[m].push_back(MetricsOf(score.counts).floor_iou);
      if (TimesTheStages(o.methods[m])) u.stages.Add(r);
      TrackWorst(score, truth, r, seed, i, worst[m]);
      hazards[m].push_back({hazard_truth, hazard_lenient, r.hazard});
      // the frame reaches the device's runtime at its timestamp
      runtimes[m]->Publish(f.frame.timestamp_s, f.frame.points.size(), core::WarningInputOf(r),
                           f.frame.has_pose);
    }
  }
  // the warnings as the device would have given them, until the next frame would come
  for (std::size_t m = 0; m < methods; ++m) {
    runtimes[m]->AdvanceTo(end_s);
    u.counts[m].timing =
        TimingCountsOf(truth_series, tactile[m]->Changes(), runtimes[m]->Stats().frames_dropped,
                       o.protocol.tactile.distance_m, ApproachOf(o.timing));
    u.counts[m].hazard = HazardCountsOf(hazards[m], o.protocol.hazard);
  }
  // the worst frames' pictures
  for (std::size_t m = 0; m < methods; ++m) {
    DrawWorst(scene.name, o.methods[m], hooks, worst[m], u.pictures);
    u.worst.push_back(worst[m].frame);
  }
  return u;
}

// The units of this shard: (scene, seed) in sweep order, every shard_count-th from shard_index.
std::vector<Unit> ShardUnits(int scenes, const EvalOptions& o) {
  std::vector<Unit> units;
  for (int s = 0; s < scenes; ++s)
    for (int j = 0; j < o.seeds; ++j) {
      const int id = s * o.seeds + j;
      if (id % o.shard_count == o.shard_index) units.push_back({s, o.seed + j});
    }
  return units;
}

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

void PrintProgress(const std::string& scene, std::uint64_t seed, const UnitResult& u, double unit_s,
                   std::size_t finished, std::size_t units, double total_s) {
  const long long frames = u.counts.empty() ? 0 : u.counts.front().frames;
  std::fprintf(stderr, "eval: %-16s seed %llu: %4lld frames in %5.1f s  (%zu/%zu, %.0f s)\n",
               scene.c_str(), static_cast<unsigned long long>(seed), frames, unit_s, finished,
               units, total_s);
}

// Runs the units on `jobs` threads; results land at their unit's index, whatever the thread.
std::vector<UnitResult> RunUnits(const std::vector<scenes::Scene>& scenes,
                                 const std::vector<Unit>& units, const EvalOptions& o,
                                 const PictureHooks& hooks, int jobs) {
  std::vector<UnitResult> results(units.size());
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> done{0};
  std::mutex mutex;
  std::exception_ptr failure;
  const auto start = Clock::now();
  auto work = [&] {
    for (std::size_t k = next++; k < units.size(); k = next++) {
      try {
        const auto unit_start = Clock::now();
        results[k] = RunUnit(scenes[units[k].scene], units[k].seed, o, hooks);
        // progress on stderr, one line per unit
        const std::size_t finished = ++done;
        if (!o.progress) continue;
        std::lock_guard lock(mutex);
        PrintProgress(scenes[units[k].scene].name, units[k].seed, results[k], Seconds(unit_start),
                      finished, units.size(), Seconds(start));
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
        next = units.size();  // stop handing out work
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < jobs; ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  return results;
}

// Pools the units of each scene (ascending seed) into its scene report.
std::vector<SceneReport> PoolScenes(const std::vector<scenes::Scene>& scenes,
                                    const std::vector<Unit>& units,
                                    std::vector<UnitResult>& results, const EvalOptions& o,
                                    std::vector<Picture>& pictures) {
  std::vector<SceneReport> out;
  for (int s = 0; s < static_cast<int>(scenes.size()); ++s) {
    SceneReport report;
    report.scene = scenes[s].name;
    report.methods.resize(o.methods.size());
    for (std::size_t m = 0; m < o.methods.size(); ++m) report.methods[m].method = o.methods[m];
    std::vector<Picture> candidates;
    for (std::size_t k = 0; k < units.size(); ++k) {
      if (units[k].scene != s) continue;
      UnitResult& u = results[k];
      report.seeds.push_back(units[k].seed);
      if (report.series.empty()) report.stages = Medians(u.stages);
      report.series.push_back({units[k].seed, std::move(u.series)});
      for (std::size_t m = 0; m < o.methods.size(); ++m) {
        MethodResult& mr = report.methods[m];
        mr.counts.Add(u.counts[m]);
        if (u.worst[m] && (!mr.worst || WorseThan(*u.worst[m], *mr.worst))) mr.worst = u.worst[m];
      }
      for (Picture& p : u.pictures) candidates.push_back(std::move(p));
    }
    if (report.seeds.empty()) continue;
    // only the pictures of the frames that stayed the worst
    for (Picture& p : candidates)
      if (std::any_of(report.methods.begin(), report.methods.end(), [&p](const MethodResult& mr) {
            return mr.worst &&
                   (p.path == mr.worst->overlay_png || p.path == mr.worst->vdisparity_png);
          }))
        pictures.push_back(std::move(p));
    out.push_back(std::move(report));
  }
  return out;
}

// Scene names key the report: each scene once.
void CheckSceneNames(const std::vector<scenes::Scene>& scenes) {
  std::set<std::string> names;
  for (const scenes::Scene& s : scenes)
    if (!names.insert(s.name).second)
      throw std::invalid_argument("scene " + s.name + " named twice (scene names key the report)");
}

}  // namespace

bool EvalOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (methods.empty()) return fail("methods: at least one method");
  for (std::size_t i = 0; i < methods.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (methods[i] == methods[j])
        return fail("methods: " + MethodKey(methods[i]) + " named twice");
  if (frames < 0) return fail("frames must not be negative");
  if (!sensor_effect_off.empty()) {
    const std::vector<std::string> effects = renderer::SensorEffectNames();
    if (std::find(effects.begin(), effects.end(), sensor_effect_off) == effects.end())
      return fail("sensor_effect_off: unknown effect '" + sensor_effect_off + "'");
  }
  if (seeds < 1) return fail("seeds must be at least 1");
  // seed, seed + 1, ... never wrap past 2^64 - 1 to seed 0
  if (const std::string why = input::SeedSpanProblem(seed, seeds); !why.empty())
    return fail("seeds: " + why);
  if (jobs < 0) return fail("jobs must not be negative");
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count)
    return fail("shard must be i/N with 0 <= i < N");
  std::string why;
  if (!protocol.IsValid(&why)) return fail("protocol: " + why);
  if (!timing.IsValid(&why)) return fail(why);
  return true;
}

std::vector<scenes::Scene> LoadScenes(const std::vector<std::string>& names) {
  std::vector<scenes::Scene> out;
  if (names.empty())
    for (const scenes::LibraryEntry& e : scenes::ListLibrary())
      out.push_back(scenes::LoadSceneFile(e.path));
  for (const std::string& name : names) out.push_back(scenes::LoadScene(name));
  return out;
}

renderer::SensorProfile ProfileOf(const scenes::Scene& scene, const EvalOptions& o) {
  renderer::SensorProfile profile = renderer::LoadSensorProfile(scene, o.sensor);
  if (!o.sensor_effect_off.empty()) profile = renderer::WithoutEffect(profile, o.sensor_effect_off);
  return profile;
}

core::LineSearchParams LineSearchFor(const renderer::SensorProfile& profile,
                                     core::LineSearchParams base) {
  // Eq. 3.1 as calibrated for this camera (`vwc calibrate`, §3.1)
  base.k = profile.hough_k;
  base.d_deg = profile.hough_d_deg;
  return base;
}

nlohmann::json SweepParams(const std::vector<scenes::Scene>& scenes, const EvalOptions& o) {
  // the pipeline's parameters; the method varies, k and d are per sensor below
  nlohmann::json pipeline = ToJson(o.pipeline);
  pipeline.erase("method");
  pipeline["line"].erase("k");
  pipeline["line"].erase("d_deg");
  pipeline["line"]["eq_3_1"] =
      "k, d_deg per scene from its sensor: sensors.<name>.hough_k, hough_d_deg";
  nlohmann::json sensors = nlohmann::json::object();
  for (const scenes::Scene& s : scenes) {
    const renderer::SensorProfile profile = ProfileOf(s, o);
    if (!sensors.contains(profile.name)) sensors[profile.name] = ToJson(profile);
  }
  nlohmann::json simulator = {{"noise", o.noise}, {"period_s", kPeriodS}};
  if (!o.sensor.empty()) simulator["sensor"] = o.sensor;
  if (!o.sensor_effect_off.empty()) simulator["sensor_effect_off"] = o.sensor_effect_off;
  return {{"pipeline", pipeline},
          {"tactile", ToJson(o.protocol.tactile)},
          {"simulator", simulator},
          {"timing", ToJson(o.timing)},
          {"sensors", sensors}};
}

EvalOutput RunEvaluation(const std::vector<scenes::Scene>& scenes, const EvalOptions& o,
                         const PictureHooks& hooks) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("eval options: " + why);
  CheckSceneNames(scenes);
  const auto start = Clock::now();
  EvalOutput out;
  Report& report = out.report;
  report.protocol = o.protocol;
  report.params = SweepParams(scenes, o);
  report.timing_profile = o.timing.name;
  report.seed = o.seed, report.seeds = o.seeds, report.frames_limit = o.frames;
  report.methods = o.methods;
  for (const scenes::Scene& s : scenes) report.scene_order.push_back(s.name);
  // this shard's (scene, seed) units, on the threads
  const std::vector<Unit> units = ShardUnits(static_cast<int>(scenes.size()), o);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs =
      std::max(1, std::min<int>(o.jobs > 0 ? o.jobs : cores, static_cast<int>(units.size())));
  std::vector<UnitResult> results = RunUnits(scenes, units, o, hooks, jobs);
  report.scenes = PoolScenes(scenes, units, results, o, out.pictures);
  // how the run went
  report.run.jobs = jobs;
  report.run.shard = std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count);
  report.run.wall_s = Seconds(start);
  report.run.peak_rss_mb = PeakRssMb();
  return out;
}

core::SensorFrame TruePoseOf(const renderer::SimFrame& f) {
  core::SensorFrame frame;
  frame.timestamp_s = f.frame.timestamp_s;
  frame.T_world_device = f.pose.T_world_device.matrix();
  frame.has_pose = f.frame.has_pose;
  frame.gravity_camera = f.pose.T_world_camera.linear().transpose() *
                         Eigen::Vector3d(0, 0, -f.frame.gravity_camera.norm());
  frame.intrinsics = f.frame.intrinsics;
  frame.display_rotation = f.frame.display_rotation;
  return frame;
}

}  // namespace vwc::eval
