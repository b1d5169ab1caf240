// The §3.4 runtime on the virtual clock (core/virtual_clock_runtime.h): hand-built timelines
// with known answers, with precomputed ground stage results (no detector).
#include "core/virtual_clock_runtime.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/ground_detection.h"
#include "core/pipeline.h"

namespace vwc::core {
namespace {

// A ground stage result: `points` obstacle points 0.8 m straight ahead (bin 54, heading 270), at
// capture time t_s.
GroundStageResult AheadAt(double t_s, int points = 3, double r_m = 0.8) {
  GroundStageResult out;
  const double beta_rad = (54 * 5 + 2.5) * M_PI / 180.0;
  for (int j = 0; j < points; ++j)
    out.ground.obstacles_gl.push_back({static_cast<float>(r_m * std::cos(beta_rad)), 0.1f * j,
                                       static_cast<float>(r_m * std::sin(beta_rad))});
  out.device.time_s = t_s;
  out.device.heading_deg = 270.0;
  return out;
}

// A module that remembers every call's time and heading.
class Recorder : public WarningModule {
 public:
  void Warn(const std::vector<Eigen::Vector4f>& centroids, const DeviceState& device) override {
    calls.push_back({device.time_s, device.heading_deg, centroids.size()});
  }
  struct Call {
    double time_s;
    double heading_deg;
    std::size_t centroids;
  };
  std::vector<Call> calls;
};

// A profile with round numbers: ground `ground_s`, CPH `cph_s`, polls every 0.05 s.
TimingProfile Fixed(double ground_s, double cph_s) {
  TimingProfile p;
  p.name = "test";
  p.ground_fixed_s = ground_s;
  p.cph_fixed_s = cph_s;
  return p;
}

// T_world_device of a phone held upright (portrait, camera looking along the world's +y at
// yaw 0) turned by yaw_deg about the world's z (up).
Eigen::Matrix4d UprightAtYaw(double yaw_deg) {
  Eigen::Matrix3d R_yaw =
      Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // device frame: x_D right = x_W, y_D up = z_W, z_D towards the user = -y_W
  Eigen::Matrix3d R_world_device;
  R_world_device.col(0) = Eigen::Vector3d::UnitX();
  R_world_device.col(1) = Eigen::Vector3d::UnitZ();
  R_world_device.col(2) = -Eigen::Vector3d::UnitY();
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R_yaw * R_world_device;
  return T;
}

TEST(TimingProfile, Phab2ProIsTheThesisTables) {
  const TimingProfile p = Phab2ProTiming();
  // Table 5.1 "complete": mean of 0.141702, 0.142561, 0.143157, 0.142376 s
  EXPECT_NEAR(p.GroundTimeS(12000), (0.141702 + 0.142561 + 0.143157 + 0.142376) / 4, 1e-9);
  // Table 5.2: the least-squares line through its four rows, recomputed here
  const double n[] = {6366, 4531, 16377, 2702}, t[] = {0.012183, 0.010480, 0.018828, 0.009527};
  double mn = 0, mt = 0, sxy = 0, sxx = 0;
  for (int i = 0; i < 4; ++i) mn += n[i] / 4, mt += t[i] / 4;
  for (int i = 0; i < 4; ++i) sxy += (n[i] - mn) * (t[i] - mt), sxx += (n[i] - mn) * (n[i] - mn);
  const double b = sxy / sxx, a = mt - b * mn;
  EXPECT_NEAR(p.cph_fixed_s, a, 1e-9);
  EXPECT_NEAR(p.cph_per_point_s, b, 1e-12);
  // the fit reproduces each row within 0.25 ms (the largest residual, 4531 points: 0.24 ms)
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(p.CphTimeS(static_cast<std::size_t>(n[i])), t[i], 2.5e-4);
  // WarningWorkerParams's default poll
  EXPECT_DOUBLE_EQ(p.poll_interval_s, 0.05);
}

TEST(TimingProfile, LooksUpEveryNameAndOnlyThose) {
  for (const std::string& name : TimingProfileNames()) {
    const std::optional<TimingProfile> p = TimingProfileByName(name);
    ASSERT_TRUE(p.has_value()) << name;
    EXPECT_EQ(p->name, name);
    EXPECT_TRUE(p->IsValid(nullptr)) << name;
  }
  EXPECT_FALSE(TimingProfileByName("pixel").has_value());  // not a profile
  EXPECT_TRUE(ZeroTiming().IsZero());
  EXPECT_FALSE(Phab2ProTiming().IsZero());
  EXPECT_FALSE(DesktopTiming().IsZero());
}

TEST(VirtualClockRuntime, Phab2ProFirstWarningTimeline) {
  // phab2pro, one frame at 0.0 s with 3 obstacle points
  Recorder rec;
  TactileWarning tactile;
  const TimingProfile p = Phab2ProTiming();
  VirtualClockRuntime runtime({&rec, &tactile}, p);
  runtime.Publish(0.0, 12000, AheadAt(0.0));
  runtime.AdvanceTo(1.0);
  // result at 0.142449 -> first poll after it at 3 * 0.05 -> the cycle ends 7.6 ms + 3 points later
  ASSERT_EQ(rec.calls.size(), 1u);
  const double expected_s = 3 * 0.05 + p.CphTimeS(3);
  EXPECT_DOUBLE_EQ(rec.calls[0].time_s, expected_s);
  EXPECT_NEAR(rec.calls[0].time_s, 0.15 + 0.0076121 + 3 * 6.862e-7, 1e-7);  // by hand
  // the obstacle at 0.8 m ahead switches the vibrator on then (§3.3.2)
  ASSERT_EQ(tactile.Changes().size(), 1u);
  EXPECT_TRUE(tactile.Changes()[0].on);
  EXPECT_DOUBLE_EQ(tactile.Changes()[0].time_s, expected_s);
  EXPECT_EQ(runtime.Stats().frames_dropped, 0);
}

TEST(VirtualClockRuntime, EveryFrameAtFiveFpsWithAFastStage) {
  // ground 0.12 s < 0.2 s period, CPH 0.01 s: frame i's result at 0.2 i + 0.12, seen by the
  // poll at 0.2 i + 0.15 (polls at 0.05 n), the cycle ends 0.01 s later
  Recorder rec;
  VirtualClockRuntime runtime({&rec}, Fixed(0.12, 0.01));
  for (int i = 0; i < 5; ++i) runtime.Publish(0.2 * i, 100, AheadAt(0.2 * i));
  runtime.AdvanceTo(1.2);
  ASSERT_EQ(rec.calls.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(rec.calls[i].time_s, 0.2 * i + 0.15 + 0.01, 1e-12);
  EXPECT_EQ(runtime.Stats().frames_dropped, 0);
  EXPECT_EQ(runtime.Stats().frames_processed, 5);
  EXPECT_EQ(runtime.Stats().warning_cycles, 5);
}

TEST(VirtualClockRuntime, ASlowStageDropsTheFramesTheDeviceWould) {
  // ground 0.5 s: frames at 0.0, 0.2, ..., 1.8 (10 frames). The worker takes 0.0 (busy to 0.5);
  // 0.2 is overwritten by 0.4, taken at 0.5 (busy to 1.0); 0.6 overwritten by 0.8; at 1.0 the
  // frame of 1.0 arrives first (publish before the worker frees at the same instant), so 0.8 is
  // dropped and 1.0 taken (busy to 1.5); 1.2 overwritten by 1.4, taken at 1.5 (busy to 2.0);
  // 1.6 overwritten by 1.8, taken at 2.0 (busy to 2.5). Taken: 0.0 0.4 1.0 1.4 1.8; dropped:
  // 0.2 0.6 0.8 1.2 1.6.
  Recorder rec;
  VirtualClockRuntime runtime({&rec}, Fixed(0.5, 0.0));
  std::vector<double> captured;
  for (int i = 0; i < 10; ++i) {
    GroundStageResult r = AheadAt(0.2 * i, 1 + i);  // i + 1 points tell the frames apart
    runtime.Publish(0.2 * i, 100, std::move(r));
  }
  runtime.AdvanceTo(3.0);
  EXPECT_EQ(runtime.Stats().frames_published, 10);
  EXPECT_EQ(runtime.Stats().frames_processed, 5);
  EXPECT_EQ(runtime.Stats().frames_dropped, 5);
  // cycles end at the polls at the results: 0.5, 1.0, 1.5, 2.0, 2.5 (all poll instants)
  ASSERT_EQ(rec.calls.size(), 5u);
  const double expected_s[] = {0.5, 1.0, 1.5, 2.0, 2.5};
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(rec.calls[k].time_s, expected_s[k], 1e-12) << k;
}

TEST(VirtualClockRuntime, WarnsWithTheNewestPose) {
  // the capture looked straight ahead (yaw 0); by the warning the phone has turned 90 deg left
  // (yaw +90 about z up): the obstacle ahead of the capture is then to the right, out of the
  // tactile sector, and the heading the modules see is the newest one
  Recorder rec;
  TactileWarning tactile;
  const PoseAt pose_at = [](double t_s) { return UprightAtYaw(t_s > 0 ? 90.0 : 0.0); };
  VirtualClockRuntime runtime({&rec, &tactile}, Fixed(0.1, 0.01), {}, pose_at);
  GroundStageResult r = AheadAt(0.0);
  r.device = DeviceStateAt(0.0, UprightAtYaw(0.0));
  EXPECT_NEAR(r.device.heading_deg, 270.0, 1e-9);  // looking along -z_G (DeviceState default)
  runtime.Publish(0.0, 100, std::move(r));
  runtime.AdvanceTo(1.0);
  ASSERT_EQ(rec.calls.size(), 1u);
  EXPECT_NEAR(rec.calls[0].time_s, 0.11, 1e-12);  // 0.1 ground, poll at 0.1, 0.01 CPH
  // yaw +90 (left, counter-clockwise seen from above) turns the axis from -z_G to -x_G: 180 deg
  EXPECT_NEAR(rec.calls[0].heading_deg, 180.0, 1e-9);
  EXPECT_TRUE(tactile.Changes().empty());  // the obstacle is 90 deg off the newest heading
}

TEST(DeviceStateAt, IsDeviceStateOfAFrameWithThatPose) {
  // a phone turned 30 deg left and tilted: DeviceStateAt gives what the ground stage gives
  SensorFrame frame;
  frame.timestamp_s = 1.4;
  frame.T_world_device = UprightAtYaw(30.0);
  frame.T_world_device.topLeftCorner<3, 3>() =
      frame.T_world_device.topLeftCorner<3, 3>() *
      Eigen::AngleAxisd(-0.6, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const DeviceState of = DeviceStateOf(frame, RotationGlCamera(frame));
  const DeviceState at = DeviceStateAt(1.4, frame.T_world_device);
  EXPECT_EQ(at.time_s, of.time_s);
  EXPECT_NEAR(at.heading_deg, of.heading_deg, 1e-12);
  EXPECT_NEAR(at.heading_deg, 270.0 - 30.0, 1e-9);  // 30 deg counter-clockwise from -z_G
  EXPECT_TRUE(at.T_gl_device.isApprox(of.T_gl_device, 1e-12));
}

TEST(VirtualClockRuntime, ZeroIsTheLockstepDriver) {
  // the same frames through LockstepDriver and the zero profile: the same calls, byte for byte
  Recorder lock_rec, zero_rec;
  TactileWarning lock_tactile, zero_tactile;
  int n = 0;
  LockstepDriver lockstep({&lock_rec, &lock_tactile}, [&n](const SensorFrame& f) {
    return AheadAt(f.timestamp_s, 1 + n % 4, 0.6 + 0.2 * (n % 4));
  });
  VirtualClockRuntime zero({&zero_rec, &zero_tactile}, ZeroTiming());
  for (n = 0; n < 8; ++n) {
    SensorFrame f;
    f.timestamp_s = 0.2 * n;
    lockstep.Step(f);
    zero.Publish(f.timestamp_s, 100, AheadAt(f.timestamp_s, 1 + n % 4, 0.6 + 0.2 * (n % 4)));
  }
  zero.AdvanceTo(10.0);
  ASSERT_EQ(zero_rec.calls.size(), lock_rec.calls.size());
  for (std::size_t i = 0; i < lock_rec.calls.size(); ++i) {
    EXPECT_EQ(zero_rec.calls[i].time_s, lock_rec.calls[i].time_s);  // exact: same code path
    EXPECT_EQ(zero_rec.calls[i].heading_deg, lock_rec.calls[i].heading_deg);
    EXPECT_EQ(zero_rec.calls[i].centroids, lock_rec.calls[i].centroids);
  }
  const auto a = lock_tactile.Changes(), b = zero_tactile.Changes();
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());  // 0.6 m and 0.8 m are within 1 m: the vibrator switched
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].time_s, b[i].time_s);
    EXPECT_EQ(a[i].on, b[i].on);
  }
}

TEST(VirtualClockRuntime, SameInputsGiveTheSameTimeline) {
  auto run = [] {
    Recorder rec;
    VirtualClockRuntime runtime({&rec}, Phab2ProTiming());
    for (int i = 0; i < 20; ++i) runtime.Publish(0.2 * i, 12000, AheadAt(0.2 * i, 1 + i % 7));
    runtime.AdvanceTo(5.0);
    return rec.calls;
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), 20u);  // 0.142 s < 0.2 s: every frame gets its cycle
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].time_s, b[i].time_s);
}

}  // namespace
}  // namespace vwc::core
