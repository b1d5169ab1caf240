#include "core/virtual_clock_runtime.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/frames.h"

namespace vwc::core {

namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();

}  // namespace

// --- profiles -------------------------------------------------------------------------------

bool TimingProfile::IsZero() const {
  return ground_fixed_s == 0 && ground_per_point_s == 0 && cph_fixed_s == 0 && cph_per_point_s == 0;
}

double TimingProfile::GroundTimeS(std::size_t input_points) const {
  return ground_fixed_s + ground_per_point_s * static_cast<double>(input_points);
}

double TimingProfile::CphTimeS(std::size_t obstacle_points) const {
  return cph_fixed_s + cph_per_point_s * static_cast<double>(obstacle_points);
}

bool TimingProfile::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = "timing profile " + name + ": " + what;
    return false;
  };
  if (!(frame_period_s > 0)) return fail("frame_period_s must be positive");
  for (double x : {ground_fixed_s, ground_per_point_s, cph_fixed_s, cph_per_point_s})
    if (!(x >= 0) || !std::isfinite(x)) return fail("stage times must be finite and >= 0");
  if (!IsZero() && !(poll_interval_s > 0)) return fail("poll_interval_s must be positive");
  return true;
}

TimingProfile Phab2ProTiming() {
  TimingProfile p;
  p.name = "phab2pro";
  // Table 5.1 "complete": 0.141702, 0.142561, 0.143157, 0.142376 s for 13621, 12869, 12190,
  // 11909 points: flat within 1.5 ms over the range, so the mean of the four, 0.142449 s
  p.ground_fixed_s = 0.142449;
  p.ground_per_point_s = 0;
  // Table 5.2: least squares t = a + b n over (6366, 0.012183), (4531, 0.010480),
  // (16377, 0.018828), (2702, 0.009527): a = 7.6121 ms, b = 0.68620 us per obstacle point
  // (residuals within 0.25 ms; tests/core/virtual_clock_runtime_test.cpp recomputes the fit)
  p.cph_fixed_s = 0.0076121363;
  p.cph_per_point_s = 6.8619745e-7;
  // §3.4 polls "at set intervals", no value: WarningWorkerParams's default
  p.poll_interval_s = WarningWorkerParams{}.poll_interval_s;
  return p;
}

TimingProfile DesktopTiming() {
  TimingProfile p;
  p.name = "desktop";
  // `build/vwc bench --json` (Release; office_clutter, 50 frames x 5 runs, 12621 points per
  // frame) on the shared 2-core machine, 2026-12-16, four runs at load ~3: "complete" (ground
  // detection, combined) 2.082, 1.624, 1.670, 1.941 ms, "cph" 0.103, 0.073, 0.078, 0.096 ms per
  // frame; the medians of the four, 1.805 ms and 0.087 ms. (A fifth run with a compile beside it
  // gave 10.3 ms and 0.14 ms: the machine's load moves these a lot.) One scene, so no per-point
  // terms (a fixed time each).
  p.ground_fixed_s = 0.001805;
  p.cph_fixed_s = 0.000087;
  p.poll_interval_s = WarningWorkerParams{}.poll_interval_s;
  return p;
}

TimingProfile ZeroTiming() {
  TimingProfile p;
  p.name = "zero";
  return p;
}

std::optional<TimingProfile> TimingProfileByName(std::string_view name) {
  if (name == "phab2pro") return Phab2ProTiming();
  if (name == "desktop") return DesktopTiming();
  if (name == "zero") return ZeroTiming();
  return std::nullopt;
}

std::vector<std::string> TimingProfileNames() { return {"phab2pro", "desktop", "zero"}; }

DeviceState DeviceStateAt(double time_s, const Eigen::Matrix4d& T_world_device) {
  // the pose keeps the world heading; the rotation only: "eliminating the translational
  // component" (§4.3.5)
  return DeviceStateOf(time_s, RotationGlCamera(T_world_device));
}

// --- the runtime ------------------------------------------------------------------------------

VirtualClockRuntime::VirtualClockRuntime(std::vector<WarningModule*> modules, TimingProfile profile,
                                         PolarHistogramParams cph, PoseAt pose_at)
    : modules_(std::move(modules)),
      profile_(std::move(profile)),
      pose_at_(std::move(pose_at)),
      detector_(cph) {}

