// The process architecture (§3.4, §4.3.2): provider, Ground Detection worker, Warning worker and
// the LockstepDriver, with a fake ground stage (every point of the frame is an obstacle already
// in the translated OpenGL world), so that no detector is needed. Every wait is on a condition
// with a generous timeout; no test asserts a duration.
#include "core/runtime.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace vwc::core {
namespace {

using namespace std::chrono_literals;
constexpr auto kTimeout = 10s;  // generous: the workers need microseconds

// Frame n: three points 0.5 + 0.1 (n % 10) m away in bin 48 + n % 12 (around straight ahead,
// bin 54), at t = 0.2 n.
SensorFrame FrameNumber(int n) {
  SensorFrame frame;
  frame.timestamp_s = 0.2 * n;
  const double beta_rad = ((48 + n % 12) * 5 + 2.5) * M_PI / 180.0;
  const double r_m = 0.5 + 0.1 * (n % 10);
  for (int j = 0; j < 3; ++j)
    frame.points.push_back({static_cast<float>(r_m * std::cos(beta_rad)), 0.1f * j,
                            static_cast<float>(r_m * std::sin(beta_rad)), 1.0f});
  return frame;
}

// The fake ground stage: every point is an obstacle, the device looks along -z.
GroundStageResult FakeGround(const SensorFrame& frame) {
  GroundStageResult out;
  for (const PointXYZC& p : frame.points) out.ground.obstacles_gl.push_back({p.x_m, p.y_m, p.z_m});
  out.device.time_s = frame.timestamp_s;
  out.device.heading_deg = 270.0;
  return out;
}

// A warning module that remembers every call.
class RecordingModule : public WarningModule {
 public:
  void Warn(const std::vector<Eigen::Vector4f>& centroids, const DeviceState& device) override {
    std::lock_guard lock(mutex_);
    calls_.push_back({centroids, device.time_s});
  }
  struct Call {
    std::vector<Eigen::Vector4f> centroids;
    double time_s;
  };
  std::vector<Call> Calls() const {
    std::lock_guard lock(mutex_);
    return calls_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<Call> calls_;
};

// A one-shot gate a fake stage or module can wait at.
class Gate {
 public:
  void Open() { opened_.set_value(); }
  void Wait() { opened_future_.wait(); }

