#include "eval/hazard_truth.h"

#include <gtest/gtest.h>

#include <cmath>

#include "scenes/builders.h"

namespace vwc::eval {
namespace {

using scenes::SemanticClass;

// A scene of the given objects (each a mesh and a class), built in the test.
scenes::Scene SceneOf(std::vector<std::pair<scenes::TriangleMesh, SemanticClass>> parts) {
  scenes::Scene scene;
  std::uint16_t id = 1;
  for (auto& [mesh, semantic] : parts) {
    scenes::SceneObject o;
    o.id = id++, o.semantic = semantic, o.mesh = std::move(mesh);
    scene.objects.push_back(std::move(o));
  }
  return scene;
}

// The CPH's heading of a device facing world +y: beta = atan2(-y, x) = 270 (core/frames.h).
constexpr double kFacingPlusY = 270;

TEST(HazardMap, FloorEndingAheadIsADrop) {
  // floor for y < 2, a level 0.5 m lower beyond
  const HazardMap map(SceneOf({{scenes::MakeFloor({{-2, -1, 2, 2}}), SemanticClass::kFloor},
                               {scenes::MakeFloor({{-2, 2, 2, 6}}, -0.5), SemanticClass::kFloor}}));
  const TrueHazard h = map.Ahead({0, 0}, kFacingPlusY);
  EXPECT_EQ(h.kind, core::HazardKind::kDrop);
  EXPECT_NEAR(h.distance_m, 2.0, 0.02);  // to one 2 cm cell (HazardTruthParams::cell_m)
  EXPECT_NEAR(h.drop_m, 0.5, 1e-6);      // the two floors' heights
}

TEST(HazardMap, NoFloorAtAllIsADropOfUnknownDepth) {
  const HazardMap map(SceneOf({{scenes::MakeFloor({{-2, -1, 2, 1.5}}), SemanticClass::kFloor}}));
  const TrueHazard h = map.Ahead({0, 0}, kFacingPlusY);
  EXPECT_EQ(h.kind, core::HazardKind::kDrop);
  EXPECT_NEAR(h.distance_m, 1.5, 0.02);  // the floor's end, to one cell
  EXPECT_TRUE(std::isinf(h.drop_m));     // nothing below
}

TEST(HazardMap, FloorBeyondTheRangeOrSectorIsNotSeen) {
  const HazardMap map(SceneOf({{scenes::MakeFloor({{-2, -1, 2, 3.5}}), SemanticClass::kFloor}}));
  // 3.5 m ahead is beyond the 3 m range (HazardTruthParams::range_m)
  EXPECT_FALSE(map.Ahead({0, 0}, kFacingPlusY).Present());
  // looking along +x (beta = 0), the floor ends 2 m away
  EXPECT_NEAR(map.Ahead({0, 0}, 0).distance_m, 2.0, 0.02);
}

TEST(HazardMap, WallBlocksTheWayBeforeTheEdge) {
  // a wall across at y = 1 hides the floor's end at y = 2 (one cannot walk there)
  scenes::WallSpec wall;
  wall.a_m = {-2, 1}, wall.b_m = {2, 1};
  const HazardMap map(SceneOf({{scenes::MakeFloor({{-2, -1, 2, 2}}), SemanticClass::kFloor},
                               {scenes::MakeWall(wall), SemanticClass::kWall}}));
  EXPECT_FALSE(map.Ahead({0, 0}, kFacingPlusY).Present());
  // the wall's faces, 5 cm either side of its line (WallSpec::thickness_m = 0.1)
  EXPECT_TRUE(map.BlockedAt({0, 0.95}));
  EXPECT_TRUE(map.BlockedAt({0, 1.05}));
}

TEST(HazardMap, RampIsNoHazardButStairsUpAre) {
  scenes::RampSpec ramp;
  ramp.start_m = {0, 1}, ramp.length_m = 3, ramp.width_m = 4, ramp.rise_m = 0.25;
  const HazardMap ramped(SceneOf({{scenes::MakeFloor({{-2, -1, 2, 1}}), SemanticClass::kFloor},
                                  {scenes::MakeRamp(ramp), SemanticClass::kRamp}}));
  // the ramp rises by 0.25 / 3 m x 2 cm = 1.7 mm per cell: no step anywhere on it
  EXPECT_FALSE(ramped.Ahead({0, 0}, kFacingPlusY).Present());
  scenes::StairsSpec stairs;
  stairs.start_m = {0, 1.2}, stairs.width_m = 4;
  const HazardMap stepped(SceneOf({{scenes::MakeFloor({{-2, -1, 2, 6}}), SemanticClass::kFloor},
                                   {scenes::MakeStairs(stairs), SemanticClass::kStairsUp}}));
  const TrueHazard h = stepped.Ahead({0, 0}, kFacingPlusY);
  EXPECT_EQ(h.kind, core::HazardKind::kStepUp);
  EXPECT_NEAR(h.distance_m, 1.2, 0.02);  // the first riser, StairsSpec::start_m
  EXPECT_NEAR(h.drop_m, 0.17, 1e-4);     // one rise (StairsSpec::rise_m)
}

// A frame of the hazard metrics: true hazard at `true_m` (none: < 0), reported or not.
HazardSample Sample(double true_m, bool reported, double drop_m = 0.5) {
  HazardSample s;
  if (true_m >= 0) {
    s.truth.kind = core::HazardKind::kDrop, s.truth.distance_m = true_m, s.truth.drop_m = drop_m;
    s.truth_lenient = s.truth;
  }
  if (reported) s.detected.kind = core::HazardKind::kDrop, s.detected.distance_m = true_m + 0.1;
  return s;
}

TEST(HazardCounts, ScoresFramesAndApproaches) {
  // an approach from 2.9 m, first reported at 2.3 m; a clear frame with a false report; a
  // second approach from 1.0 m, never reported
  const HazardCounts c =
      HazardCountsOf({Sample(2.9, false), Sample(2.6, false), Sample(2.3, true), Sample(2.0, true),
                      Sample(-1, true), Sample(-1, false), Sample(1.0, false), Sample(0.8, false)});
  EXPECT_EQ(c.frames_gt, 6);          // the frames with a true hazard
  EXPECT_EQ(c.frames_detected, 2);    // 2.3 and 2.0
  EXPECT_EQ(c.frames_clear, 2);       // the two without
  EXPECT_EQ(c.false_frames, 1);       // one of them reported
  EXPECT_EQ(c.approaches, 2);         // two runs of true hazards
  EXPECT_EQ(c.approaches_warned, 1);  // the first
  EXPECT_EQ(c.goal_approaches, 1);    // only the first starts beyond 1.5 m (HazardProtocol)
  EXPECT_EQ(c.goal_met, 1);           // and was first reported at 2.3 >= 1.5 m
  ASSERT_EQ(c.first_warning_m.size(), 1u);
  EXPECT_DOUBLE_EQ(c.first_warning_m[0], 2.3);
  const HazardFigures f = FiguresOf(c);
  EXPECT_DOUBLE_EQ(*f.recall, 2.0 / 6.0);
  EXPECT_DOUBLE_EQ(*f.false_rate, 0.5);
  EXPECT_NEAR(*f.distance_error_m, 0.1, 1e-12);  // every report 0.1 m beyond the truth
}

TEST(HazardCounts, SmallDropsAreNotTheGoals) {
  // a 0.12 m kerb (scenes/library/kerb_drop.yaml) is a hazard but under the goal's 0.15 m
  const HazardCounts c = HazardCountsOf({Sample(2.5, true, 0.12), Sample(2.3, true, 0.12)});
  EXPECT_EQ(c.approaches, 1);
  EXPECT_EQ(c.goal_approaches, 0);
}

TEST(HazardCounts, MergesAsOneRun) {
  const HazardCounts a = HazardCountsOf({Sample(2.9, false), Sample(2.3, true)});
  const HazardCounts b = HazardCountsOf({Sample(1.9, true), Sample(-1, true)});
  HazardCounts both = a;
  both.Add(b);
  EXPECT_EQ(both.frames_gt, 3);
  EXPECT_EQ(both.approaches, 2);
  EXPECT_EQ(both.first_warning_m, (std::vector<double>{1.9, 2.3}));  // pooled, ascending
}

}  // namespace
}  // namespace vwc::eval
