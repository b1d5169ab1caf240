// `vwc params`, `vwc eval --set` and the window's edits: one registry, one message
// (core/parameters.h).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/parameters.h"
#include "eval/params_file.h"
#include "renderer/sensor_parameters.h"
#include "sim/engine/engine.h"
#include "tests/input_error_message.h"
#include "tests/sim/vwc_process.h"

namespace vwc::sim {
namespace {

TEST(ParamsCommand, JsonListsTheRegistry) {
  const Result r = RunVwc("params --json");
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  // every pipeline parameter and every sensor field, by its registry name
  std::size_t names = 0;
  for (const auto& p : j["parameters"]) {
    const std::string name = p["name"];
    names += core::FindParam(core::PipelineParamTable(), name) != nullptr ||
             core::FindParam(renderer::SensorParamTable(), name) != nullptr;
  }
  EXPECT_EQ(names, core::PipelineParamTable().size() + renderer::SensorParamTable().size());
  EXPECT_EQ(j["parameters"][0]["name"], "vdisparity.focal_baseline_m");  // the registry's first
  EXPECT_EQ(j["parameters"][0]["default"], 0.2);                         // f*B (Eq. 4.4)
}

TEST(ParamsCommand, FileSetAndWindowRefuseWithTheSameMessage) {
  // y_filter_m above the device (§4.3.3: the filter lies below it): one message everywhere
  const std::string message = "ransac.y_filter_m: must be between -3 and 0, got 0.5";
  const std::string file =
      MessageOf([] { eval::ParsePipelineParams("ransac:\n  y_filter_m: 0.5\n", "p.yaml"); });
  EXPECT_EQ(file, "p.yaml:2:15: " + message);  // the value's line and column
  EXPECT_EQ(MessageOf([] { eval::ApplyParamSettings({"ransac.y_filter_m=0.5"}, {}); }),
            "--set: " + message);
  core::PipelineParams params;
  EXPECT_EQ(window::SetParamField(params, "ransac.y_filter_m", 0.5), message);
  EXPECT_EQ(params.ground.ransac.y_filter_m, -0.5);  // refused: the default (§4.3.3) stays
  // the command line's own run of it: exit 1, the message on stderr
  const Result r = RunVwc("eval empty_room --frames 1 --set ransac.y_filter_m=0.5 --report " +
                          ::testing::TempDir() + "/params_set_report");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("--set: " + message), std::string::npos) << r.output;
}

TEST(ParamsCommand, WindowEditsEveryWindowFieldAndTakesTheOldNames) {
  core::PipelineParams params;
  for (const window::ParamValue& f : window::ParamTable(params, params))
    EXPECT_EQ(window::SetParamField(params, f.name, f.default_value), "") << f.name;
  // the window's names before issue 25 ("ground." before the group) still reach the field
  EXPECT_EQ(window::SetParamField(params, "ground.classify.floor_band_m", 0.05), "");
  EXPECT_EQ(params.ground.classify.floor_band_m, 0.05);  // set above
  EXPECT_EQ(window::SetParamField(params, "ground.no_such_field", 1), std::nullopt);
  // a sensor field is refused with the profile file's words
  renderer::SensorProfile sensor;
  EXPECT_EQ(window::SetSensorField(sensor, "sensor.intrinsics.fx_px", 0),
            "sensor.intrinsics.fx_px: must be between 1 and 100000, got 0");
}

}  // namespace
}  // namespace vwc::sim
