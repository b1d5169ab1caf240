// The device's runtime of §3.4 on a deterministic virtual clock: a discrete-event simulation of
// the Point Cloud Provider, the Ground Detection worker and the Warning worker (core/runtime.h),
// with the stage times of a TimingProfile instead of threads and a wall clock.
//
//   frame i published at its timestamp -> the provider keeps it as the latest
//   ground worker, when idle: takes the latest frame, busy for GroundTimeS(points);
//     frames published meanwhile overwrite each other (only the newest is taken: dropped frames)
//   warning worker polls at n * poll_interval_s: a result newer than the last handled ->
//     busy for CphTimeS(obstacle points), then every WarningModule at the end of the cycle, with
//     the newest pose at that time (§4.3.5); a poll due while a cycle runs is skipped. (The
//     threaded WarningWorker waits poll_interval_s after each cycle instead, so its polls drift
//     by the cycle times, at most one CPH time per cycle, under 35 ms.)
//
// The `zero` profile runs the LockstepDriver's path (every frame, at its capture time, with its
// capture pose), so it gives today's results byte for byte.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/polar_histogram.h"
#include "core/runtime.h"
#include "core/warnings.h"

namespace vwc::core {

// How long the device's stages take, in simulated seconds: t = fixed + per point * points.
struct TimingProfile {
  std::string name = "zero";
  double frame_period_s = 0.2;    // the provider publishes at 5 FPS (§3.1); the frames'
                                  // timestamps drive the clock, this records the rate
  double ground_fixed_s = 0;      // ground stage time per frame (Table 5.1 "complete")
  double ground_per_point_s = 0;  // and per input point (valid return)
  double cph_fixed_s = 0;         // CPH time per warning cycle (Table 5.2)
  double cph_per_point_s = 0;     // and per obstacle point
  double poll_interval_s = 0.05;  // the Warning worker's poll (WarningWorkerParams, §3.4)

  // All stage times 0: the lockstep behaviour.
  bool IsZero() const;
  double GroundTimeS(std::size_t input_points) const;
  double CphTimeS(std::size_t obstacle_points) const;
  bool IsValid(std::string* error) const;
};

// The Lenovo Phab 2 Pro as measured in the thesis (Tables 5.1, 5.2).
TimingProfile Phab2ProTiming();
// This workbench's desktop, measured with `vwc bench`.
TimingProfile DesktopTiming();
// No stage takes time: today's LockstepDriver.
TimingProfile ZeroTiming();
// phab2pro, desktop or zero; empty for another name.
std::optional<TimingProfile> TimingProfileByName(std::string_view name);
std::vector<std::string> TimingProfileNames();  // in that order

// T_world_device as the device reports it at time t_s (Tango's newest pose, §4.3.5).
using PoseAt = std::function<Eigen::Matrix4d(double t_s)>;

// The device state at `time_s` from a pose T_world_device: heading and rotation in the
// translated OpenGL world, as DeviceStateOf makes them from a frame with a pose (§3.3.2).
DeviceState DeviceStateAt(double time_s, const Eigen::Matrix4d& T_world_device);

// What the virtual clock did so far.
struct VirtualClockStats {
  std::int64_t frames_published = 0;
  std::int64_t frames_processed = 0;  // taken by the ground worker
  std::int64_t frames_dropped = 0;    // overwritten by a newer frame before the worker took them
  std::int64_t warning_cycles = 0;    // delivered cycles, each called every module
};

// What the warning worker needs of a frame's pipeline result, to Publish it when the frame was
// run already (for its scores): the obstacle cloud (a copy) and the device state.
GroundStageResult WarningInputOf(const FrameResult& result);

// The §3.4 runtime on the virtual clock. Feed the frames in time order with Publish (the ground
// stage's result precomputed: the clock decides whether and when the worker would have made
// it), then AdvanceTo the end. Events at the same instant run in this order: the frame is
// published, the ground worker finishes (and takes the newest frame), a warning cycle ends, the
// warning worker polls. The modules are not owned. Deterministic: no threads, no wall clock.
class VirtualClockRuntime {
 public:
  // pose_at empty (or a frame without pose): the modules get the capture pose at the cycle's
  // end time.
  VirtualClockRuntime(std::vector<WarningModule*> modules, TimingProfile profile,
                      PolarHistogramParams cph = {}, PoseAt pose_at = {});

  // Frame published at timestamp_s with input_points valid returns; `result` is what the
  // ground stage makes of it (device.time_s = timestamp_s). Runs every event before it first.
  // Timestamps must not decrease.
  void Publish(double timestamp_s, std::size_t input_points, GroundStageResult result,
               bool has_pose = true);
  // Runs every event up to and including t_s.
  void AdvanceTo(double t_s);

  VirtualClockStats Stats() const { return stats_; }
  const TimingProfile& Profile() const { return profile_; }

 private:
  struct Frame {
    std::uint64_t sequence = 0;
    double timestamp_s = 0;
    std::size_t input_points = 0;
    bool has_pose = true;
    GroundStageResult result;
  };
  struct Cycle {
    double end_s = 0;
    Frame frame;  // the snapshot the cycle works on
  };

  // The next event of each kind (+inf: none).
  double GroundDoneS() const;
  double CycleEndS() const;
  double NextPollS() const;
  // One step of each kind.
  void FinishGround();
  void StartGround(double t_s);
  void EndCycle();
  void Poll();
  // Runs the events before t_s (inclusive: also at t_s).
  void RunEvents(double t_s, bool inclusive);

  std::vector<WarningModule*> modules_;
  TimingProfile profile_;
  PoseAt pose_at_;
  ConservativePolarHistogram detector_;
  VirtualClockStats stats_;
  std::uint64_t next_sequence_ = 1;
  std::optional<Frame> latest_;       // published, not taken by the ground worker yet
  std::optional<Frame> in_progress_;  // the ground worker's frame
  double ground_done_s_ = 0;          // when in_progress_ is finished
  std::optional<Frame> result_;       // the ground worker's newest result, visible to polls
  std::optional<Cycle> cycle_;        // the warning worker's cycle in progress
  std::uint64_t last_handled_ = 0;    // the frame of the last warning cycle
  std::int64_t next_poll_ = 0;        // polls at next_poll_ * poll_interval_s
};

}  // namespace vwc::core
