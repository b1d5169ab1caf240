// The runner on library scenes through the OSMesa renderer (label gl; issue 4 §2, §6): the same
// report for any --jobs, and a sharded run merged equal to the unsharded one. A GlRenderer that
// cannot open its OpenGL context throws out of RunEvaluation and fails the test with its message:
// nothing here skips (a skip would pass a broken install).
#include "eval/runner.h"

#include <gtest/gtest.h>

#include "eval/report.h"
#include "eval/sensor_ablation.h"
#include "renderer/sensor_profile.h"

namespace vwc::eval {
namespace {

// Two small scenes, three frames each, two seeds: four (scene, seed) units.
EvalOptions Small() {
  EvalOptions o;
  o.frames = 3;
  o.seeds = 2;
  o.progress = false;
  return o;
}

const std::vector<scenes::Scene>& Scenes() {
  static const std::vector<scenes::Scene> scenes = LoadScenes({"thin_poles", "stairs_down"});
  return scenes;
}

std::string Bytes(const Report& r) { return WithoutTiming(ToJson(r)).dump(); }

TEST(Runner, ReportIsTheSameForAnyNumberOfJobs) {
  EvalOptions one = Small(), two = Small();
  one.jobs = 1, two.jobs = 2;
  const EvalOutput a = RunEvaluation(Scenes(), one, {});
  const EvalOutput b = RunEvaluation(Scenes(), two, {});
  EXPECT_EQ(Bytes(a.report), Bytes(b.report));
  // every frame of every seed scored: 3 frames x 2 seeds per scene
  ASSERT_EQ(a.report.scenes.size(), 2u);
  EXPECT_EQ(a.report.scenes[0].Frames(), 6);
  EXPECT_EQ(a.report.scenes[0].seeds, (std::vector<std::uint64_t>{1, 2}));
  EXPECT_GT(a.report.scenes[0].methods[0].counts.valid_points, 0);
}

TEST(Runner, ShardsMergedEqualTheUnshardedRun) {
  EvalOptions whole = Small();
  const EvalOutput all = RunEvaluation(Scenes(), whole, {});
  // three shards over the four units: 0/3 gets units 0 and 3, 1/3 unit 1, 2/3 unit 2
  std::vector<Report> shards;
  for (int i = 0; i < 3; ++i) {
    EvalOptions o = Small();
    o.shard_index = i, o.shard_count = 3;
    const EvalOutput part = RunEvaluation(Scenes(), o, {});
    // through JSON, as `vwc report merge` reads them
    shards.push_back(ReportFromJson(ToJson(part.report)));
  }
  EXPECT_EQ(Bytes(MergeReports(shards)), Bytes(all.report));
}

TEST(Runner, DrawsTheWorstFramesThroughTheHooks) {
  EvalOptions o = Small();
  o.seeds = 1;
  o.methods = {core::MethodNamed("combined"), core::MethodNamed("ransac")};
  PictureHooks hooks;
  hooks.overlay_png = [](const core::GroundDetectionResult&) { return std::string("overlay"); };
  hooks.vdisparity_png = [](const core::GroundDetectionResult&) { return std::string("vd"); };
  const EvalOutput out = RunEvaluation(Scenes(), o, hooks);
  // per scene: the combined method's overlay and v-disparity map, RANSAC's overlay only
  EXPECT_EQ(out.pictures.size(), 2u * 3u);
  for (const SceneReport& s : out.report.scenes) {
    ASSERT_TRUE(s.methods[0].worst.has_value());
    EXPECT_FALSE(s.methods[0].worst->vdisparity_png.empty());
    EXPECT_TRUE(s.methods[1].worst->vdisparity_png.empty());
    EXPECT_EQ(s.methods[0].worst->true_m.size(), 72u);
  }
}

TEST(Runner, ZeroTimingIsTheLockstepRunAndTimingLeavesTheScoresAlone) {
  // wall_approach to its 48th frame (9.6 s): the wall comes within 1 m at about 8.5 s
  static const std::vector<scenes::Scene> wall = LoadScenes({"wall_approach"});
  EvalOptions zero;
  zero.frames = 48, zero.seeds = 1, zero.progress = false;
  zero.methods = {core::MethodNamed("combined")};
  zero.timing = core::ZeroTiming();
  EvalOptions phone = zero;
  phone.timing = core::Phab2ProTiming();
  const EvalOutput a = RunEvaluation(wall, zero), b = RunEvaluation(wall, phone);
  const Counts& z = a.report.scenes[0].methods[0].counts;
  const Counts& p = b.report.scenes[0].methods[0].counts;
  // zero: the timed vibrator is the lockstep one, frame by frame; nothing dropped
  EXPECT_GT(z.warning_frames_gt, 0);  // the truth asks near the wall
  EXPECT_EQ(z.timing.missed_warnings, z.missed_warnings);
  EXPECT_EQ(z.timing.frames_dropped, 0);
  EXPECT_GE(z.timing.episodes, 1);
  // phab2pro: 142 ms < 200 ms, nothing dropped either, but each warning comes later
  EXPECT_EQ(p.timing.frames_dropped, 0);
  EXPECT_GE(p.timing.missed_warnings, z.timing.missed_warnings);
  ASSERT_FALSE(p.timing.latency_s.empty());
  ASSERT_FALSE(z.timing.latency_s.empty());
  EXPECT_GT(p.timing.latency_s.back(), z.timing.latency_s.back());
  // the floor and CPH scores do not depend on the timing
  EXPECT_EQ(p.floor_tp, z.floor_tp);
  EXPECT_EQ(p.floor_fp, z.floor_fp);
  EXPECT_EQ(p.missed_warnings, z.missed_warnings);
  EXPECT_EQ(p.cph_error.counts, z.cph_error.counts);
}

// Issue 10 §1: the sensitivity report. One row per effect, in SensorEffectNames order; the
// effects the phab2pro profile has off (multipath, motion, pose) and ambient light without
// ambient were not run; each row that ran is that sweep's own report with the effect off.
TEST(SensorAblation, OneRunPerEffectTheProfileHasOn) {
  EvalOptions o = Small();
  o.seeds = 1;
  o.methods = {core::MethodNamed("ransac")};
  const EvalOutput out = RunEvaluation(Scenes(), o, {});
  const SensorAblation a = AblateSensor(Scenes(), o, out.report);
  const std::vector<std::string> names = renderer::SensorEffectNames();
  ASSERT_EQ(a.rows.size(), names.size());
  for (std::size_t k = 0; k < names.size(); ++k) {
    const AblationRow& row = a.rows[k];
    EXPECT_EQ(row.effect, names[k]);
    const bool off_in_profile = row.effect == "multipath" || row.effect == "motion" ||
                                row.effect == "pose" || row.effect == "ambient_light";
    EXPECT_EQ(row.active, !off_in_profile) << row.effect;
    ASSERT_EQ(row.methods.size(), row.active ? 1u : 0u) << row.effect;
  }
  // a row is the run with that effect off: dropout off, rerun directly, gives the same IoU
  EvalOptions no_dropout = o;
  no_dropout.sensor_effect_off = "dropout";
  const std::vector<AblationFigures> direct =
      AblationFiguresOf(RunEvaluation(Scenes(), no_dropout).report);
  const auto dropout = std::find(names.begin(), names.end(), "dropout") - names.begin();
  EXPECT_EQ(a.rows[dropout].methods[0].floor_iou, direct[0].floor_iou);
  // and the full figures are the report's own
  EXPECT_EQ(a.full[0].floor_iou, AblationFiguresOf(out.report)[0].floor_iou);
}

TEST(EvalOptions, RejectsImpossibleOptions) {
  EvalOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.shard_index = 2, o.shard_count = 2;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.methods = {core::MethodNamed("ransac"), core::MethodNamed("ransac")};
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("twice"), std::string::npos);
}

}  // namespace
}  // namespace vwc::eval
