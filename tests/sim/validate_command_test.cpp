// `vwc validate-sensor` end to end: the JSON's shape and its cases (issue 10 §0).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "tests/sim/vwc_process.h"

namespace vwc::sim {
namespace {

bool NumberOrNull(const nlohmann::json& x) { return x.is_null() || x.is_number(); }

TEST(ValidateSensorCommand, JsonHasTheCasesTheIssueAsksFor) {
  const Result r = RunVwc("validate-sensor --json --frames 1 --seed 3");
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  ASSERT_TRUE(j.at("cases").is_array());
  std::set<std::string> names;
  std::set<double> kinect_distances;
  for (const nlohmann::json& c : j.at("cases")) {
    // the fields of issue 10 §0, each a number or null where not measurable
    for (const char* key : {"real_sigma_mm", "sim_sigma_mm", "real_valid", "sim_valid"})
      EXPECT_TRUE(NumberOrNull(c.at(key))) << key;
    EXPECT_TRUE(c.at("distance_m").is_number());
    names.insert(c.at("name").get<std::string>());
    if (c.at("name") == "kinect2_floor_0000")
      kinect_distances.insert(c.at("distance_m").get<double>());
    if (c.at("name") == "tango_wall_0.5m") {
      // both sides of the wall case are measurable: the real frame and the simulated wall
      EXPECT_TRUE(c.at("real_sigma_mm").is_number());
      EXPECT_TRUE(c.at("sim_sigma_mm").is_number());
      EXPECT_DOUBLE_EQ(c.at("distance_m").get<double>(), 0.5);  // the Tango frame's wall
    }
  }
  EXPECT_TRUE(names.count("tango_wall_0.5m"));
  EXPECT_TRUE(names.count("kinect2_floor_0000"));
  // the distance bins of the shared README's floor-noise table
  EXPECT_EQ(kinect_distances, (std::set<double>{1.0, 1.5, 2.0, 2.5, 3.0}));
  EXPECT_EQ(j.at("seed"), 3);  // given above
}

TEST(ValidateSensorCommand, SameSeedSameTable) {
  const Result a = RunVwc("validate-sensor --frames 1 --seed 5");
  const Result b = RunVwc("validate-sensor --frames 1 --seed 5");
  ASSERT_EQ(a.status, 0) << a.output;
  EXPECT_EQ(a.output, b.output);
  EXPECT_NE(a.output.find("tango_wall_0.5m"), std::string::npos);
}

TEST(ValidateSensorCommand, BadSensorFileIsNamed) {
  const Result r = RunVwc("validate-sensor --sensor /nonexistent/profile.yaml");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("profile.yaml"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace vwc::sim
