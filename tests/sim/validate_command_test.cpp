// `vwc validate-sensor` end to end: the JSON's shape and its cases (issue 10 §0).
#include <gtest/gtest.h>

#include <array>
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

// The case of `name` at distance_m in the JSON (null when there is none).
nlohmann::json CaseAt(const nlohmann::json& j, const std::string& name, double distance_m) {
  for (const nlohmann::json& c : j.at("cases"))
    if (c.at("name") == name && c.at("distance_m").get<double>() == distance_m) return c;
  return nullptr;
}

// Each verdict says whether the simulated figure lies in its band, [low, high].
void ExpectVerdictsMatchTheirBands(const nlohmann::json& c) {
  const std::string where = c.at("name").get<std::string>() + " at " + c.at("distance_m").dump();
  for (const auto& [figure, band, verdict] :
       {std::array<const char*, 3>{"sim_sigma_mm", "sigma_band_mm", "sigma_inside"},
        std::array<const char*, 3>{"sim_valid", "valid_band", "valid_inside"}}) {
    if (c.at(band).is_null() || c.at(figure).is_null()) {
      EXPECT_TRUE(c.at(verdict).is_null()) << where << ": " << verdict << " without a band";
      continue;
    }
    const double x = c.at(figure), low = c.at(band)[0], high = c.at(band)[1];
    ASSERT_TRUE(c.at(verdict).is_boolean()) << where << ": " << verdict;
    EXPECT_EQ(c.at(verdict).get<bool>(), low <= x && x <= high) << where << ": " << verdict;
  }
}

// The verdicts of the default sensor (phab2pro) as docs/sensor.md gives them ("Calibration, and
// which figure wins"), with the command's defaults (seed 1, 4 frames per case).
TEST(ValidateSensorCommand, VerdictsAreTheReadmes) {
  const Result r = RunVwc("validate-sensor --json");
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  for (const nlohmann::json& c : j.at("cases")) ExpectVerdictsMatchTheirBands(c);
  // docs/sensor.md: the white wall at 0.5 m within 2x the Tango frame's sigma
  const nlohmann::json wall = CaseAt(j, "tango_wall_0.5m", 0.5);
  ASSERT_FALSE(wall.is_null());
  EXPECT_EQ(wall.at("sigma_inside"), true) << wall.dump();
  EXPECT_EQ(wall.at("sim_within_datasheet"), true)
      << wall.dump();  // docs/sensor.md: under pmd's 1 %
  // docs/sensor.md: the Kinect-matched carpet's sigma within the 2x band for a phone's light at 1
  // and 1.5 m
  for (const double r_m : {1.0, 1.5}) {
    const nlohmann::json floor = CaseAt(j, "kinect2_floor_0000", r_m);
    ASSERT_FALSE(floor.is_null()) << r_m;
    EXPECT_EQ(floor.at("sigma_inside"), true) << floor.dump();
    EXPECT_EQ(floor.at("sim_within_datasheet"), true) << floor.dump();  // docs/sensor.md: under 1 %
    // docs/sensor.md: the valid fraction follows the thesis (0.35 / 0.15 at 1 / 1.5 m), not the
    // Kinect's 0.91-0.97 of its floor: below its band, on purpose
    EXPECT_EQ(floor.at("valid_inside"), false) << floor.dump();
  }
  // the simulation-only case has no real frame, so no band and no verdict
  const nlohmann::json sim_only = CaseAt(j, "sim_floor_1.1m_35deg", 1.6);
  ASSERT_FALSE(sim_only.is_null());
  EXPECT_TRUE(sim_only.at("sigma_inside").is_null());
  EXPECT_TRUE(sim_only.at("valid_inside").is_null());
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
