// The modules opened on first use (scenes/module.h).
#include "scenes/module.h"

#include <gtest/gtest.h>

#include <string>

namespace vwc::scenes {
namespace {

TEST(Module, ThePcdModuleOpensAndHasItsEntryPoint) {
  // built beside the tests (CMakeLists.txt: vwc_scenes depends on vwc_pcd_pcl)
  EXPECT_NE(OpenModule("vwc_pcd_pcl"), nullptr);
  EXPECT_NE(ModuleFunction<void (*)()>("vwc_pcd_pcl", "vwc_read_pcd"), nullptr);
}

TEST(Module, AMissingModuleOrFunctionIsNamedInTheError) {
  try {
    OpenModule("vwc_no_such_module");
    FAIL() << "opened a module that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("vwc_no_such_module"), std::string::npos) << e.what();
  }
  try {
    ModuleFunction<void (*)()>("vwc_pcd_pcl", "vwc_no_such_function");
    FAIL() << "found a function that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("vwc_no_such_function"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vwc::scenes
