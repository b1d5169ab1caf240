// The parameter registry's users in eval: params files, `--set`, tune's search space, the
// report's parameter set and docs/parameters.md (core/parameters.h, eval/params_table.h).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/input/input_checks.h"
#include "core/parameters.h"
#include "eval/params_file.h"
#include "eval/params_json.h"
#include "eval/params_table.h"
#include "eval/tune.h"
#include "renderer/sensor_parameters.h"
#include "scenes/scene_file.h"
#include "tests/field_count.h"
#include "tests/input_error_message.h"

namespace vwc::eval {
namespace {

using PipelineParam = core::Param<core::PipelineParams>;

// A value of the parameter other than its default, within its range.
double OtherValue(const core::ParamInfo& i, double default_value) {
  if (i.type != core::ParamType::kReal) return default_value == i.min ? i.max : i.min;
  const double v = i.min + (i.max - i.min) * 0.37;  // an arbitrary point inside the range
  return v == default_value ? i.max : v;
}

TEST(ParamsRegistry, EveryOpenFieldRoundTripsThroughAParamsFile) {
  int open = 0;
  for (const PipelineParam& p : core::PipelineParamTable()) {
    if (!p.info.file) continue;
    ++open;
    core::PipelineParams params;
    p.set(params, OtherValue(p.info, p.Default()));
    // the canny pair stays ordered (the file's own check)
    params.ground.line.canny_high =
        std::max(params.ground.line.canny_high, params.ground.line.canny_low);
    const core::PipelineParams back =
        ParsePipelineParams(PipelineParamsYaml(params, "# round trip\n"), "p.yaml");
    EXPECT_EQ(p.get(back), p.get(params))
        << p.info.name;  // exactly: the fewest digits that read back
    EXPECT_EQ(ToJson(back), ToJson(params)) << p.info.name;
  }
  // the 14 fields of issue 11, adaptive's 18 and hazard's 23 (core/parameters.cpp)
  EXPECT_EQ(open, 14 + 18 + 23);
}

TEST(ParamsRegistry, FileAndSetRefuseAValueWithTheSameMessage) {
  for (const PipelineParam& p : core::PipelineParamTable()) {
    if (!p.info.file || p.info.type == core::ParamType::kBool ||
        p.info.type == core::ParamType::kChoice)
      continue;
    const double bad = p.info.max + 1;
    const std::string name = p.info.name;
    const std::string section = name.substr(0, name.find('.'));
    const std::string key = name.substr(name.find('.') + 1);
    const std::string value = core::ShortestNumber(bad);
    const std::string file = MessageOf(
        [&] { ParsePipelineParams(section + ":\n  " + key + ": " + value + "\n", "p.yaml"); });
    const std::string set = MessageOf([&] { ApplyParamSettings({name + "=" + value}, {}); });
    core::PipelineParams params;
    const std::string direct = core::SetParam(core::PipelineParamTable(), params, name, bad);
    // FILE:LINE:COL before it, --set before it, the same words
    EXPECT_EQ(file, "p.yaml:2:" + std::to_string(5 + key.size()) + ": " + direct) << name;
    EXPECT_EQ(set, "--set: " + direct) << name;
    EXPECT_NE(direct.find("must be"), std::string::npos) << direct;
  }
}

TEST(ParamsRegistry, SetTakesOpenParametersByName) {
  const core::PipelineParams p =
      ApplyParamSettings({"line.scaling=raw", "cph.min_count=5", "hazard.range_m=2.5"}, {});
  EXPECT_EQ(p.ground.line.scaling, core::CountScaling::kRaw);  // set above
  EXPECT_EQ(p.cph.min_count, 5);                               // set above
  EXPECT_EQ(p.hazard.range_m, 2.5);                            // set above
  // a thesis constant is not an open parameter (issue 11 §1), as in a file
  EXPECT_EQ(MessageOf([] { ApplyParamSettings({"line.window_deg=2"}, {}); }),
            "--set: line.window_deg: not an open parameter (a thesis constant, issue 11 §1)");
  EXPECT_EQ(MessageOf([] { ApplyParamSettings({"line.canny_low"}, {}); }),
            "--set: line.canny_low: expected NAME=VALUE");
}

TEST(ParamsRegistry, TuneSearchesTheRegistrysDraws) {
  // 14 parameters with a draw and the joint Canny draw: the 15 dimensions of issue 11
  const std::vector<SearchDimension> space = SearchSpace();
  ASSERT_EQ(space.size(), 15u);
  for (const SearchDimension& d : space) {
    if (d.param) {
      EXPECT_TRUE(d.param->info.file) << d.param->info.name;  // only open ones
    }
  }
  // every draw is a value the registry (and so a params file) takes
  for (int t = 1; t <= 300; ++t) {
    const core::PipelineParams p = TrialParams({}, 3, t);
    for (const PipelineParam& q : core::PipelineParamTable())
      EXPECT_EQ(core::ValueProblem(q.info, q.get(p)), "") << "trial " << t;
  }
}

TEST(ParamsRegistry, ReportRecordsEveryParameterOnce) {
  const nlohmann::json j = ToJson(core::PipelineParams{});
  std::size_t leaves = 0;
  for (const auto& [group, fields] : j.items()) leaves += fields.is_object() ? fields.size() : 1;
  // every registered parameter and the method
  EXPECT_EQ(leaves, core::PipelineParamTable().size() + 1);
  EXPECT_EQ(j["hazard"]["range_m"], 3.0);  // HazardParams' default (issue 14)
  EXPECT_EQ(j["line"]["scaling"], "log");  // LineSearchParams' default
}

TEST(ParamsRegistry, SensorTableDeclaresEveryFieldOfTheProfile) {
  using vwc::testing::FieldCount;
  std::size_t intrinsics = 0, noise = 0, motion = 0, pose = 0, top = 0;
  for (const core::Param<renderer::SensorProfile>& p : renderer::SensorParamTable()) {
    const std::string& n = p.info.name;
    intrinsics += n.starts_with("sensor.intrinsics.");
    noise += n.starts_with("sensor.noise.");
    motion += n.starts_with("sensor.motion.");
    pose += n.starts_with("sensor.pose.");
    top += n.find('.', 7) == std::string::npos;
    EXPECT_EQ(core::ValueProblem(p.info, p.Default()), "") << n;
  }
  EXPECT_EQ(intrinsics, FieldCount<core::Intrinsics>());
  EXPECT_EQ(noise, FieldCount<renderer::ToFNoiseParams>());
  EXPECT_EQ(motion, FieldCount<renderer::MotionParams>());
  EXPECT_EQ(pose, FieldCount<renderer::PoseNoiseParams>());
  EXPECT_EQ(top, 4u);  // min_range_m, max_range_m, hough_k, hough_d_deg (the name is no number)
}

TEST(ParamsRegistry, ListingHasExactlyTheDocumentedKeys) {
  const nlohmann::ordered_json j = ParametersJson();
  ASSERT_EQ(j.size(), 1u);
  // the pipeline's, the warning modules' and the sensor's
  ASSERT_EQ(j["parameters"].size(),
            core::PipelineParamTable().size() + core::TactileParamTable().size() +
                core::AcousticParamTable().size() + renderer::SensorParamTable().size());
  for (const auto& p : j["parameters"]) {
    std::vector<std::string> keys;
    for (const auto& [key, value] : p.items()) keys.push_back(key);
    EXPECT_EQ(keys, (std::vector<std::string>{"name", "type", "unit", "min", "max", "default",
                                              "source"}));  // issue 25's format
  }
}

TEST(ParamsRegistry, CommittedReferenceTableIsTheGeneratedOne) {
  std::ifstream in(std::string(VWC_SOURCE_DIR) + "/docs/parameters.md", std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  // regenerate with: build/vwc params --markdown > docs/parameters.md
  EXPECT_EQ(text.str(), ParametersMarkdown());
}

}  // namespace
}  // namespace vwc::eval
