// The device's process architecture (§3.4, §4.3.2, Fig. 3.6-3.9, Listings 3.3-3.5): the Point
// Cloud Provider, the Ground Detection worker and the Warning worker, each of the workers on its
// own thread; and the LockstepDriver, which runs the same stage code synchronously for batch work.
//
//   provider.Publish(frame) -> subscriber callbacks (store + notify only)
//     -> GroundDetectionWorker thread: latest frame -> GroundStage -> deep-copied result
//       <- WarningWorker thread polls every poll_interval_s: new result -> CPH -> each module
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "core/ground_detection.h"
#include "core/hazard.h"
#include "core/pipeline.h"
#include "core/polar_histogram.h"
#include "core/sensor_frame.h"
#include "core/stage_timer.h"
#include "core/warnings.h"

namespace vwc::core {

// --- the stages -----------------------------------------------------------------------------

// What the ground stage makes of one frame: the floor/obstacle split, and where the device looks.
struct GroundStageResult {
  GroundDetectionResult ground;  // obstacles_gl in the translated OpenGL world frame
  DeviceState device;            // time_s = the frame's timestamp
  Hazard hazard;                 // where the floor ahead ends (core/hazard.h), beyond the thesis
  FloorProfile floor_profile;    // the floor profile the hazard was read from
  double hazard_ms = 0;          // wall-clock time of DetectHazard
};

// The ground stage as the runtime calls it; injected, so the runtime runs with any detector.
using GroundStage = std::function<GroundStageResult(const SensorFrame&)>;

// The thesis' ground stage: DetectGround, then DeviceStateOf (core/pipeline.h), then the floor's
// end ahead (DetectHazard, beyond the thesis, with `hazard`). Inline, so that
// only the code that uses it links the detector. The stage owns the state that the method keeps
// between frames (core/method.h: adaptive's floor tracker), or uses the caller's `state` (not
// owned; it must outlive the stage). Copies of a stage share its state: one stage, one frame
// sequence.
inline GroundStage DetectGroundStage(GroundDetectionParams params = {},
                                     MethodState* state = nullptr, HazardParams hazard = {}) {
  std::shared_ptr<MethodState> owned = state ? nullptr : std::make_shared<MethodState>();
  return [params, owned, state, hazard](const SensorFrame& frame) {
    GroundStageResult out;
    // floor and obstacles (§3.2), with the floor tracked from the previous frames
    out.ground = DetectGround(frame, params, state ? state : owned.get());
    // the device's heading and rotation, translation removed (§3.3.2)
    out.device = DeviceStateOf(frame, out.ground.R_gl_camera);
    // where the floor plane ends ahead: drop-offs and stairs (§6.2's future work)
    const auto start = StageClock::now();
    out.hazard = DetectHazard(frame, out.ground, hazard, &out.floor_profile);
    out.hazard_ms = MsSince(start);
    return out;
  };
}

// Listing 3.5: the object detector interface. SetPointCloud and SetMVP take the lock; an
// implementation must hold it in GetObstacleCentroids.
class ObjectDetector {
 public:
  virtual ~ObjectDetector() = default;
  virtual std::vector<Eigen::Vector4f> GetObstacleCentroids() = 0;
  // the obstacle cloud to process (a deep copy: the detector owns it)
  virtual void SetPointCloud(std::vector<Eigen::Vector3f> obstacles);
  // a rigid transform applied to every point first (Tango's column-major float[16]); identity
  // when the cloud is in the translated OpenGL world frame already
  virtual void SetMVP(const Eigen::Matrix4f& mvp);

 protected:
  std::mutex obstacle_cloud_mutex_;
  std::vector<Eigen::Vector3f> obstacle_cloud_;
  Eigen::Matrix4f mvp_ = Eigen::Matrix4f::Identity();
};

// §4.3.5: the thesis' ObjectDetector, the Conservative Polar Histogram (core/polar_histogram.h).
class ConservativePolarHistogram : public ObjectDetector {
 public:
  explicit ConservativePolarHistogram(PolarHistogramParams params = {}) : params_(params) {}
  std::vector<Eigen::Vector4f> GetObstacleCentroids() override;
  PolarHistogram Compute();  // the whole histogram of the cloud set last

