// The warning timing figures (eval/timing_metrics.h) on hand-built truth series and vibrator
// timelines with known answers.
#include "eval/timing_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace vwc::eval {
namespace {

constexpr double kNone = std::numeric_limits<double>::infinity();
constexpr double kLimitM = 1.0;  // the tactile warning distance (§3.3.2)

// Frames at 0.2 s (5 FPS, §3.1) with the true front distances given; asks within 1 m.
std::vector<TruthSample> Series(const std::vector<double>& front_m) {
  std::vector<TruthSample> out;
  for (std::size_t i = 0; i < front_m.size(); ++i)
    out.push_back({0.2 * static_cast<double>(i), front_m[i] <= kLimitM, front_m[i]});
  return out;
}

TEST(NearestRank, IsTheCeilRankSample) {
  const std::vector<double> x = {1,  2,  3,  4,  5,  6,  7,  8,  9,  10,
                                 11, 12, 13, 14, 15, 16, 17, 18, 19, 20};
  EXPECT_EQ(*NearestRank(x, 0.5), 10);   // ceil(0.5 * 20) = 10th
  EXPECT_EQ(*NearestRank(x, 0.95), 19);  // ceil(0.95 * 20) = 19th, not 20th (rounding guarded)
  EXPECT_EQ(*NearestRank(x, 0.05), 1);   // ceil(0.05 * 20) = 1st
  EXPECT_EQ(*NearestRank(x, 1.0), 20);   // the maximum
  EXPECT_EQ(*NearestRank({7}, 0.5), 7);  // one sample is every quantile
  EXPECT_FALSE(NearestRank({}, 0.5).has_value());
}

TEST(TimingCounts, LatencyFromTheInterpolatedCrossing) {
  // the obstacle approaches 0.1 m per frame: 1.25, 1.15, 1.05, 0.95 (frame 3 asks, t = 0.6 s);
  // the crossing of 1 m is half way between frames 2 and 3: t = 0.5 s
  const std::vector<TruthSample> truth = Series({1.25, 1.15, 1.05, 0.95, 0.85, 0.75});
  // the vibrator switches on at 0.76 s (a phab2pro-like delay after frame 3)
  const TimingCounts c = TimingCountsOf(truth, {{0.76, true}}, 2, kLimitM);
  EXPECT_EQ(c.episodes, 1);
  EXPECT_EQ(c.missed_episodes, 0);
  ASSERT_EQ(c.latency_s.size(), 1u);
  EXPECT_NEAR(c.latency_s[0], 0.26, 1e-12);  // 0.76 - 0.5
  // at 0.76 s the truth is 0.8 of the way from 0.95 (0.6 s) to 0.85 (0.8 s): 0.87 m
  ASSERT_EQ(c.distance_at_warning_m.size(), 1u);
  EXPECT_NEAR(c.distance_at_warning_m[0], 0.87, 1e-12);
  // frames 3 (0.6 s) asks while the vibrator is off; 4 and 5 find it on
  EXPECT_EQ(c.missed_warnings, 1);
  EXPECT_EQ(c.frames_dropped, 2);  // passed through
}

TEST(TimingCounts, OnsetIsTheFrameTimeWithoutAFinitePrevious) {
  // nothing in front, then an obstacle at 0.9 m at frame 2 (0.4 s): onset at 0.4 s
  const TimingCounts c =
      TimingCountsOf(Series({kNone, kNone, 0.9, 0.9}), {{0.45, true}}, 0, kLimitM);
  ASSERT_EQ(c.latency_s.size(), 1u);
  EXPECT_NEAR(c.latency_s[0], 0.05, 1e-12);             // 0.45 - 0.4
  EXPECT_NEAR(c.distance_at_warning_m[0], 0.9, 1e-12);  // constant between frames 2 and 3
}

TEST(TimingCounts, AnEpisodeWithoutVibrationBeforeTheNextIsMissed) {
  // two episodes: frames 1-2 and frames 5-6; the vibrator comes on only in the second
  const std::vector<TruthSample> truth = Series({kNone, 0.8, 0.8, kNone, kNone, 0.7, 0.7});
  const TimingCounts c = TimingCountsOf(truth, {{1.05, true}, {1.3, false}}, 0, kLimitM);
  EXPECT_EQ(c.episodes, 2);
  EXPECT_EQ(c.missed_episodes, 1);  // the first: no switch-on before 1.0 s
  ASSERT_EQ(c.latency_s.size(), 1u);
  EXPECT_NEAR(c.latency_s[0], 0.05, 1e-12);  // 1.05 - 1.0 (frame 5's time)
  // frames 1, 2 and 5 ask with the vibrator off; frame 6 (1.2 s) finds it on
  EXPECT_EQ(c.missed_warnings, 3);
}

TEST(TimingCounts, AlreadyOnAtTheOnsetIsNoLatency) {
  // the vibrator came on early (a warning within the margin), before the truth crosses 1 m
  const TimingCounts c = TimingCountsOf(Series({1.1, 0.9, 0.8}), {{0.05, true}}, 0, kLimitM);
  ASSERT_EQ(c.latency_s.size(), 1u);
  EXPECT_EQ(c.latency_s[0], 0.0);                       // on at the onset already
  EXPECT_NEAR(c.distance_at_warning_m[0], 1.0, 1e-12);  // the onset is the 1 m crossing
  EXPECT_EQ(c.missed_warnings, 0);
}

TEST(TimingCounts, MergingIsOrderFree) {
  const TimingCounts a = TimingCountsOf(Series({1.25, 1.15, 1.05, 0.95}), {{0.7, true}}, 1, 1.0);
  const TimingCounts b = TimingCountsOf(Series({kNone, 0.9, 0.9}), {{0.25, true}}, 3, 1.0);
  TimingCounts ab, ba;
  ab.Add(a), ab.Add(b);
  ba.Add(b), ba.Add(a);
  EXPECT_EQ(ab.latency_s, ba.latency_s);  // pooled and sorted: the same bytes either way
  EXPECT_EQ(ab.distance_at_warning_m, ba.distance_at_warning_m);
  EXPECT_EQ(ab.frames_dropped, 4);  // 1 + 3
  EXPECT_EQ(ab.episodes, 2);        // one each
  const TimingFigures f = FiguresOf(ab);
  EXPECT_NEAR(*f.latency_max_s, 0.2, 1e-12);   // a: 0.7 - 0.5
  EXPECT_NEAR(*f.latency_p50_s, 0.05, 1e-12);  // b: 0.25 - 0.2, the lower of two
  EXPECT_NEAR(*f.distance_min_m, 0.9, 1e-12);  // b's, a's is 0.95 at 0.7 s
}

TEST(FrontDistance, NearestInTheSectorOnly) {
  // centroids (X, 1, Z, k): one 2 m ahead (beta 270, -z), one 0.5 m to the right (beta 0)
  const std::vector<Eigen::Vector4f> c = {{0.0f, 1.0f, -2.0f, 54.0f}, {0.5f, 1.0f, 0.0f, 0.0f}};
  EXPECT_NEAR(FrontDistanceM(c, 270.0, {}), 2.0, 1e-6);   // the right one is 90 deg off
  EXPECT_NEAR(FrontDistanceM(c, 0.0, {}), 0.5, 1e-6);     // looking right
  EXPECT_EQ(FrontDistanceM(c, 180.0, {}), kNone);         // nothing to the left
  EXPECT_EQ(FrontDistanceM(c, std::nan(""), {}), kNone);  // no heading, nothing in front
}

// An approach at 0.5 m/s from 2.5 m: frames at 0.2 s, 0.1 m a frame. Frame 10 (2.0 s) is at
// 1.5 m, not beyond it (ApproachParams::start_beyond_m), so frame 9 (1.8 s, 1.6 m) starts it.
std::vector<TruthSample> Approach() {
  std::vector<double> front_m;
  for (int i = 0; i <= 20; ++i) front_m.push_back(2.5 - 0.1 * i);
  return Series(front_m);
}

TEST(ApproachLatency, CountsOnlyEpisodesEnteredFromFarAfterQuiet) {
  // the truth crosses 1 m at frame 15 (3.0 s, exactly 1.0 m): onset 3.0 s; the approach starts
  // at frame 9 (1.8 s, 1.6 m), 1.8 s after the first frame, the vibrator off until 3.25 s
  const TimingCounts c = TimingCountsOf(Approach(), {{3.25, true}}, 0, kLimitM);
  EXPECT_EQ(c.approaches, 1);
  EXPECT_EQ(c.early_warnings, 0);
  ASSERT_EQ(c.approach_latency_s.size(), 1u);
  EXPECT_NEAR(c.approach_latency_s[0], 0.25, 1e-9);  // 3.25 - 3.0
  EXPECT_EQ(c.latency_s, c.approach_latency_s);      // the same episode, the same delay
}

TEST(ApproachLatency, AVibrationBeforeTheCrossingIsAnEarlyWarningNotALatency) {
  // on at 2.5 s (1.25 m, before the 3.0 s crossing): the old figure counts latency 0
  const TimingCounts c = TimingCountsOf(Approach(), {{2.5, true}}, 0, kLimitM);
  EXPECT_EQ(c.approaches, 1);
  EXPECT_EQ(c.early_warnings, 1);
  EXPECT_TRUE(c.approach_latency_s.empty());
  ASSERT_EQ(c.latency_s.size(), 1u);
  EXPECT_EQ(c.latency_s[0], 0.0);  // on at the onset already (the episode figure)
}

TEST(ApproachLatency, ASwitchOnSoonerThanTheDeviceCanReactIsEarly) {
  // the phone needs 0.15 s from capture to vibration (ApproachParams::min_delay_s): on at 3.1 s,
  // 0.1 s after the 3.0 s crossing, comes from a frame taken before it (issue 24: the 0.02 s
  // "latencies" of office_clutter)
  ApproachParams phone;
  phone.min_delay_s = 0.15;
  const TimingCounts soon = TimingCountsOf(Approach(), {{3.1, true}}, 0, kLimitM, phone);
  EXPECT_EQ(soon.early_warnings, 1);
  EXPECT_TRUE(soon.approach_latency_s.empty());
  // on at 3.25 s: 0.25 s, a reaction to a frame after the crossing
  const TimingCounts later = TimingCountsOf(Approach(), {{3.25, true}}, 0, kLimitM, phone);
  EXPECT_EQ(later.early_warnings, 0);
  ASSERT_EQ(later.approach_latency_s.size(), 1u);
  EXPECT_NEAR(later.approach_latency_s[0], 0.25, 1e-9);
}

TEST(ApproachLatency, NoApproachWhenTheVibratorWasOnOrTheObstacleAppearedNear) {
  // on from 1.0 s to 1.5 s: within the second before the approach's start (0.8-1.8 s)
  const TimingCounts on_before =
      TimingCountsOf(Approach(), {{1.0, true}, {1.5, false}, {3.2, true}}, 0, kLimitM);
  EXPECT_EQ(on_before.episodes, 1);
  EXPECT_EQ(on_before.approaches, 0);
  // an obstacle in front at 1.2 m from the first frame on: never beyond 1.5 m before the onset
  const TimingCounts near = TimingCountsOf(Series({1.2, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2, 0.9, 0.9}),
                                           {{1.5, true}}, 0, kLimitM);
  EXPECT_EQ(near.episodes, 1);
  EXPECT_EQ(near.approaches, 0);
  // the approach's start needs quiet_s of frames before it: frame 1 (0.2 s) is too early
  const TimingCounts early_start =
      TimingCountsOf(Series({2.0, 1.6, 1.2, 0.9}), {{0.7, true}}, 0, kLimitM);
  EXPECT_EQ(early_start.approaches, 0);
}

TEST(ApproachLatency, AnApproachWithoutVibrationIsMissedAndMergesAddUp) {
  const TimingCounts missed = TimingCountsOf(Approach(), {}, 0, kLimitM);
  EXPECT_EQ(missed.approaches, 1);
  EXPECT_EQ(missed.missed_approaches, 1);
  TimingCounts pooled = TimingCountsOf(Approach(), {{3.25, true}}, 0, kLimitM);
  pooled.Add(missed);
  pooled.Add(TimingCountsOf(Approach(), {{3.1, true}}, 0, kLimitM));
  EXPECT_EQ(pooled.approaches, 3);
  EXPECT_EQ(pooled.missed_approaches, 1);
  ASSERT_EQ(pooled.approach_latency_s.size(), 2u);
  EXPECT_NEAR(pooled.approach_latency_s[0], 0.1, 1e-9);  // ascending after the merge: 3.1 - 3.0
  EXPECT_NEAR(*FiguresOf(pooled).approach_max_s, 0.25, 1e-9);
}

}  // namespace
}  // namespace vwc::eval
