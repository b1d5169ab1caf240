// The device behind the window (`vwc sim`): a scene played through the simulated sensor
// (renderer::Simulator), the pipeline (core::RunPipeline) and the §3.4 runtime on the virtual
// clock with the timing profile (core::VirtualClockRuntime: the tactile and acoustic modules),
// scored against the truth (eval/metrics), on a thread of its own. Each frame becomes a FrameView
// and a new Snapshot, swapped in under a mutex; the UI thread only reads the latest.
//
//   device thread: pose (trajectory, or the walk) -> Simulator::Frame -> RunPipeline
//     -> runtime.Publish -> ScoreFrame -> FrameView -> Snapshot (swap)
//
// Paced by the wall clock at the chosen speed, or (headless) manual: frames run only when
// AdvanceFrames asks, so the same script gives the same frames.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/parameters.h"
#include "core/pipeline.h"
#include "renderer/sensor_profile.h"
#include "scenes/scene.h"
#include "sim/engine/host.h"

namespace vwc::sim {
class FrameSource;  // sim/io/frame_source.h
class RadarSink;    // sim/audio/audio_sink.h
}  // namespace vwc::sim

namespace vwc::sim::window {

struct EngineOptions {
  std::string scene;       // library name or scene file
  std::string frames_dir;  // a folder written by `vwc render`, played instead of a scene
  std::string method{core::MethodName(core::DefaultMethod())};
  std::string window_mode;          // thesis | geometric; empty: the camera's own
  std::string timing = "phab2pro";  // core::TimingProfileByName
  std::uint64_t seed = 1;
  bool noise = true;
  bool manual = false;         // headless: frames run only in AdvanceFrames
  bool audio = true;           // live HRTF radar to the default output device (never when manual)
  RadarSink* sound = nullptr;  // tests: the radar and the buzz into this sink (a loopback
                               // device) on every frame, manual too; not owned
};

// The pipeline's fields as Snapshot::params lists them (name, default, range, comment), with
// their values in `params`: the registry's window fields (core/parameters.h).
std::vector<ParamValue> ParamTable(const core::PipelineParams& params,
                                   const core::PipelineParams& defaults);
// Sets the field `name` of `params` as every edit of the window does: nullopt for a name the
// window does not edit; else "" when set, or core::ValueProblem's refusal naming the field (the
// message a params file and `--set` give). The names before issue 25 ("ground.line.canny_low")
// are taken for the registry's ("line.canny_low").
std::optional<std::string> SetParamField(core::PipelineParams& params, const std::string& name,
                                         double value);

// The sensor profile's fields the same way (names "sensor.noise.dropout_amplitude", ...).
std::vector<ParamValue> SensorParamTable(const renderer::SensorProfile& profile,
                                         const renderer::SensorProfile& defaults);
std::optional<std::string> SetSensorField(renderer::SensorProfile& profile, const std::string& name,
                                          double value);

// The registry's description of the window field `name` (pipeline or sensor), or null.
const core::ParamInfo* FindWindowParam(const std::string& name);

// FNV-1a over what a frame delivers (its points, pose, gravity and camera): the same frame, the
// same number; for the tests to compare the window's frames with the simulator's.
std::uint64_t FrameHash(const core::SensorFrame& frame);

// A recorded walk as a scene file: `scene`'s own file (or its objects as built) with the
// trajectory replaced by one keyframe per frame, duration_s = frames * period_s.
std::string WalkSceneYaml(const scenes::Scene& scene,
                          const std::vector<scenes::DeviceKeyframe>& keyframes, double period_s);

class Engine final : public Host {
 public:
  // Loads the scene (throws scenes::SceneError) and starts the device thread.
  explicit Engine(EngineOptions options);
  ~Engine() override;
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  std::shared_ptr<const Snapshot> Latest() const override;
  void SetPlaying(bool playing) override;
  void SetSpeed(double speed) override;
  void StepFrame() override;
  void Restart() override;
  void AdvanceFrames(int frames) override;
  std::vector<std::string> LibraryScenes() const override;
  void OpenScene(const std::string& name_or_path) override;
  void SetMethod(const std::string& name) override;
  void SetWindowMode(const std::string& name) override;
  void SetTiming(const std::string& name) override;
  void SetSeed(std::uint64_t seed) override;
  void SetNoise(bool on) override;
  void SetBuzz(bool on) override;
  bool SetParam(const std::string& name, double value) override;
  void ResetParams() override;
  void SetWalking(bool on) override;
  void SetWalkInput(const WalkInput& input) override;
  void SetWalkHeight(double height_m) override;
  std::string RecordWalk(const std::string& path) override;
  void SetAudio(bool muted, double volume) override;
  std::string WritePng(const std::string& path, int width_px, int height_px,
                       const std::vector<std::uint8_t>& rgb) override;
  std::string WriteText(const std::string& path, const std::string& text) override;