 private:
  PolarHistogramParams params_;
};

struct WarningStageResult {
  PolarHistogram cph;
  double cph_ms = 0;  // wall-clock time of the CPH alone
};

// One warning cycle (§3.4.3): the object detector over the obstacle cloud (translated OpenGL
// world frame), then each warning module in turn with the centroids and the device state, then
// with the frame's hazard (WarningModule::WarnHazard). The Warning worker and the LockstepDriver
// both run this.
WarningStageResult RunWarningStage(ConservativePolarHistogram& detector,
                                   std::vector<Eigen::Vector3f> obstacles_gl,
                                   const DeviceState& device, const Hazard& hazard,
                                   const std::vector<WarningModule*>& modules);

// --- Point Cloud Provider -------------------------------------------------------------------

// A frame as the provider hands it out: shared and immutable, numbered 1, 2, ... as published.
struct PublishedFrame {
  std::shared_ptr<const SensorFrame> frame;  // null before the first frame
  std::uint64_t sequence = 0;                // 0 before the first frame
};

// §3.4.1, Listing 3.3: publish-subscribe. Publish keeps the frame as the latest (Tango's
// TangoSupportPointCloudManager) and then calls every subscriber on the publishing thread. A
// subscriber must only store and notify: processing there would block the sensor, and calling
// Subscribe, Unsubscribe or Publish from it deadlocks. Thread safe.
class PointCloudProvider {
 public:
  using Subscriber = std::function<void()>;
  using SubscriptionId = std::uint64_t;

  SubscriptionId Subscribe(Subscriber subscriber);
  // When this returns the subscriber is not running and is never called again.
  void Unsubscribe(SubscriptionId id);
  // onPointCloudAvailable: store, then notify. Returns the frame's sequence number.
  std::uint64_t Publish(SensorFrame frame);
  PublishedFrame Latest() const;

 private:
  mutable std::mutex latest_mutex_;
  PublishedFrame latest_;
  std::mutex subscribers_mutex_;  // also held while the subscribers run
  std::vector<std::pair<SubscriptionId, Subscriber>> subscribers_;
  SubscriptionId next_id_ = 1;
};

// --- Ground Detection worker ----------------------------------------------------------------

// What the Warning worker polls: deep copies, taken under the worker's lock.
struct GroundSnapshot {
  std::uint64_t sequence = 0;  // the provider's number of the frame, 0 = no result yet
  double timestamp_s = 0;      // the frame's timestamp
  std::vector<Eigen::Vector3f> obstacles_gl;  // translated OpenGL world frame
  DeviceState device;
  Hazard hazard;
};

// §3.4.2, §4.3.2, Listing 3.4: a functor subscribed to the provider. The callback only notifies
// the condition variable; the worker's thread wakes, takes the latest frame (frames published
// while it is busy are skipped, as on the device), runs the ground stage and swaps the result in
// under the lock. The thesis held the lock during processing because its stage wrote into member
// clouds; ours returns a value, so readers never wait for a frame in progress. A stage that
// throws std::exception counts as a failed frame and the worker goes on.
class GroundDetectionWorker {
 public:
  explicit GroundDetectionWorker(PointCloudProvider& provider,
                                 GroundStage stage = DetectGroundStage());
  ~GroundDetectionWorker();  // Stop()
  GroundDetectionWorker(const GroundDetectionWorker&) = delete;
  GroundDetectionWorker& operator=(const GroundDetectionWorker&) = delete;

  // Listing 3.4: the subscriber callback, wakes the thread.
  void operator()();
  // Unsubscribes, wakes the thread and joins it (a frame in progress is finished first).
  // Idempotent; not from a subscriber callback.
  void Stop();

  GroundSnapshot Snapshot() const;
  // The Warning worker's poll: a snapshot only if its frame is newer than `sequence`.
  std::optional<GroundSnapshot> SnapshotNewerThan(std::uint64_t sequence) const;
  // The whole last result (floor labels, v-disparity, ...), e.g. for a display.
  std::optional<GroundStageResult> LatestResult() const;

