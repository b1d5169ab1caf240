// The parameter registry (core/parameters.h): every field of every parameter struct declared
// once, each default within its range, one message for a refused value.
#include "core/parameters.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "tests/field_count.h"

namespace vwc::core {
namespace {

using vwc::testing::FieldCount;

// The entries of `table` whose name starts with `prefix`.
template <typename Root>
std::size_t Declared(const std::vector<Param<Root>>& table, const std::string& prefix) {
  std::size_t n = 0;
  for (const Param<Root>& p : table) n += p.info.name.starts_with(prefix);
  return n;
}

TEST(ParameterRegistry, DeclaresEveryFieldOfEveryStruct) {
  const auto& t = PipelineParamTable();
  // one entry per field (the structs' own count): a field added without its declaration fails
  EXPECT_EQ(Declared(t, "vdisparity."), FieldCount<VDisparityParams>());
  EXPECT_EQ(Declared(t, "line."), FieldCount<LineSearchParams>());
  EXPECT_EQ(Declared(t, "mask."), FieldCount<MaskParams>());
  EXPECT_EQ(Declared(t, "ransac."), FieldCount<RansacParams>());
  EXPECT_EQ(Declared(t, "classify."), FieldCount<ClassifyParams>());
  EXPECT_EQ(Declared(t, "adaptive."), FieldCount<AdaptiveParams>());
  EXPECT_EQ(Declared(t, "cph."), FieldCount<PolarHistogramParams>());
  EXPECT_EQ(Declared(t, "hazard."), FieldCount<HazardParams>());
  EXPECT_EQ(TactileParamTable().size(), FieldCount<TactileParams>());
  EXPECT_EQ(AcousticParamTable().size(), FieldCount<AcousticParams>());
  // GroundDetectionParams: the method (the method registry's) and the six structs above
  EXPECT_EQ(FieldCount<GroundDetectionParams>(), 7u);
  EXPECT_EQ(FieldCount<PipelineParams>(), 3u);  // ground, cph, hazard
}

TEST(ParameterRegistry, NamesAreUniqueAndDefaultsLieInTheirRanges) {
  std::set<std::string> names;
  for (const Param<PipelineParams>& p : PipelineParamTable()) {
    EXPECT_TRUE(names.insert(p.info.name).second) << p.info.name;
    EXPECT_EQ(ValueProblem(p.info, p.Default()), "") << p.info.name;
    EXPECT_FALSE(p.info.source.empty()) << p.info.name;
  }
  for (const Param<TactileParams>& p : TactileParamTable())
    EXPECT_EQ(ValueProblem(p.info, p.Default()), "") << p.info.name;
  for (const Param<AcousticParams>& p : AcousticParamTable())
    EXPECT_EQ(ValueProblem(p.info, p.Default()), "") << p.info.name;
}

TEST(ParameterRegistry, EachParameterSetsItsOwnField) {
  // a value set through one entry is read back through it, and no other entry changes
  for (const Param<PipelineParams>& p : PipelineParamTable()) {
    PipelineParams params;
    // the middle of a real's range; an int's, bool's or choice's other end
    const double v = p.info.type == ParamType::kReal ? (p.info.min + p.info.max) / 2
                     : p.Default() == p.info.min     ? p.info.max
                                                     : p.info.min;
    ASSERT_EQ(ValueProblem(p.info, v), "") << p.info.name;
    p.set(params, v);
    EXPECT_NEAR(p.get(params), v, 1e-6 * std::max(1.0, std::abs(v))) << p.info.name;
    for (const Param<PipelineParams>& q : PipelineParamTable())
      if (&q != &p) {
        EXPECT_EQ(q.get(params), q.Default()) << p.info.name << " moved " << q.info.name;
      }
  }
}

TEST(ParameterRegistry, RefusesWithOneMessage) {
  const Param<PipelineParams>* y = FindParam(PipelineParamTable(), "ransac.y_filter_m");
  ASSERT_NE(y, nullptr);
  // below the device (y up): -3 to 0 m (§4.3.3, the table's range)
  EXPECT_EQ(ValueProblem(y->info, 0.5), "must be between -3 and 0, got 0.5");
  const Param<PipelineParams>* iterations =
      FindParam(PipelineParamTable(), "ransac.max_iterations");
  EXPECT_EQ(ValueProblem(iterations->info, 2.5), "expected a whole number, got 2.5");
  const Param<PipelineParams>* scaling = FindParam(PipelineParamTable(), "line.scaling");
  EXPECT_EQ(ValueProblem(scaling->info, 2), "expected raw or log (0 to 1), got 2");
  double v = 0;
  EXPECT_EQ(ParseValue(scaling->info, "log", v), "");
  EXPECT_EQ(v, 1);  // CountScaling::kLog
  EXPECT_EQ(ParseValue(scaling->info, "sqrt", v), "expected raw or log, got 'sqrt'");
  PipelineParams params;
  EXPECT_EQ(SetParam(PipelineParamTable(), params, "ransac.y_filter_m", 0.5),
            "ransac.y_filter_m: must be between -3 and 0, got 0.5");
  EXPECT_EQ(params.ground.ransac.y_filter_m, -0.5);  // the default (§4.3.3), unchanged
  const Param<PipelineParams>* range = FindParam(PipelineParamTable(), "hazard.range_m");
  EXPECT_EQ(ValueProblem(range->info, 0), "must be > 0 and <= 10, got 0");
}

TEST(ParameterRegistry, FormatsValuesToReadBack) {
  const Param<PipelineParams>* votes = FindParam(PipelineParamTable(), "line.hough_votes_per_row");
  EXPECT_EQ(FormatValue(votes->info, 0.1 + 0.2), "0.30000000000000004");  // every digit it needs
  const Param<PipelineParams>* points = FindParam(PipelineParamTable(), "ransac.max_points");
  EXPECT_EQ(FormatValue(points->info, 1e7), "10000000");  // an int as a whole number
  const Param<PipelineParams>* lines = FindParam(PipelineParamTable(), "mask.all_accepted_lines");
  EXPECT_EQ(FormatValue(lines->info, 1), "true");
  EXPECT_EQ(FormatRange(votes->info), "[0, 1]");
}

}  // namespace
}  // namespace vwc::core
