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

}  // namespace
}  // namespace vwc::eval