 private:
  struct Device;  // what lives on the device thread only (simulator, runtime, sinks)
  struct Controls {
    bool playing = true;
    double speed = 1;
    int steps = 0;        // frames asked for by StepFrame / AdvanceFrames
    bool restart = true;  // rebuild the device at the next frame (also the first)
    std::string scene;
    bool frames = false;  // playing the frames folder (EngineOptions::frames_dir), not the scene
    std::string method, window_mode, timing;
    std::uint64_t seed = 1;
    bool noise = true;
    bool muted = false;
    double volume = 1;
    bool buzz = false;  // the vibrator heard as a buzz (off by default)
    bool walking = false;
    WalkInput walk;
    double walk_height_m = 0;        // > 0: set by the slider
    core::PipelineParams overrides;  // the fields set by hand, over the method's defaults
    std::vector<std::string> set_fields;
    renderer::SensorProfile sensor_overrides;  // the same for the sensor, over the scene's
    std::vector<std::string> sensor_set_fields;
    int sensor_serial = 0;  // counts the sensor's changes
    std::string message;    // the last error, shown until the next scene opens
  };

  struct DeviceFrame;  // what one device frame made (sensor frame, truth, result, score)
  struct Pace;         // the device thread's pace at the chosen speed

  // The device thread: waits for a frame to be due, runs it, publishes it; until stopped.
  void Run();
  // Under `lock`: until a frame is due (the pace, a step, a restart, a headless request); false
  // when the engine stops.
  bool WaitForFrame(std::unique_lock<std::mutex>& lock, Pace& pace);
  // One device frame with the controls as they are now, in steps: the device as the controls
  // ask, then the frame.
  void ProcessFrame(const Controls& c);
  bool RebuildDevice(const Controls& c);  // a new scene or a restart: true when rebuilt
  void ConfigureSensor(const Controls& c, bool restart);           // the profile and the simulator
  void ConfigureWarnings(const Controls& c, bool restart);         // the modules on the runtime
  void ConfigureParams(const Controls& c, bool restart);           // the method's and the hand-set
  void ConfigureAudio(const Controls& c);                          // the live radar, the sink
  void RunFrame(const Controls& c);                                // steps 1-6 of a frame
  scenes::DeviceKeyframe NextPose(const Controls& c, double t_s);  // the trajectory, or the walk
  void RunWarnings(const Controls& c, const DeviceFrame& f);       // the runtime, the buzz
  std::shared_ptr<const FrameView> ViewOf(const DeviceFrame& f) const;  // what the panels show
  void Remember(std::shared_ptr<const FrameView> v, const DeviceFrame& f,
                const scenes::DeviceKeyframe& pose);  // the run's history
  void Publish(const Controls& c);
  EngineStatus StatusOf(const Controls& c) const;

  EngineOptions options_;
  std::unique_ptr<Device> device_;  // the device thread's

  mutable std::mutex mutex_;
  std::condition_variable wake_cv_;
  std::condition_variable done_cv_;
  Controls controls_;
  bool stop_ = false;
  int pending_ = 0;  // headless: frames still to run
  std::shared_ptr<const Snapshot> latest_;
  std::vector<scenes::DeviceKeyframe> history_;  // every frame's pose since the start
  std::shared_ptr<const scenes::Scene> scene_;   // the scene as loaded (for RecordWalk)
  renderer::SensorProfile base_profile_;         // the scene's, for checking the sensor's fields
  std::shared_ptr<FrameSource> frames_;          // the frames folder, when one was opened
  std::shared_ptr<const scenes::Scene> frames_scene_;     // its stand-in: a scene of nothing
  std::shared_ptr<const SceneGeometry> frames_geometry_;  // its footprint: the path +- 1 m

  std::thread thread_;  // last: starts when everything above is built
};

}  // namespace vwc::sim::window