 private:
  std::promise<void> opened_;
  std::shared_future<void> opened_future_ = opened_.get_future().share();
};

TEST(PointCloudProvider, KeepsTheLatestFrameAndNotifiesSubscribers) {
  PointCloudProvider provider;
  // nothing before the first frame
  EXPECT_EQ(provider.Latest().frame, nullptr);
  EXPECT_EQ(provider.Latest().sequence, 0u);
  std::atomic<int> notified = 0;
  const auto id = provider.Subscribe([&] { ++notified; });
  // frames are numbered 1, 2, ... and the latest one is kept
  EXPECT_EQ(provider.Publish(FrameNumber(1)), 1u);
  EXPECT_EQ(provider.Publish(FrameNumber(2)), 2u);
  EXPECT_EQ(provider.Latest().sequence, 2u);
  EXPECT_EQ(provider.Latest().frame->timestamp_s, 0.4);  // frame 2 at 0.2 * 2 s
  EXPECT_EQ(notified, 2);                                // once per frame
  // no more calls after unsubscribing
  provider.Unsubscribe(id);
  provider.Publish(FrameNumber(3));
  EXPECT_EQ(notified, 2);
}

TEST(Runtime, ProcessesEveryFrameAndDeliversEveryWarning) {
  PointCloudProvider provider;
  RecordingModule module;
  std::atomic<int> stage_calls = 0;
  GroundDetectionWorker ground(provider, [&](const SensorFrame& frame) {
    ++stage_calls;
    return FakeGround(frame);
  });
  WarningWorkerParams params;
  params.poll_interval_s = 0.005;
  WarningWorker warning(ground, {&module}, params);

  // 20 frames, each published once the previous one's warning was delivered
  constexpr int kFrames = 20;
  for (int n = 1; n <= kFrames; ++n) {
    const std::uint64_t sequence = provider.Publish(FrameNumber(n));
    ASSERT_TRUE(warning.WaitForSequence(sequence, kTimeout)) << "frame " << n;
  }
  warning.Stop();
  ground.Stop();

  EXPECT_EQ(stage_calls, kFrames);
  EXPECT_EQ(ground.ProcessedFrames(), static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(ground.FailedFrames(), 0u);
  EXPECT_EQ(warning.WarningCycles(), static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(warning.LastSequence(), static_cast<std::uint64_t>(kFrames));
  // every warning carries the CPH of its own frame, at the frame's time
  const std::vector<RecordingModule::Call> calls = module.Calls();
  ASSERT_EQ(calls.size(), static_cast<std::size_t>(kFrames));
  for (int n = 1; n <= kFrames; ++n) {
    const RecordingModule::Call& call = calls[n - 1];
    EXPECT_EQ(call.time_s, 0.2 * n);
    EXPECT_EQ(call.centroids,
              ComputePolarHistogram(FakeGround(FrameNumber(n)).ground.obstacles_gl).centroids)
        << "frame " << n;
  }
  // the last result, a deep copy
  const GroundSnapshot snapshot = ground.Snapshot();
  EXPECT_EQ(snapshot.sequence, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(snapshot.timestamp_s, 0.2 * kFrames);
  EXPECT_EQ(snapshot.obstacles_gl.size(), 3u);  // the fake's three points
  ASSERT_TRUE(ground.LatestResult().has_value());
  EXPECT_EQ(ground.LatestResult()->ground.obstacles_gl, snapshot.obstacles_gl);
}

TEST(Runtime, StopsCleanlyWhileIdle) {
  PointCloudProvider provider;
  RecordingModule module;
  {
    GroundDetectionWorker ground(provider, FakeGround);
    WarningWorker warning(ground, {&module});
    // nothing was published: both threads sleep; Stop wakes and joins them, twice is harmless
    warning.Stop();
    warning.Stop();
    ground.Stop();
    ground.Stop();
    EXPECT_EQ(ground.ProcessedFrames(), 0u);
    EXPECT_EQ(warning.WarningCycles(), 0u);
  }
  {
    // the destructors alone stop them too (the warning worker first, it polls the ground one)
    GroundDetectionWorker ground(provider, FakeGround);
    WarningWorker warning(ground, {&module});
  }
  // a stopped worker is no longer subscribed
  provider.Publish(FrameNumber(1));
  EXPECT_TRUE(module.Calls().empty());
}

TEST(Runtime, StopsCleanlyWhileProcessingAFrame) {
  PointCloudProvider provider;
  Gate entered, release;
  GroundDetectionWorker ground(provider, [&](const SensorFrame& frame) {
    entered.Open();
    release.Wait();
    return FakeGround(frame);
  });
  provider.Publish(FrameNumber(1));
  entered.Wait();  // the worker is inside the stage now
  // Stop from another thread while the frame is in progress; it returns once the frame is done
  std::future<void> stopped = std::async(std::launch::async, [&] { ground.Stop(); });
  release.Open();
  ASSERT_EQ(stopped.wait_for(kTimeout), std::future_status::ready);
  EXPECT_EQ(ground.ProcessedFrames(), 1u);  // the frame in progress was finished
}

TEST(Runtime, StopsCleanlyWhileWarning) {
  PointCloudProvider provider;
  Gate entered, release;
  // a warning module that blocks inside its warning
  class BlockingModule : public WarningModule {
   public:
    BlockingModule(Gate& entered, Gate& release) : entered_(entered), release_(release) {}
    void Warn(const std::vector<Eigen::Vector4f>&, const DeviceState&) override {
      if (calls_++ == 0) {
        entered_.Open();
        release_.Wait();
      }
    }

   private:
    Gate& entered_;
    Gate& release_;
    int calls_ = 0;  // the warning thread's only
  } module(entered, release);
  GroundDetectionWorker ground(provider, FakeGround);
  WarningWorker warning(ground, {&module});
  provider.Publish(FrameNumber(1));
  entered.Wait();  // the warning thread is inside the module
  std::future<void> stopped = std::async(std::launch::async, [&] { warning.Stop(); });
  release.Open();
  ASSERT_EQ(stopped.wait_for(kTimeout), std::future_status::ready);
  EXPECT_EQ(warning.WarningCycles(), 1u);  // the cycle in progress was finished
  ground.Stop();
}

TEST(Runtime, BusyWorkerTakesTheLatestFrame) {
  PointCloudProvider provider;
  Gate entered, release;
  std::atomic<int> stage_calls = 0;
  GroundDetectionWorker ground(provider, [&](const SensorFrame& frame) {
    if (stage_calls++ == 0) {
      entered.Open();
      release.Wait();
    }
    return FakeGround(frame);
  });
  provider.Publish(FrameNumber(1));
  entered.Wait();  // busy with frame 1
  // frames 2 to 5 arrive meanwhile; like TangoSupportPointCloudManager only the latest is kept
  for (int n = 2; n <= 5; ++n) provider.Publish(FrameNumber(n));
  release.Open();
  ASSERT_TRUE(ground.WaitForSequence(5, kTimeout));
  EXPECT_EQ(ground.ProcessedFrames(), 2u);        // frame 1 and frame 5
  EXPECT_EQ(ground.Snapshot().timestamp_s, 1.0);  // frame 5 at 0.2 * 5 s
}

TEST(Runtime, AFailingFrameIsCountedAndTheWorkerGoesOn) {
  PointCloudProvider provider;
  GroundDetectionWorker ground(provider, [](const SensorFrame& frame) {
    if (frame.timestamp_s == 0.4) throw std::runtime_error("bad frame");  // frame 2
    return FakeGround(frame);
  });
  for (int n = 1; n <= 3; ++n) {
    const std::uint64_t sequence = provider.Publish(FrameNumber(n));
    ASSERT_TRUE(ground.WaitForSequence(sequence, kTimeout)) << n;
  }
  EXPECT_EQ(ground.ProcessedFrames(), 2u);
  EXPECT_EQ(ground.FailedFrames(), 1u);
  EXPECT_EQ(ground.Snapshot().sequence, 3u);
}

TEST(ConservativePolarHistogram, AppliesTheMvp) {
  ConservativePolarHistogram detector;
  // three points 1 m straight ahead (-z): bin 54
  detector.SetPointCloud(std::vector<Eigen::Vector3f>(3, Eigen::Vector3f(0, 0, -1)));
  ASSERT_EQ(detector.GetObstacleCentroids().size(), 1u);
  EXPECT_EQ(detector.GetObstacleCentroids()[0].w(), 54.0f);
  // turned 90 deg about y (-z onto +x): bin 0
  Eigen::Matrix4f mvp = Eigen::Matrix4f::Identity();
  mvp.topLeftCorner<3, 3>() = Eigen::AngleAxisf(-M_PI / 2, Eigen::Vector3f::UnitY()).matrix();
  detector.SetMVP(mvp);
  ASSERT_EQ(detector.GetObstacleCentroids().size(), 1u);
  EXPECT_EQ(detector.GetObstacleCentroids()[0].w(), 0.0f);
}

// Everything a lockstep run produces that is not a wall-clock time.
struct LockstepRun {
  std::vector<FrameResult> frames;
  std::vector<VibrationChange> vibrations;
  std::vector<SoundEvent> sounds;
};

class RecordingSink : public AudioSink {
 public:
  void Play(const SoundEvent& event, const DeviceState&) override { events.push_back(event); }
  std::vector<SoundEvent> events;
};

LockstepRun RunLockstep(int frames) {
  TactileWarning tactile;
  RecordingSink sink;
  AcousticWarning acoustic(&sink);
  LockstepDriver driver({&tactile, &acoustic}, FakeGround);
  LockstepRun run;
  for (int n = 1; n <= frames; ++n) run.frames.push_back(driver.Step(FrameNumber(n)));
  run.vibrations = tactile.Changes();
  run.sounds = sink.events;
  return run;
}

TEST(LockstepDriver, SameInputsGiveTheSameOutputs) {
  const LockstepRun a = RunLockstep(20);
  const LockstepRun b = RunLockstep(20);
  ASSERT_EQ(a.frames.size(), 20u);
  ASSERT_EQ(b.frames.size(), 20u);
  for (std::size_t n = 0; n < a.frames.size(); ++n) {
    EXPECT_EQ(a.frames[n].ground.obstacles_gl, b.frames[n].ground.obstacles_gl);
    EXPECT_EQ(a.frames[n].cph.counts, b.frames[n].cph.counts);
    EXPECT_EQ(a.frames[n].cph.nearest_index, b.frames[n].cph.nearest_index);
    EXPECT_EQ(a.frames[n].cph.centroids, b.frames[n].cph.centroids);
    EXPECT_EQ(a.frames[n].device.time_s, b.frames[n].device.time_s);
    EXPECT_EQ(a.frames[n].device.heading_deg, b.frames[n].device.heading_deg);
  }
  ASSERT_EQ(a.vibrations.size(), b.vibrations.size());
  for (std::size_t j = 0; j < a.vibrations.size(); ++j) {
    EXPECT_EQ(a.vibrations[j].time_s, b.vibrations[j].time_s);
    EXPECT_EQ(a.vibrations[j].on, b.vibrations[j].on);
  }
  ASSERT_EQ(a.sounds.size(), b.sounds.size());
  for (std::size_t j = 0; j < a.sounds.size(); ++j) {
    EXPECT_EQ(a.sounds[j].bin, b.sounds[j].bin);
    EXPECT_EQ(a.sounds[j].start_s, b.sounds[j].start_s);
    EXPECT_EQ(a.sounds[j].position_gl, b.sounds[j].position_gl);
  }
  // the run did something: a sound per frame (one obstacle each), and the vibrator switched
  EXPECT_EQ(a.sounds.size(), 20u);
  EXPECT_FALSE(a.vibrations.empty());
}

TEST(LockstepDriver, RunsTheSameStagesAsTheThreads) {
  // the per-frame centroids of the lockstep driver equal those the threaded runtime delivered
  RecordingModule lockstep_module;
  LockstepDriver driver({&lockstep_module}, FakeGround);
  PointCloudProvider provider;
  RecordingModule threaded_module;
  GroundDetectionWorker ground(provider, FakeGround);
  WarningWorkerParams params;
  params.poll_interval_s = 0.005;
  WarningWorker warning(ground, {&threaded_module}, params);
  for (int n = 1; n <= 10; ++n) {
    driver.Step(FrameNumber(n));
    ASSERT_TRUE(warning.WaitForSequence(provider.Publish(FrameNumber(n)), kTimeout));
  }
  warning.Stop();
  const auto lockstep = lockstep_module.Calls();
  const auto threaded = threaded_module.Calls();
  ASSERT_EQ(lockstep.size(), 10u);
  ASSERT_EQ(threaded.size(), 10u);
  for (std::size_t n = 0; n < 10; ++n) {
    EXPECT_EQ(lockstep[n].centroids, threaded[n].centroids) << n;
    EXPECT_EQ(lockstep[n].time_s, threaded[n].time_s) << n;
  }
}

}  // namespace
}  // namespace vwc::core
