// Known answers of the evaluation's metrics (issue 4 §6): a perfect prediction scores 1, an
// inverted one 0, a hand-counted confusion matrix, the pooled median, the warning verdicts.
#include "eval/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace vwc::eval {
namespace {

using core::PointLabel;

constexpr double kInf = std::numeric_limits<double>::infinity();

// A frame's truth by hand: point i is floor where `floor[i]`, an obstacle otherwise.
FrameTruth TruthOf(const std::vector<bool>& floor) {
  FrameTruth t;
  for (bool f : floor)
    t.points.push_back({f ? TruthKind::kFloor : TruthKind::kObstacle, false, false});
  t.cph.nearest_m.assign(72, kInf);
  t.heading_deg = 270;  // looking along -z (core/warnings.h)
  return t;
}

// A pipeline result by hand: the labels, and an empty CPH of 72 sectors.
core::FrameResult ResultOf(const std::vector<PointLabel>& labels) {
  core::FrameResult r;
  r.ground.labels = labels;
  r.cph.nearest_index.assign(72, -1);
  r.device.heading_deg = 270;
  return r;
}

TEST(FloorMetrics, PerfectPredictionScoresOne) {
  // every floor point called floor, every obstacle an obstacle
  const FrameTruth truth = TruthOf({true, true, false, true, false});
  const core::FrameResult r =
      ResultOf({PointLabel::kFloor, PointLabel::kFloor, PointLabel::kObstacle, PointLabel::kFloor,
                PointLabel::kObstacle});
  const Metrics m = MetricsOf(ScoreFrame(r, truth, {}, {}).counts);
  EXPECT_DOUBLE_EQ(*m.floor_iou, 1.0);
  EXPECT_DOUBLE_EQ(*m.floor_precision, 1.0);
  EXPECT_DOUBLE_EQ(*m.floor_recall, 1.0);
  EXPECT_DOUBLE_EQ(*m.floor_f1, 1.0);
  EXPECT_DOUBLE_EQ(*m.obstacle_recall, 1.0);
}

TEST(FloorMetrics, InvertedPredictionScoresZero) {
  // floor called obstacle and obstacles called floor
  const FrameTruth truth = TruthOf({true, true, false, true, false});
  const core::FrameResult r =
      ResultOf({PointLabel::kObstacle, PointLabel::kObstacle, PointLabel::kFloor,
                PointLabel::kObstacle, PointLabel::kFloor});
  const Metrics m = MetricsOf(ScoreFrame(r, truth, {}, {}).counts);
  EXPECT_DOUBLE_EQ(*m.floor_iou, 0.0);
  EXPECT_DOUBLE_EQ(*m.floor_precision, 0.0);
  EXPECT_DOUBLE_EQ(*m.floor_recall, 0.0);
  EXPECT_DOUBLE_EQ(*m.floor_f1, 0.0);
  EXPECT_DOUBLE_EQ(*m.obstacle_recall, 0.0);
}

TEST(FloorMetrics, HandCountedConfusionMatrix) {
  // 10 points: truth F F F F O O O O O -, prediction F F F O F F O O O F (- = no return)
  const FrameTruth truth =
      TruthOf({true, true, true, true, false, false, false, false, false, true});
  const core::FrameResult r =
      ResultOf({PointLabel::kFloor, PointLabel::kFloor, PointLabel::kFloor, PointLabel::kObstacle,
                PointLabel::kFloor, PointLabel::kFloor, PointLabel::kObstacle,
                PointLabel::kObstacle, PointLabel::kObstacle, PointLabel::kNoReturn});
  const Counts c = ScoreFrame(r, truth, {}, {}).counts;
  // counted by hand: TP 3, FN 1, FP 2, TN 3; the point without a return is not scored
  EXPECT_EQ(c.floor_tp, 3);
  EXPECT_EQ(c.floor_fn, 1);
  EXPECT_EQ(c.floor_fp, 2);
  EXPECT_EQ(c.floor_tn, 3);
  EXPECT_EQ(c.valid_points, 9);
  const Metrics m = MetricsOf(c);
  EXPECT_DOUBLE_EQ(*m.floor_iou, 3.0 / 6.0);        // TP / (TP + FP + FN)
  EXPECT_DOUBLE_EQ(*m.floor_precision, 3.0 / 5.0);  // TP / (TP + FP)
  EXPECT_DOUBLE_EQ(*m.floor_recall, 3.0 / 4.0);     // TP / (TP + FN)
  EXPECT_DOUBLE_EQ(*m.floor_f1, 6.0 / 9.0);         // 2 TP / (2 TP + FP + FN)
  EXPECT_DOUBLE_EQ(*m.obstacle_recall, 3.0 / 5.0);  // TN / (TN + FP)
}

TEST(FloorMetrics, ExcludedPointsAreNotScored) {
  // a flying pixel (excluded) called floor changes no ratio, it is only counted
  FrameTruth truth = TruthOf({true, false});
  truth.points.push_back({TruthKind::kExcluded, false, false});
  const core::FrameResult r =
      ResultOf({PointLabel::kFloor, PointLabel::kObstacle, PointLabel::kFloor});
  const Counts c = ScoreFrame(r, truth, {}, {}).counts;
  EXPECT_EQ(c.excluded_points, 1);
  EXPECT_EQ(c.floor_fp, 0);
  EXPECT_DOUBLE_EQ(*MetricsOf(c).floor_iou, 1.0);
}

TEST(FloorMetrics, UndefinedRatiosAreEmpty) {
  // no floor in the truth and none predicted: IoU 0 / 0 is not a number, it is absent
  const Metrics m =
      MetricsOf(ScoreFrame(ResultOf({PointLabel::kObstacle}), TruthOf({false}), {}, {}).counts);
  EXPECT_FALSE(m.floor_iou.has_value());
  EXPECT_FALSE(m.obstacle_recall_2m.has_value());
  EXPECT_DOUBLE_EQ(*m.obstacle_recall, 1.0);
}

TEST(ObstacleMetrics, NearRecallCountsOnlyTrueObstaclesWithin2m) {
  // three obstacles, two near (one of them called floor), one far
  FrameTruth truth = TruthOf({false, false, false});
  truth.points[0].near = truth.points[1].near = true;
  const core::FrameResult r =
      ResultOf({PointLabel::kObstacle, PointLabel::kFloor, PointLabel::kFloor});
  const Metrics m = MetricsOf(ScoreFrame(r, truth, {}, {}).counts);
  EXPECT_DOUBLE_EQ(*m.obstacle_recall_2m, 1.0 / 2.0);
  EXPECT_DOUBLE_EQ(*m.obstacle_recall, 1.0 / 3.0);
}

TEST(ErrorHistogram, MedianIsTheLowerMedianAtBinCentres) {
  ErrorHistogram h;
  // |errors| 0.012, 0.031 (negative), 0.100 m: the median is 0.031, in the 5 mm bin [0.030,
  // 0.035), reported at its centre 0.0325
  for (double e : {0.012, -0.031, 0.100}) h.Add(e);
  EXPECT_EQ(h.Total(), 3);
  EXPECT_NEAR(*h.Median(), 0.0325, 1e-12);
  // a fourth sample makes the lower median the second smallest, still 0.031
  h.Add(0.2);
  EXPECT_NEAR(*h.Median(), 0.0325, 1e-12);
  EXPECT_FALSE(ErrorHistogram{}.Median().has_value());
}

TEST(ErrorHistogram, MergedHistogramsEqualOnePooledHistogram) {
  ErrorHistogram a, b, pooled;
  for (double e : {0.01, 0.5, 2.0}) a.Add(e), pooled.Add(e);
  for (double e : {0.02, 12.0}) b.Add(e), pooled.Add(e);  // 12 m lands in the last bin (10 m)
  a.Merge(b);
  EXPECT_EQ(a.counts, pooled.counts);
  EXPECT_NEAR(*a.Median(), *pooled.Median(), 0);
}

// A CPH with one occupied sector: sector k at disparity index i (Eq. 3.5: r = 0.2 * 255 / i).
void OccupySector(core::FrameResult& r, int k, int i) {
  r.cph.nearest_index[k] = i;
  r.cph.centroids.push_back(core::CentroidOf(k, i, {}));
}

TEST(CphError, ComparesSectorsOccupiedInBoth) {
  FrameTruth truth = TruthOf({});
  truth.cph.nearest_m[54] = 0.9;  // straight ahead (beta 270-275)
  truth.cph.nearest_m[10] = 3.0;  // the pipeline sees nothing there: not compared
  core::FrameResult r = ResultOf({});
  OccupySector(r, 54, 51);  // 0.2 * 255 / 51 = 1.0 m (Eq. 3.5)
  OccupySector(r, 30, 51);  // the truth has nothing there: not compared
  const FrameScore s = ScoreFrame(r, truth, {}, {});
  EXPECT_EQ(s.counts.cph_error.Total(), 1);
  // |1.0 - 0.9| = 0.1 m, in the bin [0.100, 0.105) or [0.095, 0.100) by rounding: within 5 mm
  EXPECT_NEAR(*MetricsOf(s.counts).cph_error_m, 0.1, 0.005);
}

TEST(Warnings, MissedWhenTheTruthAsksAndTheModuleIsOff) {
  FrameTruth truth = TruthOf({});
  truth.asks_warning = true, truth.clear = false;
  const Counts c = ScoreFrame(ResultOf({}), truth, {}, {}).counts;
  EXPECT_EQ(c.warning_frames_gt, 1);
  EXPECT_EQ(c.missed_warnings, 1);
  EXPECT_EQ(c.false_warnings, 0);
}

TEST(Warnings, FalseWhenOnWhileTheTruthIsClear) {
  // an obstacle 1 m straight ahead in the CPH (sector 54 at heading 270), nothing in the truth
  core::FrameResult r = ResultOf({});
  OccupySector(r, 54, 51);
  const FrameScore s = ScoreFrame(r, TruthOf({}), {}, {});
  EXPECT_TRUE(s.tactile_on);
  EXPECT_EQ(s.counts.false_warnings, 1);
  EXPECT_EQ(s.counts.missed_warnings, 0);
}

TEST(Warnings, NeitherWithinTheMargin) {
  // the truth has an obstacle at 1.1 m: not asking (> 1 m) but not clear (<= 1 m + 0.25 m)
  FrameTruth truth = TruthOf({});
  truth.asks_warning = false, truth.clear = false;
  core::FrameResult r = ResultOf({});
  OccupySector(r, 54, 51);
  const Counts c = ScoreFrame(r, truth, {}, {}).counts;
  EXPECT_EQ(c.false_warnings, 0);
  EXPECT_EQ(c.missed_warnings, 0);
  EXPECT_EQ(c.warning_frames_on, 1);
}

TEST(ProtocolParams, RejectsImpossibleValues) {
  ProtocolParams p;
  std::string why;
  EXPECT_TRUE(p.IsValid(&why));
  p.near_radius_m = 0;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("near_radius_m"), std::string::npos);
}

}  // namespace
}  // namespace vwc::eval
