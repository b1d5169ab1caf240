// The params file of `vwc tune` and `vwc eval --params` (eval/params_file.h).
#include "eval/params_file.h"

#include <gtest/gtest.h>

#include "scenes/scene_file.h"

namespace vwc::eval {
namespace {

// The message of the SceneError that parsing `text` throws ("" when it parses).
std::string ErrorOf(const std::string& text) {
  try {
    ParsePipelineParams(text, "p.yaml");
  } catch (const scenes::SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(ParamsFile, SetsTheFieldsItNamesAndKeepsTheOthers) {
  const core::PipelineParams p = ParsePipelineParams(
      "line: {scaling: log, canny_low: 40, canny_high: 120}\n"
      "mask: {all_accepted_lines: false}\n"
      "ransac: {max_iterations: 400}\n"
      "cph: {min_count: 5}\n",
      "p.yaml");
  EXPECT_EQ(p.ground.line.scaling, core::CountScaling::kLog);
  EXPECT_EQ(p.ground.line.canny_low, 40);
  EXPECT_EQ(p.ground.line.canny_high, 120);
  EXPECT_FALSE(p.ground.mask.all_accepted_lines);
  EXPECT_EQ(p.ground.ransac.max_iterations, 400);
  EXPECT_EQ(p.cph.min_count, 5);
  // untouched: the struct defaults (core/ground_detection.h)
  const core::PipelineParams defaults;
  EXPECT_EQ(p.ground.line.hough_votes_per_row, defaults.ground.line.hough_votes_per_row);
  EXPECT_EQ(p.ground.ransac.distance_threshold_m, defaults.ground.ransac.distance_threshold_m);
  EXPECT_EQ(p.ground.mask.half_width_bins, defaults.ground.mask.half_width_bins);
}

TEST(ParamsFile, WrittenFileReadsBackTheSameParameters) {
  core::PipelineParams p;
  p.ground.line.scaling = core::CountScaling::kLog;
  p.ground.line.canny_low = 23, p.ground.line.canny_high = 71;
  p.ground.line.hough_votes_per_row = 0.1234567;
  p.ground.mask.half_width_bins = 3;
  p.ground.ransac.y_filter_m = -0.6125;
  p.cph.min_count = 4;
  const core::PipelineParams back = ParsePipelineParams(PipelineParamsYaml(p, "# x\n"), "p.yaml");
  EXPECT_EQ(back.ground.line.scaling, p.ground.line.scaling);
  EXPECT_EQ(back.ground.line.canny_low, p.ground.line.canny_low);
  EXPECT_EQ(back.ground.line.canny_high, p.ground.line.canny_high);
  EXPECT_EQ(back.ground.line.hough_votes_per_row, p.ground.line.hough_votes_per_row);
  EXPECT_EQ(back.ground.mask.half_width_bins, p.ground.mask.half_width_bins);
  EXPECT_EQ(back.ground.ransac.y_filter_m, p.ground.ransac.y_filter_m);
  EXPECT_EQ(back.cph.min_count, p.cph.min_count);
}

// Every problem names the file, the line and the field (scenes/yaml_reader.h's format).
TEST(ParamsFile, BadFieldsNameFileLineAndField) {
  // a thesis constant is not an open parameter (issue 11 §1)
  EXPECT_NE(ErrorOf("line:\n  window_deg: 2\n").find("p.yaml:2:3: line.window_deg"),
            std::string::npos)
      << ErrorOf("line:\n  window_deg: 2\n");
  EXPECT_NE(ErrorOf("ransac: {max_iterations: 0}\n").find("ransac.max_iterations"),
            std::string::npos);
  EXPECT_NE(ErrorOf("line: {scaling: sqrt}\n").find("line.scaling"), std::string::npos);
  EXPECT_NE(ErrorOf("line: {canny_low: 50, canny_high: 20}\n").find("canny_low is above"),
            std::string::npos);
  EXPECT_NE(ErrorOf("- 1\n").find("p.yaml:1:1"), std::string::npos);
  EXPECT_EQ(ErrorOf("{}\n"), "");  // an empty map changes nothing
}

}  // namespace
}  // namespace vwc::eval
