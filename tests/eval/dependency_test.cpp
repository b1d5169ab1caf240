// DESIGN.md: the folder tree is the dependency graph; eval/ may use core, scenes and renderer,
// never sim (the programs), nor the GUI, VTK or audio libraries.
#include "tests/include_scan.h"

namespace {

TEST(EvalDependencies, EvalIncludesNoProgramCode) {
  const std::regex forbidden(R"(#include\s*[<"](sim/|imgui|vtk|AL/|GLFW))", std::regex::icase);
  EXPECT_GT(vwc::tests::ExpectNoForbiddenIncludes("eval", forbidden), 0);  // the scan saw eval/
}

}  // namespace
