// The modules opened on first use (scenes/module.h).
#include "scenes/module.h"

#include <gtest/gtest.h>

#include <string>

namespace vwc::scenes {
namespace {

TEST(Module, TheMeshModuleOpensAndHasItsEntryPoint) {
  // built beside the tests (CMakeLists.txt: vwc_scenes depends on vwc_mesh_vtk)
  EXPECT_NE(OpenModule("vwc_mesh_vtk"), nullptr);
  EXPECT_NE(ModuleFunction<void (*)()>("vwc_mesh_vtk", "vwc_import_mesh"), nullptr);
}

TEST(Module, AMissingModuleOrFunctionIsNamedInTheError) {
  try {
    OpenModule("vwc_no_such_module");
    FAIL() << "opened a module that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("vwc_no_such_module"), std::string::npos) << e.what();
  }
  try {
    ModuleFunction<void (*)()>("vwc_mesh_vtk", "vwc_no_such_function");
    FAIL() << "found a function that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("vwc_no_such_function"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vwc::scenes