void VirtualClockRuntime::Publish(double timestamp_s, std::size_t input_points,
                                  GroundStageResult result, bool has_pose) {
  ++stats_.frames_published;
  // zero: the LockstepDriver's path, every frame at once with its capture pose
  if (profile_.IsZero()) {
    ++stats_.frames_processed, ++stats_.warning_cycles;
    RunWarningStage(detector_, std::move(result.ground.obstacles_gl), result.device, result.hazard,
                    modules_);
    return;
  }
  // everything before the frame arrives
  RunEvents(timestamp_s, false);
  // onPointCloudAvailable: the frame becomes the latest; an untaken one is lost (Listing 3.3)
  if (latest_) ++stats_.frames_dropped;
  latest_ = Frame{next_sequence_++, timestamp_s, input_points, has_pose, std::move(result)};
  // an idle worker wakes and takes it now (Listing 3.4)
  if (!in_progress_) StartGround(timestamp_s);
}

void VirtualClockRuntime::AdvanceTo(double t_s) {
  if (!profile_.IsZero()) RunEvents(t_s, true);
}

double VirtualClockRuntime::GroundDoneS() const { return in_progress_ ? ground_done_s_ : kNever; }

double VirtualClockRuntime::CycleEndS() const { return cycle_ ? cycle_->end_s : kNever; }

double VirtualClockRuntime::NextPollS() const {
  return static_cast<double>(next_poll_) * profile_.poll_interval_s;
}

void VirtualClockRuntime::StartGround(double t_s) {
  // GroundDetectionWorker::Run: the latest frame, busy for the stage time
  in_progress_ = std::move(latest_);
  latest_.reset();
  ground_done_s_ = t_s + profile_.GroundTimeS(in_progress_->input_points);
  ++stats_.frames_processed;
}

void VirtualClockRuntime::FinishGround() {
  // the result is swapped in, visible to the next poll (GroundDetectionWorker::Process)
  const double t_s = ground_done_s_;
  result_ = std::move(in_progress_);
  in_progress_.reset();
  // frames published while busy: only the newest is taken, at once
  if (latest_) StartGround(t_s);
}

void VirtualClockRuntime::Poll() {
  const double t_s = NextPollS();
  ++next_poll_;
  // a cycle in progress: this poll does not happen (the worker is not waiting)
  if (cycle_) return;
  // SnapshotNewerThan: a deep copy of a result newer than the last handled
  if (!result_ || result_->sequence <= last_handled_) return;
  last_handled_ = result_->sequence;
  cycle_ = Cycle{t_s + profile_.CphTimeS(result_->result.ground.obstacles_gl.size()), *result_};
}

void VirtualClockRuntime::EndCycle() {
  Frame& frame = cycle_->frame;
  // the device state at the end of the cycle: the newest pose then (§4.3.5)
  DeviceState device = frame.result.device;
  if (pose_at_ && frame.has_pose)
    device = DeviceStateAt(cycle_->end_s, pose_at_(cycle_->end_s));
  else
    device.time_s = cycle_->end_s;
  // the CPH of the capture's obstacles (translated OpenGL world of the capture), then each
  // module (§3.4.3)
  RunWarningStage(detector_, std::move(frame.result.ground.obstacles_gl), device,
                  frame.result.hazard, modules_);
  ++stats_.warning_cycles;
  cycle_.reset();
}

void VirtualClockRuntime::RunEvents(double t_s, bool inclusive) {
  auto due = [&](double event_s) { return inclusive ? event_s <= t_s : event_s < t_s; };
  for (;;) {
    // the earliest event; at the same instant: ground, cycle end, poll
    const double ground_s = GroundDoneS(), cycle_s = CycleEndS(), poll_s = NextPollS();
    const double next_s = std::min({ground_s, cycle_s, poll_s});
    if (!due(next_s)) return;
    if (ground_s == next_s)
      FinishGround();
    else if (cycle_s == next_s)
      EndCycle();
    else
      Poll();
  }
}

GroundStageResult WarningInputOf(const FrameResult& result) {
  GroundStageResult input;
  input.ground.obstacles_gl = result.ground.obstacles_gl;
  input.device = result.device;
  input.hazard = result.hazard;
  return input;
}

}  // namespace vwc::core
