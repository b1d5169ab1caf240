// The regression baseline (issue 4 §3, §6): a run equal to its baseline passes, a planted
// regression exits 3 naming the scene, method and metric.
#include "eval/baseline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "core/input/input_checks.h"
#include "core/input/json_file.h"
#include "scenes/scene_file.h"
#include "tests/eval/report_fixture.h"

namespace vwc::eval {
namespace {

namespace fs = std::filesystem;
using testing::AllMethods;
using testing::CountsOf;
using testing::ReportOf;
using testing::SceneOf;

Report TwoScenes(std::int64_t carpet_tp) {
  // floor IoU 90 / 100 on both scenes (TP 90, FP 5, FN 5), unless carpet_far's TP is changed
  return ReportOf(
      {SceneOf("carpet_far", 1,
               {CountsOf(carpet_tp, 5, 5, 50), CountsOf(90, 5, 5, 50), CountsOf(90, 5, 5, 50)},
               AllMethods()),
       SceneOf("stairs_up", 1,
               {CountsOf(90, 5, 5, 50), CountsOf(90, 5, 5, 50), CountsOf(90, 5, 5, 50)},
               AllMethods())},
      AllMethods());
}

TEST(Baseline, SameRunPasses) {
  const Report r = TwoScenes(90);
  const BaselineComparison c = CompareToBaseline(r, BaselineOf(r));
  EXPECT_TRUE(c.Passed()) << c.FullReport();
  EXPECT_EQ(c.ExitStatus(), 0);
  EXPECT_GT(c.compared, 0);
}

TEST(Baseline, PlantedRegressionExitsThreeNamingTheScene) {
  const Baseline baseline = BaselineOf(TwoScenes(90));
  // carpet_far combined drops from IoU 90/100 to 45/55 (TP 45): far beyond the 0.01 tolerance
  const BaselineComparison c = CompareToBaseline(TwoScenes(45), baseline);
  EXPECT_EQ(c.ExitStatus(), 3);  // DESIGN.md: 3 regression below baseline
  ASSERT_FALSE(c.regressions.empty());
  for (const Regression& r : c.regressions) {
    EXPECT_EQ(r.scene, "carpet_far");
    EXPECT_EQ(r.method, "combined");
  }
  EXPECT_NE(c.FullReport().find("carpet_far combined floor_iou"), std::string::npos)
      << c.FullReport();
  EXPECT_EQ(c.FullReport().find("stairs_up"), std::string::npos);
}

TEST(Baseline, WithinToleranceIsNoRegression) {
  // TP 90 -> 89: IoU 0.900 -> 0.8990 (89 / 99), a drop of 0.001 < 0.01
  const BaselineComparison c = CompareToBaseline(TwoScenes(89), BaselineOf(TwoScenes(90)));
  EXPECT_TRUE(c.Passed()) << c.FullReport();
}

TEST(Baseline, LowerIsBetterMetricsRegressUpwards) {
  // one more missed warning frame than the baseline is within its tolerance of 1, two are not
  Report run = TwoScenes(90);
  const Baseline baseline = BaselineOf(run);
  run.scenes[1].methods[2].counts.missed_warnings += 2;
  const BaselineComparison c = CompareToBaseline(run, baseline);
  ASSERT_EQ(c.regressions.size(), 1u) << c.FullReport();
  EXPECT_EQ(c.regressions[0].scene, "stairs_up");
  EXPECT_EQ(c.regressions[0].method, "ransac");
  EXPECT_EQ(c.regressions[0].metric, "missed_warnings");
}

TEST(Baseline, TimedMetricsRegressUnderTheSameTimingOnly) {
  // the warning comes 5 cm nearer than the baseline's 0.7 m (tolerance 2 cm), and 2 more
  // frames are missed with the device's timing (tolerance 1)
  Report run = TwoScenes(90);
  const Baseline baseline = BaselineOf(run);
  TimingCounts& t = run.scenes[0].methods[1].counts.timing;
  t.distance_at_warning_m = {0.65, 0.85};
  t.missed_warnings += 2;
  const BaselineComparison c = CompareToBaseline(run, baseline);
  ASSERT_EQ(c.regressions.size(), 2u) << c.FullReport();
  // in the baseline's (alphabetical) metric order
  EXPECT_EQ(c.regressions[0].metric, "min_distance_at_warning_m");
  EXPECT_EQ(c.regressions[0].method, "vdisparity");
  EXPECT_EQ(c.regressions[1].metric, "timed_missed_warnings");
  // under another timing profile the timed figures are not comparable: a note, no regression
  run.timing_profile = "zero";
  const BaselineComparison other = CompareToBaseline(run, baseline);
  EXPECT_TRUE(other.Passed()) << other.FullReport();
  EXPECT_NE(other.FullReport().find("timed metrics not compared"), std::string::npos);
}

TEST(Baseline, JsonRoundTrip) {
  const Baseline b = BaselineOf(TwoScenes(90));
  const Baseline back = BaselineFromJson(ToJson(b));
  EXPECT_EQ(ToJson(back), ToJson(b));
  EXPECT_TRUE(CompareToBaseline(TwoScenes(90), back).Passed());
}

TEST(Baseline, OtherSweepIsAnError) {
  // a baseline of the full scenes does not apply to a --frames 8 run
  Report run = TwoScenes(90);
  const Baseline baseline = BaselineOf(run);
  run.frames_limit = 8;
  EXPECT_THROW(CompareToBaseline(run, baseline), std::runtime_error);
}

TEST(Baseline, ABaselineOfOtherScenesIsAnError) {
  // issue 13: it passed with "0 values compared"
  Report run = TwoScenes(90);
  Baseline baseline = BaselineOf(run);
  baseline.values = {{"corridor", baseline.values.begin()->second}};  // another scene's figures
  try {
    CompareToBaseline(run, baseline);
    FAIL() << "a baseline sharing no value with the run passed";
  } catch (const input::InputError& e) {
    EXPECT_STREQ(e.what(),
                 "baseline: none of this run's scenes, methods or recordings is in it (0 values "
                 "compared); a baseline for other scenes?");
  }
}

TEST(Baseline, ASceneTheBaselineLacksFailsTheRun) {
  // issue 24: six library scenes were missing from the main job's baseline, each only a note
  Report run = TwoScenes(90);
  Baseline baseline = BaselineOf(run);
  baseline.values.erase("stairs_up");
  const BaselineComparison c = CompareToBaseline(run, baseline);
  EXPECT_FALSE(c.Passed());
  EXPECT_EQ(c.ExitStatus(), 3);  // DESIGN.md: 3 regression below baseline
  ASSERT_EQ(c.uncovered.size(), 1u);
  EXPECT_EQ(c.uncovered[0], "stairs_up: not in the baseline");
  EXPECT_NE(c.FullReport().find("unguarded: stairs_up"), std::string::npos) << c.FullReport();
  // a run of some of the baseline's scenes is guarded: it passes
  Report one = run;
  one.scenes.pop_back();
  EXPECT_TRUE(CompareToBaseline(one, BaselineOf(run)).Passed());
}

// A baseline of every metric family, with real recordings and speed ratios, for BaselineGaps.
Baseline Complete(const Report& run) {
  Baseline b = BaselineOf(run);
  for (const auto& [scene, methods] : b.values)
    for (const auto& [method, values] : methods) b.real["tum"][method]["floor_iou"] = 0.9;
  b.timing = "phab2pro";
  b.speed = SpeedRatios{};
  for (const char* m : {"combined", "vdisparity", "ransac"}) b.speed->ratio[m] = 1.0;
  // the hazards and timing families measured somewhere (TwoScenes has no hazards or episodes)
  b.values["carpet_far"]["combined"]["hazard_recall"] = 1.0;
  b.values["carpet_far"]["combined"]["approach_latency_p95_s"] = 0.3;
  return b;
}

TEST(BaselineGaps, ACompleteBaselineHasNone) {
  const Report run = TwoScenes(90);
  const std::vector<std::string> methods = {"combined", "vdisparity", "ransac"};
  EXPECT_EQ(BaselineGaps(Complete(run), {"carpet_far", "stairs_up"}, methods),
            std::vector<std::string>{});
}

TEST(BaselineGaps, NameEveryMissingSceneFamilyRecordingAndRatio) {
  const Report run = TwoScenes(90);
  const std::vector<std::string> methods = {"combined", "vdisparity", "ransac"};
  Baseline b = Complete(run);
  b.values["stairs_up"]["ransac"].erase("floor_iou");
  b.values.erase("carpet_far");                         // its hazards and timing values go with it
  for (auto& [method, values] : b.values["stairs_up"])  // and stairs_up has no hazard measured
    values["hazard_recall"] = values["false_hazard_frames"] = std::nullopt;
  b.real.clear();
  b.speed->ratio.erase("vdisparity");
  const std::vector<std::string> expected = {
      "carpet_far: not in the baseline",
      "stairs_up ransac: no floor_iou (floor)",
      "hazards: no measured value in any scene",
      "real: no real recordings",
      "speed vdisparity: no ratio",
  };
  EXPECT_EQ(BaselineGaps(b, {"carpet_far", "stairs_up"}, methods), expected);
  b.speed.reset();
  b.timing.clear();
  const std::vector<std::string> gaps = BaselineGaps(b, {"stairs_up"}, methods);
  EXPECT_NE(std::find(gaps.begin(), gaps.end(), "speed: no speed ratios"), gaps.end());
  EXPECT_NE(std::find(gaps.begin(), gaps.end(),
                      "timing: no timing profile (the timed metrics are skipped)"),
            gaps.end());
}

// The committed baselines (the main job's and the test command's) guard every library scene,
// method and metric family: a scene added to the library, or a method to the registry
// (core/method_registry.h), without a baseline fails here.
TEST(BaselineFiles, CoverEveryLibrarySceneMethodAndFamily) {
  std::vector<std::string> scenes;
  for (const scenes::LibraryEntry& e : scenes::ListLibrary()) scenes.push_back(e.name);
  ASSERT_GE(scenes.size(), 22u);  // the library of issue 14 on (vwc scenes)
  const std::vector<std::string> methods = core::MethodNames();  // every registered method
  for (const char* file : {"eval/baseline.json", "eval/baseline_ci.json"}) {
    const fs::path path = fs::path(VWC_SOURCE_DIR) / file;
    const input::JsonDocument doc = input::ReadJsonDocument(path);
    const Baseline b = BaselineFromJson(nlohmann::json(doc.value), path, doc.text);
    EXPECT_EQ(BaselineGaps(b, scenes, methods), std::vector<std::string>{})
        << file << ": regenerate with scripts/write_baselines.sh";
  }
}

// The sensitivity report (--ablate-sensor) rides along in the baseline; an effect whose floor
// IoU change moved by more than kAblationNoteIoU (0.02) is a note, never a regression.
TEST(Baseline, SensitivityReportChangesAreNotes) {
  // the shape eval/sensor_ablation.h writes (CheckAblationJson reads it so)
  auto ablation = [](double delta) {
    const nlohmann::json figures = {{"delta_floor_iou", delta},
                                    {"delta_missed_warnings", 0},
                                    {"delta_false_warnings", 0},
                                    {"delta_timed_missed_warnings", 0}};
    return nlohmann::json{
        {"full", nlohmann::json::object()},
        {"effects",
         {{{"effect", "dropout"}, {"active", true}, {"methods", {{"combined", figures}}}}}}};
  };
  Report r = TwoScenes(90);
  r.sensor_ablation = ablation(0.06);
  const Baseline b = BaselineFromJson(ToJson(BaselineOf(r)));  // written and read back
  EXPECT_EQ(b.sensor_ablation, r.sensor_ablation);
  // 0.06 -> 0.07: within 0.02, nothing to say
  r.sensor_ablation = ablation(0.07);
  EXPECT_TRUE(CompareToBaseline(r, b).notes.empty());
  // 0.06 -> 0.10: a note naming the effect and method, and still no regression
  r.sensor_ablation = ablation(0.10);
  const BaselineComparison c = CompareToBaseline(r, b);
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_NE(c.notes[0].find("sensor_ablation dropout combined"), std::string::npos);
  EXPECT_TRUE(c.Passed());
}

TEST(Baseline, UnknownMetricIsRejected) {
  nlohmann::json j = ToJson(BaselineOf(TwoScenes(90)));
  j["scenes"]["carpet_far"]["combined"]["floor_iuo"] = 0.5;
  EXPECT_THROW(BaselineFromJson(j), std::runtime_error);
}

}  // namespace
}  // namespace vwc::eval
