// `vwc tune`'s search (eval/tune.h): the trials, the choice, the held-out run.
#include "eval/tune.h"

#include <gtest/gtest.h>

#include "eval/params_json.h"

namespace vwc::eval {
namespace {

TEST(TuneTrials, TrialZeroIsTheBaseAndTheOthersAreSeededDraws) {
  core::PipelineParams base;
  base.ground.line.canny_low = 17;  // any recognisable base
  EXPECT_EQ(ToJson(TrialParams(base, 1, 0)), ToJson(base));
  // a trial depends on (search seed, trial) alone: the same twice, another for another trial or
  // seed
  EXPECT_EQ(ToJson(TrialParams(base, 1, 5)), ToJson(TrialParams(base, 1, 5)));
  EXPECT_NE(ToJson(TrialParams(base, 1, 5)), ToJson(TrialParams(base, 1, 6)));
  EXPECT_NE(ToJson(TrialParams(base, 1, 5)), ToJson(TrialParams(base, 2, 5)));
}

// Every draw lies in the search space of TrialParams, and the thesis's constants stay as they
// are (issue 11 §1: f*B, 256 bins, +-1 deg, 0.8-1.3 m, 30 %, 7 cm, 5 deg).
TEST(TuneTrials, DrawsStayInTheSearchSpaceAndLeaveTheThesisConstants) {
  const core::PipelineParams base;
  for (int t = 1; t <= 200; ++t) {
    const core::PipelineParams p = TrialParams(base, 7, t);
    const core::LineSearchParams& l = p.ground.line;
    EXPECT_GE(l.canny_low, 5);
    EXPECT_LE(l.canny_low, 60);
    EXPECT_GE(l.canny_high, 2 * l.canny_low - 0.5);  // 2-4 x the low one, rounded
    EXPECT_LE(l.canny_high, 4 * l.canny_low + 0.5);
    EXPECT_GE(l.hough_votes_per_row, 0.05);
    EXPECT_LE(l.hough_votes_per_row, 0.25);
    EXPECT_GE(p.ground.ransac.distance_threshold_m, 0.01);
    EXPECT_LE(p.ground.ransac.distance_threshold_m, 0.06);
    EXPECT_GE(p.cph.min_count, 1);
    EXPECT_LE(p.cph.min_count, 6);
    EXPECT_EQ(l.window_deg, base.ground.line.window_deg);
    EXPECT_EQ(l.min_height_m, base.ground.line.min_height_m);
    EXPECT_EQ(l.max_height_m, base.ground.line.max_height_m);
    EXPECT_EQ(p.ground.vdisparity.focal_baseline_m, base.ground.vdisparity.focal_baseline_m);
    EXPECT_EQ(p.ground.vdisparity.bins, base.ground.vdisparity.bins);
    EXPECT_EQ(p.ground.ransac.min_inlier_fraction, base.ground.ransac.min_inlier_fraction);
    EXPECT_EQ(p.ground.classify.floor_band_m, base.ground.classify.floor_band_m);
    EXPECT_EQ(p.cph.angle_bins, base.cph.angle_bins);
  }
}

TEST(TuneOptions, RejectsOverlappingSeedsAndAnEmptyBudget) {
  TuneOptions o;  // training 1-3, test 4-6
  EXPECT_TRUE(o.IsValid(nullptr));
  o.test_seed = 3;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("overlap"), std::string::npos);
  o.test_seed = 4, o.budget = 0;
  EXPECT_FALSE(o.IsValid(&why));
}

// A small search: the choice is the best feasible trial on the training seeds, and the
// held-out run scores every method with the chosen and the base set.
TEST(Tune, ChoosesTheBestFeasibleTrialAndScoresItOnHeldOutSeeds) {
  const std::vector<scenes::Scene> scenes = LoadScenes({"carpet_far"});
  TuneOptions o;
  o.base.frames = 3, o.base.jobs = 1, o.base.progress = false;
  o.train_seed = 1, o.train_seeds = 1, o.test_seed = 2, o.test_seeds = 1;
  o.budget = 3;
  const TuneResult r = RunTune(scenes, o);
  ASSERT_EQ(r.trials.size(), 3u);
  for (const TrialResult& t : r.trials) {
    if (!t.feasible) continue;
    EXPECT_LE(t.train.floor_iou.value_or(0), r.trials[r.best].train.floor_iou.value_or(0));
  }
  EXPECT_EQ(r.test_best.methods, o.base.methods);  // every method on the held-out seed
  EXPECT_EQ(r.test_best.seed, 2u);
  const nlohmann::ordered_json j = TuneJson(r, o);
  EXPECT_EQ(j["best_trial"], r.best);
  EXPECT_EQ(j["trials"].size(), 3u);
  EXPECT_TRUE(j["test"]["best"].contains("combined"));
}

}  // namespace
}  // namespace vwc::eval