  std::uint64_t ProcessedFrames() const;
  std::uint64_t FailedFrames() const;
  // Blocks until frame `sequence` or a later one was handled (processed or failed): true, or
  // until the timeout or Stop: false.
  bool WaitForSequence(std::uint64_t sequence, std::chrono::milliseconds timeout) const;

 private:
  void Run();
  void Process(const PublishedFrame& frame);

  PointCloudProvider& provider_;
  GroundStage stage_;
  std::optional<PointCloudProvider::SubscriptionId> subscription_;
  std::mutex stop_mutex_;  // serialises Stop

  std::mutex wake_mutex_;
  std::condition_variable wake_cv_;
  bool pending_ = true;  // a frame may be waiting (also the one published before we subscribed)
  bool stop_ = false;

  mutable std::mutex result_mutex_;
  mutable std::condition_variable result_cv_;
  std::optional<GroundStageResult> result_;
  std::uint64_t result_sequence_ = 0;
  double result_timestamp_s_ = 0;
  std::uint64_t handled_sequence_ = 0;
  std::uint64_t processed_ = 0;
  std::uint64_t failed_ = 0;
  bool stopped_ = false;

  std::thread thread_;  // last: starts when everything above is built
};

// --- Warning worker -------------------------------------------------------------------------

struct WarningWorkerParams {
  double poll_interval_s = 0.05;  // how often the Ground Detection worker is polled (§3.4 "at set
                                  // intervals", not given): a quarter of the 0.2 s frame period
  PolarHistogramParams cph;
};

// §3.4.3, §4.3.2: polls the Ground Detection worker every poll_interval_s; for each new result
// runs one warning cycle (RunWarningStage: the CPH, then each module in turn) on its own thread.
// The modules are not owned and must outlive the worker; they are called from its thread only.
// The worker must be stopped (or destroyed) before the Ground Detection worker it polls.
class WarningWorker {
 public:
  WarningWorker(const GroundDetectionWorker& ground, std::vector<WarningModule*> modules,
                WarningWorkerParams params = {});
  ~WarningWorker();  // Stop()
  WarningWorker(const WarningWorker&) = delete;
  WarningWorker& operator=(const WarningWorker&) = delete;

  // Wakes the thread and joins it (a warning cycle in progress is finished first). Idempotent.
  void Stop();

  std::uint64_t WarningCycles() const;  // delivered warning cycles, each called every module
  std::uint64_t LastSequence() const;   // the frame of the last cycle, 0 = none yet
  // Blocks until a cycle for frame `sequence` or a later one was delivered: true, or until the
  // timeout or Stop: false.
  bool WaitForSequence(std::uint64_t sequence, std::chrono::milliseconds timeout) const;

 private:
  void Run();

  const GroundDetectionWorker& ground_;
  std::vector<WarningModule*> modules_;
  WarningWorkerParams params_;
  ConservativePolarHistogram detector_;  // used by the thread only
  std::mutex stop_mutex_;                // serialises Stop

  mutable std::mutex mutex_;
  std::condition_variable wake_cv_;
  mutable std::condition_variable delivered_cv_;
  bool stop_ = false;
  std::uint64_t cycles_ = 0;
  std::uint64_t last_sequence_ = 0;

  std::thread thread_;  // last: starts when everything above is built
};

// --- lockstep -------------------------------------------------------------------------------

// The deterministic batch driver: each Step runs one frame through the same stage code as the
// threads (the ground stage, then RunWarningStage with every module), synchronously; nothing is
// dropped or polled. The same frames in the same order give the same results and the same
// warnings (only the wall-clock times differ). The modules are not owned.
class LockstepDriver {
 public:
  explicit LockstepDriver(std::vector<WarningModule*> modules,
                          GroundStage stage = DetectGroundStage(), PolarHistogramParams cph = {})
      : modules_(std::move(modules)), stage_(std::move(stage)), detector_(cph) {}

  FrameResult Step(const SensorFrame& frame);

 private:
  std::vector<WarningModule*> modules_;
  GroundStage stage_;
  ConservativePolarHistogram detector_;
};

}  // namespace vwc::core
