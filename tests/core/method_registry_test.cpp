// The method registry (core/method_registry.h): the four methods in the reports' order, dispatch
// through it the same as each method's own steps, and the v-disparity method's "no plane".
#include "core/method_registry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "tests/core/floor_frame.h"

namespace vwc::core {
namespace {

// The frame of these tests: every pixel on a floor 1.1 m below a device tilted 40 deg down (a
// holding height inside the thesis's 0.8-1.3 m, §3.1).
constexpr double kHeightM = 1.1;
SensorFrame Floor() { return FloorFrame(kHeightM, 40); }

GroundDetectionParams ParamsOf(Method m) {
  GroundDetectionParams p;
  p.method = m;
  p.line.mode = WindowMode::kGeometric;  // the window from the intrinsics (the test's camera)
  return p;
}

// A method's labels as its own steps give them, without the registry (core/methods/*.cpp,
// core/adaptive_ground.cpp).
GroundDetectionResult DirectCall(const SensorFrame& f, const GroundDetectionParams& p) {
  const std::string_view name = MethodName(p.method);
  if (name == "adaptive") {
    FloorTracker tracker;
    return DetectGroundAdaptive(f, p, tracker);
  }
  GroundDetectionResult r = BeginDetection(f, p.method);
  if (name == "ransac") {
    r.candidates = AllValid(r.labels);
    FitAndClassify(f, p, r);
    return r;
  }
  if (!FindLineCandidates(f, p, r)) return r;
  if (name == "combined") FitAndClassify(f, p, r);
  if (name == "vdisparity") {
    for (std::int32_t i : r.candidates) r.labels[i] = PointLabel::kFloor;
    r.plane.verdict = PlaneVerdict::kAccepted;
  }
  return r;
}

int Count(const std::vector<PointLabel>& labels, PointLabel l) {
  return static_cast<int>(std::count(labels.begin(), labels.end(), l));
}

TEST(MethodRegistry, ListsTheFourMethodsInTheReportsOrder) {
  // §5.1's three in the order of its tables, then ours: the order of every report and baseline
  const std::vector<std::string> expected = {"combined", "vdisparity", "ransac", "adaptive"};
  EXPECT_EQ(MethodNames(), expected);
  ASSERT_EQ(AllMethods().size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const Method m = AllMethods()[i];
    EXPECT_EQ(m.Index(), static_cast<int>(i));
    EXPECT_EQ(MethodName(m), expected[i]);
    EXPECT_EQ(MethodFromName(expected[i]), m);
    EXPECT_FALSE(MethodInfo(m).description.empty()) << expected[i];
    EXPECT_NE(MethodInfo(m).detect, nullptr) << expected[i];
  }
  // the thesis's method runs when none is chosen (PipelineParams' default)
  EXPECT_EQ(DefaultMethod(), MethodNamed("combined"));
  EXPECT_EQ(GroundDetectionParams{}.method, MethodNamed("combined"));
  // a name no method has
  EXPECT_FALSE(MethodFromName("hough").has_value());
  EXPECT_THROW(MethodNamed("hough"), std::invalid_argument);
}

TEST(MethodRegistry, NamesTheParameterGroupsEachMethodReads) {
  using Groups = std::vector<std::string_view>;
  // the thesis's pipeline reads every stage's struct (GroundDetectionParams, PIPELINE.md 2-7)
  EXPECT_EQ(MethodInfo(MethodNamed("combined")).parameter_groups,
            (Groups{"vdisparity", "line", "mask", "ransac", "classify"}));
  // v-disparity alone stops at the mask (step 5); RANSAC alone starts at step 6
  EXPECT_EQ(MethodInfo(MethodNamed("vdisparity")).parameter_groups,
            (Groups{"vdisparity", "line", "mask"}));
  EXPECT_EQ(MethodInfo(MethodNamed("ransac")).parameter_groups, (Groups{"ransac", "classify"}));
  // adaptive reads the thesis's stages and its own group (core/adaptive_ground.h)
  EXPECT_EQ(MethodInfo(MethodNamed("adaptive")).parameter_groups.back(), "adaptive");
  // RANSAC alone makes no v-disparity map (no picture of it in run and eval)
  EXPECT_FALSE(MethodInfo(MethodNamed("ransac")).vdisparity_image);
  EXPECT_TRUE(MethodInfo(MethodNamed("combined")).vdisparity_image);
}

TEST(MethodRegistry, DispatchGivesTheLabelsOfTheDirectCall) {
  const SensorFrame f = Floor();
  for (Method m : AllMethods()) {
    const GroundDetectionParams p = ParamsOf(m);
    const GroundDetectionResult via_registry = DetectGround(f, p);
    const GroundDetectionResult direct = DirectCall(f, p);
    EXPECT_EQ(via_registry.method, m);
    EXPECT_EQ(via_registry.labels, direct.labels) << MethodName(m);
    EXPECT_EQ(via_registry.plane.verdict, direct.plane.verdict) << MethodName(m);
    EXPECT_EQ(via_registry.plane.coefficients.has_value(), direct.plane.coefficients.has_value());
    // every method finds this floor (all of the frame is floor)
    EXPECT_EQ(via_registry.plane.verdict, PlaneVerdict::kAccepted) << MethodName(m);
    EXPECT_GT(Count(via_registry.labels, PointLabel::kFloor), 0) << MethodName(m);
    // the dispatch adds the obstacle cloud: one point per obstacle label (PIPELINE.md step 8)
    EXPECT_EQ(static_cast<int>(via_registry.obstacles_gl.size()),
              Count(via_registry.labels, PointLabel::kObstacle))
        << MethodName(m);
  }
}

TEST(MethodRegistry, OnlyAdaptiveKeepsStateBetweenFrames) {
  const SensorFrame f = Floor();
  for (Method m : AllMethods()) {
    MethodState state;
    DetectGround(f, ParamsOf(m), &state);
    // what the entry says it keeps is what it keeps: adaptive its FloorTracker, the rest nothing
    EXPECT_EQ(state.Empty(), MethodInfo(m).state.empty()) << MethodName(m);
  }
  MethodState state;
  DetectGround(f, ParamsOf(MethodNamed("adaptive")), &state);
  EXPECT_TRUE(state.Get<FloorTracker>().HasPlane());  // the floor it found, for the next frame
  state.Reset();
  EXPECT_TRUE(state.Empty());
}

TEST(VDisparityMethod, AcceptsItsMaskWithoutAPlane) {
  const SensorFrame f = Floor();
  const GroundDetectionResult v = DetectGround(f, ParamsOf(MethodNamed("vdisparity")));
  // the mask decides floor (§5.1 "v-disparity only"): accepted, and no plane at all
  EXPECT_EQ(v.plane.verdict, PlaneVerdict::kAccepted);
  EXPECT_FALSE(v.plane.coefficients.has_value());
  EXPECT_GT(v.plane.input_points, 0);  // the mask's candidates
  // the combined method on the same frame fits the floor 1.1 m below (|n| = 1, d = height)
  const GroundDetectionResult c = DetectGround(f, ParamsOf(MethodNamed("combined")));
  ASSERT_TRUE(c.plane.coefficients.has_value());
  EXPECT_NEAR(c.plane.coefficients->w(), kHeightM, 0.01);  // the floor built in the frame
  EXPECT_NEAR(c.plane.coefficients->y(), 1.0, 1e-3);       // level: the normal is up
}

}  // namespace
}  // namespace vwc::core
