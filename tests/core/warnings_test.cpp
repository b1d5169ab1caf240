// The warning modules (§3.3.2, PIPELINE.md "Warnings"): the tactile sector and distance, the
// vibration's state changes, and the radar's order, timing and round robin.
#include "core/warnings.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include "core/polar_histogram.h"
#include "core/units.h"

namespace vwc::core {
namespace {

constexpr double kAhead = 270.0;  // heading of a device looking along -z (warnings.h)

// A centroid as the CPH reports it (Eq. 3.6): at angle beta and ground range r, Y = 1, bin k.
Eigen::Vector4f CentroidAt(double beta_deg, double r_m) {
  const int k = static_cast<int>(std::floor(beta_deg / 5.0));
  return {static_cast<float>(r_m * std::cos(beta_deg * kDegToRad)), 1.0f,
          static_cast<float>(r_m * std::sin(beta_deg * kDegToRad)), static_cast<float>(k)};
}

// The centre of bin k (Eq. 3.4) at range r.
Eigen::Vector4f BinCentroid(int k, double r_m) { return CentroidAt(k * 5 + 2.5, r_m); }

DeviceState LookingAhead(double time_s) {
  DeviceState device;
  device.time_s = time_s;
  device.heading_deg = kAhead;
  return device;
}

struct Played {
  SoundEvent event;
  double device_time_s;
};

class RecordingSink : public AudioSink {
 public:
  void Play(const SoundEvent& event, const DeviceState& device) override {
    played.push_back({event, device.time_s});
  }
  std::vector<Played> played;
};

// --- heading ---

TEST(HeadingDeg, FollowsTheCphAngle) {
  // atan2(z, x) of the axis on the ground (warnings.h): -z is 270, +x 0, +z 90, -x 180
  EXPECT_NEAR(HeadingDeg({0, 0, -1}), 270.0, 1e-12);
  EXPECT_NEAR(HeadingDeg({1, 0, 0}), 0.0, 1e-12);
  EXPECT_NEAR(HeadingDeg({0, 0, 1}), 90.0, 1e-12);
  EXPECT_NEAR(HeadingDeg({-1, 0, 0}), 180.0, 1e-12);
  // tilted down by 45 deg: the projection on the ground still looks ahead
  EXPECT_NEAR(HeadingDeg({0, -1, -1}), 270.0, 1e-12);
  // just below 0 deg wraps into [0, 360)
  const double h = HeadingDeg({1, 0, -1e-3});
  EXPECT_GT(h, 359.9);
  EXPECT_LT(h, 360.0);
  // straight down has no heading
  EXPECT_TRUE(std::isnan(HeadingDeg({0, -1, 0})));
}

// --- tactile ---

TEST(TactileTriggered, VibratesJustInsideOneMetreNotJustOutside) {
  const TactileParams params;  // +-10 deg, 1 m (§3.3.2)
  // straight ahead (bin 54, 2.5 deg off the heading) just inside and just outside 1 m
  EXPECT_TRUE(TactileTriggered({BinCentroid(54, 0.999)}, kAhead, params));
  EXPECT_FALSE(TactileTriggered({BinCentroid(54, 1.001)}, kAhead, params));
  // the boundary is inclusive: the CPH's bin i = 51 is at exactly 0.2 / (51 / 255) = 1 m ...
  EXPECT_TRUE(TactileTriggered({CentroidOf(54, 51, {})}, kAhead, params));
  // ... the next one out, i = 50, at 1.02 m
  EXPECT_FALSE(TactileTriggered({CentroidOf(54, 50, {})}, kAhead, params));
}

TEST(TactileTriggered, OnlyTheSectorInFrontCounts) {
  const TactileParams params;  // +-10 deg (issue 3 default)
  const double heading = 270.5;
  // bin 55, centre 277.5 deg: 7 deg off the heading, inside +-10
  EXPECT_TRUE(TactileTriggered({BinCentroid(55, 0.5)}, heading, params));
  // bin 56, centre 282.5 deg: 12 deg off to the right, outside
  EXPECT_FALSE(TactileTriggered({BinCentroid(56, 0.5)}, heading, params));
  // bin 51, centre 257.5 deg: 13 deg off to the left, outside
  EXPECT_FALSE(TactileTriggered({BinCentroid(51, 0.5)}, heading, params));
  // behind the device, however close: nothing (bin 18, 90 deg)
  EXPECT_FALSE(TactileTriggered({BinCentroid(18, 0.3)}, heading, params));
  // one near obstacle in front among others is enough
  EXPECT_TRUE(TactileTriggered({BinCentroid(18, 0.3), BinCentroid(56, 0.5), BinCentroid(54, 0.8)},
                               heading, params));
}

TEST(TactileTriggered, SectorWrapsAroundZeroDegrees) {
  const TactileParams params;
  // heading 2 deg: bin 71 (centre 357.5) is 4.5 deg off across the wrap
  EXPECT_TRUE(TactileTriggered({BinCentroid(71, 0.5)}, 2.0, params));
  // heading 358 deg: bin 0 (centre 2.5) is 4.5 deg off across the wrap
  EXPECT_TRUE(TactileTriggered({BinCentroid(0, 0.5)}, 358.0, params));
  // heading 358 deg: bin 2 (centre 12.5) is 14.5 deg off
  EXPECT_FALSE(TactileTriggered({BinCentroid(2, 0.5)}, 358.0, params));
}

TEST(TactileTriggered, NoHeadingNoVibration) {
  EXPECT_FALSE(TactileTriggered({BinCentroid(54, 0.5)}, std::numeric_limits<double>::quiet_NaN(),
                                TactileParams{}));
}

TEST(TactileWarning, RecordsOnlyStateChangesWithTheirTimes) {
  TactileWarning tactile;
  const std::vector<Eigen::Vector4f> near = {BinCentroid(54, 0.6)};  // in front, within 1 m
  const std::vector<Eigen::Vector4f> far = {BinCentroid(54, 3.0)};   // in front, 3 m
  tactile.Warn({}, LookingAhead(0.0));                               // starts off: no change
  tactile.Warn(near, LookingAhead(0.2));                             // on
  tactile.Warn(near, LookingAhead(0.4));                             // still on: no change
  tactile.Warn(far, LookingAhead(0.6));                              // off
  tactile.Warn(far, LookingAhead(0.8));                              // still off: no change
  tactile.Warn(near, LookingAhead(1.0));                             // on again
  const std::vector<VibrationChange> changes = tactile.Changes();
  ASSERT_EQ(changes.size(), 3u);
  EXPECT_EQ(changes[0].time_s, 0.2);
  EXPECT_TRUE(changes[0].on);
  EXPECT_EQ(changes[1].time_s, 0.6);
  EXPECT_FALSE(changes[1].on);
  EXPECT_EQ(changes[2].time_s, 1.0);
  EXPECT_TRUE(changes[2].on);
  EXPECT_TRUE(tactile.IsOn());
}

// --- acoustic ---

TEST(RadarSchedule, SweepsFromLeftOverTheFrontToTheRight) {
  // Looking along -z (heading 270), x is to the right. Hand computed, beta = atan2(z, x):
  //   ahead-left  (-1, -1): beta 225, bin 45, centre 227.5, relative -42.5
  //   ahead       ( 0, -2): beta 270, bin 54, centre 272.5, relative  +2.5
  //   ahead-right ( 1, -1): beta 315, bin 63, centre 317.5, relative +47.5
  //   behind      ( 0,  1): beta  90, bin 18, centre  92.5, relative -177.5 (just left of behind)
  //   behind, right of it: bin 17, centre 87.5, relative -182.5 -> +177.5
  // so ascending relative angle plays behind -> left -> front -> right -> behind.
  const std::vector<Eigen::Vector4f> centroids = {
      BinCentroid(63, std::sqrt(2.0)), BinCentroid(17, 1.0), BinCentroid(45, std::sqrt(2.0)),
      BinCentroid(54, 2.0), BinCentroid(18, 1.0)};
  const AcousticParams params;  // 0.04 s bursts every 0.06 s
  const std::vector<SoundEvent> sweep = RadarSchedule(centroids, kAhead, 10.0, params);
  ASSERT_EQ(sweep.size(), 5u);
  const int expected_bins[] = {18, 45, 54, 63, 17};
  const double expected_relative_deg[] = {-177.5, -42.5, 2.5, 47.5, 177.5};
  for (std::size_t j = 0; j < sweep.size(); ++j) {
    EXPECT_EQ(sweep[j].bin, expected_bins[j]) << j;
    EXPECT_NEAR(sweep[j].relative_deg, expected_relative_deg[j], 1e-4) << j;
    // one slot after another from the cycle start, each a burst long
    EXPECT_NEAR(sweep[j].start_s, 10.0 + 0.06 * j, 1e-12) << j;
    EXPECT_EQ(sweep[j].duration_s, 0.04) << j;
  }
  // negative relative angles are to the left: x < 0 while looking along -z
  EXPECT_LT(sweep[1].position_gl.x(), 0.0f);
  EXPECT_GT(sweep[3].position_gl.x(), 0.0f);
  // the source sits at the centroid, and knows its ground distance
  EXPECT_EQ(sweep[2].position_gl, BinCentroid(54, 2.0).head<3>());
  EXPECT_NEAR(sweep[2].distance_m, 2.0, 1e-6);
}

TEST(RadarSchedule, EmptyHistogramPlaysNothing) {
  EXPECT_TRUE(RadarSchedule({}, kAhead, 0.0, AcousticParams{}).empty());
  RecordingSink sink;
  AcousticWarning acoustic(&sink);
  acoustic.Warn({}, LookingAhead(0.0));
  EXPECT_TRUE(sink.played.empty());
}

TEST(RadarSlotsPerCycle, FloorOfCycleOverSlot) {
  // floor(0.2 / 0.06) = 3 (the defaults)
  EXPECT_EQ(RadarSlotsPerCycle(AcousticParams{}), 3);
  // floor(0.2 / 0.05) = 4, although the double quotient is 3.9999...
  EXPECT_EQ(RadarSlotsPerCycle({0.04, 0.05, 0.2}), 4);
  // a slot longer than the cycle still plays one burst per cycle
  EXPECT_EQ(RadarSlotsPerCycle({0.04, 0.5, 0.2}), 1);
}

TEST(AcousticWarning, PlaysTheWholeSweepEveryCycleWhenItFits) {
  RecordingSink sink;
  AcousticWarning acoustic(&sink);  // 3 slots per cycle
  const std::vector<Eigen::Vector4f> centroids = {BinCentroid(63, 1.0), BinCentroid(45, 1.0),
                                                  BinCentroid(54, 1.0)};
  acoustic.Warn(centroids, LookingAhead(0.0));
  acoustic.Warn(centroids, LookingAhead(0.2));
  ASSERT_EQ(sink.played.size(), 6u);
  const int expected_bins[] = {45, 54, 63};  // left, front, right (previous test)
  for (int cycle = 0; cycle < 2; ++cycle)
    for (int j = 0; j < 3; ++j) {
      const Played& p = sink.played[cycle * 3 + j];
      EXPECT_EQ(p.event.bin, expected_bins[j]);
      EXPECT_NEAR(p.event.start_s, 0.2 * cycle + 0.06 * j, 1e-12);  // cycle start + j slots
      EXPECT_EQ(p.device_time_s, 0.2 * cycle);                      // the sink gets the pose
    }
}

TEST(AcousticWarning, RoundRobinCoversEveryBinOverConsecutiveCycles) {
  RecordingSink sink;
  AcousticWarning acoustic(&sink);  // 3 slots per cycle
  // eight obstacles from left to right: bins 40, 44, ..., 68 (relative -67.5 ... +72.5 deg)
  std::vector<Eigen::Vector4f> centroids;
  for (int k = 68; k >= 40; k -= 4) centroids.push_back(BinCentroid(k, 1.5));
  // ceil(8 / 3) = 3 cycles hear every bin once, the third wraps around to the first
  for (int cycle = 0; cycle < 3; ++cycle) acoustic.Warn(centroids, LookingAhead(0.2 * cycle));
  ASSERT_EQ(sink.played.size(), 9u);
  const int expected_bins[] = {40, 44, 48, 52, 56, 60, 64, 68, 40};
  std::set<int> heard;
  for (int n = 0; n < 9; ++n) {
    const SoundEvent& e = sink.played[n].event;
    EXPECT_EQ(e.bin, expected_bins[n]) << n;
    // each cycle's bursts start at its own start, one slot apart
    EXPECT_NEAR(e.start_s, 0.2 * (n / 3) + 0.06 * (n % 3), 1e-12) << n;
    EXPECT_EQ(e.duration_s, 0.04);
    heard.insert(e.bin);
  }
  EXPECT_EQ(heard.size(), 8u);  // every occupied bin
  // the fourth cycle goes on after bin 40
  sink.played.clear();
  acoustic.Warn(centroids, LookingAhead(0.6));
  ASSERT_EQ(sink.played.size(), 3u);
  EXPECT_EQ(sink.played[0].event.bin, 44);
}

// --- hazards ---

// A drop 2 m ahead, slightly to the right, on the floor 1.1 m below the device.
Hazard DropAhead() {
  Hazard h;
  h.kind = HazardKind::kDrop, h.distance_m = 2.0, h.bearing_deg = 5, h.confidence = 1;
  h.position_gl = Eigen::Vector3f(0.17f, -1.1f, -1.99f);
  return h;
}

TEST(TactileWarning, HazardIsADoublePulseRepeatedWhileItLasts) {
  TactileWarning tactile;
  DeviceState device;
  // warning cycles every 0.2 s (§3.1) with the drop ahead from 1.0 s to 2.0 s, none after
  for (int i = 0; i <= 15; ++i) {
    device.time_s = 1.0 + 0.2 * i;
    tactile.WarnHazard(i <= 5 ? DropAhead() : Hazard{}, device);
  }
  const std::vector<HazardPulse> pulses = tactile.HazardPulses();
  // patterns at 1.0 s and 1.6 s (every hazard_repeat_s = 0.6 s); the one due at 2.2 s is not
  // played, the hazard is gone
  ASSERT_EQ(pulses.size(), 4u);
  const TactileParams p;
  EXPECT_DOUBLE_EQ(pulses[0].start_s, 1.0);
  EXPECT_DOUBLE_EQ(pulses[1].start_s, 1.0 + p.hazard_pulse_s + p.hazard_gap_s);  // 1.16 s
  EXPECT_DOUBLE_EQ(pulses[2].start_s, 1.6);
  EXPECT_DOUBLE_EQ(pulses[0].duration_s, p.hazard_pulse_s);
  EXPECT_EQ(pulses[3].kind, HazardKind::kDrop);
  // the steady vibration is untouched: no obstacle was warned of
  EXPECT_TRUE(tactile.Changes().empty());
}

TEST(AcousticWarning, HazardHasItsOwnSoundAtTheEdge) {
  RecordingSink sink;
  AcousticWarning acoustic(&sink);
  DeviceState device;
  for (int i = 0; i < 4; ++i) {
    device.time_s = 0.2 * i;
    acoustic.WarnHazard(DropAhead(), device);
  }
  // at 0 and 0.6 s (AcousticParams::hazard_repeat_s), a tone and not an obstacle's burst
  ASSERT_EQ(sink.played.size(), 2u);
  const SoundEvent& e = sink.played[0].event;
  EXPECT_EQ(e.kind, SoundKind::kHazardDrop);
  EXPECT_EQ(e.position_gl, DropAhead().position_gl);  // where the floor ends
  EXPECT_DOUBLE_EQ(e.duration_s, AcousticParams{}.hazard_tone_s);
  EXPECT_DOUBLE_EQ(e.relative_deg, 5);
  EXPECT_DOUBLE_EQ(sink.played[1].event.start_s, 0.6);
  // a step up rises instead
  Hazard up = DropAhead();
  up.kind = HazardKind::kStepUp;
  EXPECT_EQ(HazardSound(up, 0, {}).kind, SoundKind::kHazardStepUp);
}

TEST(AcousticWarning, NullSinkIsAllowed) {
  AcousticWarning acoustic(nullptr);
  acoustic.Warn({BinCentroid(54, 1.0)}, LookingAhead(0.0));  // nothing to play it on: no crash
  SUCCEED();
}

}  // namespace
}  // namespace vwc::core
