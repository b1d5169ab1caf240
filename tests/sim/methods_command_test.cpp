// `vwc methods [--json]`: the registered ground methods (core/method_registry.h).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/sim/vwc_process.h"

namespace vwc::sim {
namespace {

TEST(MethodsCommand, JsonNamesTheFourMethodsInOrder) {
  const Result r = RunVwc("methods --json");
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  ASSERT_TRUE(j["methods"].is_array());
  // the registry's order, the order of every report: §5.1's three, then ours
  const std::vector<std::string> expected = {"combined", "vdisparity", "ransac", "adaptive"};
  ASSERT_EQ(j["methods"].size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const nlohmann::json& m = j["methods"][i];
    EXPECT_EQ(m["name"], expected[i]);
    EXPECT_FALSE(m["description"].get<std::string>().empty()) << expected[i];
    EXPECT_FALSE(m["parameter_groups"].empty()) << expected[i];
  }
  // RANSAC alone reads the RANSAC and classification groups only (core/methods/ransac.cpp)
  EXPECT_EQ(j["methods"][2]["parameter_groups"], nlohmann::json({"ransac", "classify"}));
  // only adaptive keeps something between frames (its floor tracker)
  EXPECT_EQ(j["methods"][0]["state"], "");
  EXPECT_NE(j["methods"][3]["state"], "");
}

TEST(MethodsCommand, TextListsEachMethodWithWhatItReads) {
  const Result r = RunVwc("methods");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* name : {"combined", "vdisparity", "ransac", "adaptive"})
    EXPECT_NE(r.output.find(std::string(name) + " "), std::string::npos) << name;
  EXPECT_NE(r.output.find("reads: ransac, classify"), std::string::npos);  // ransac's groups
}

TEST(MethodsCommand, AnUnknownMethodIsRefusedWithTheRegisteredNames) {
  // --method's choices are the registry's (sim/cli.cpp AddMethodOption)
  const Result r = RunVwc("run office_clutter --frames 1 --method telepathy --out /nonexistent");
  EXPECT_EQ(r.status, 1);  // bad input (DESIGN.md exit codes)
  EXPECT_NE(r.output.find("telepathy"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("adaptive"), std::string::npos) << r.output;
}

// docs/add-a-method.md shows a real method, not a stub: it quotes core/methods/ransac.cpp whole
// and the registry's list as they are.
TEST(AddAMethodPage, QuotesTheRansacMethodAndTheRegistryAsTheyAre) {
  const std::filesystem::path root = VWC_SOURCE_DIR;
  const std::string page = ReadAll(root / "docs/add-a-method.md");
  const std::string ransac = ReadAll(root / "core/methods/ransac.cpp");
  ASSERT_FALSE(ransac.empty());
  EXPECT_NE(page.find("```cpp\n" + ransac + "```"), std::string::npos)
      << "docs/add-a-method.md: copy core/methods/ransac.cpp again";
  const std::string registry = ReadAll(root / "core/method_registry.cpp");
  const std::size_t begin = registry.find("#define VWC_REGISTERED_METHODS(X)");
  ASSERT_NE(begin, std::string::npos);
  const std::string list = registry.substr(begin, registry.find("\n\n", begin) - begin);
  EXPECT_NE(page.find(list), std::string::npos)
      << "docs/add-a-method.md: copy the list of core/method_registry.cpp again";
}

}  // namespace
}  // namespace vwc::sim
