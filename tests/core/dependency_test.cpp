// DESIGN.md: the folder tree is the dependency graph; core/ includes nothing from the renderer,
// scenes, sim, eval, nor GL, ImGui, VTK or OpenAL.
#include "tests/include_scan.h"

namespace {

TEST(CoreDependencies, CoreIncludesOnlyItselfAndTheDeviceLibraries) {
  const std::regex forbidden(
      R"(#include\s*[<"](renderer|scenes|sim|eval)/|#include\s*[<"](GL/|imgui|vtk|AL/|GLFW|osmesa))",
      std::regex::icase);
  EXPECT_GT(vwc::tests::ExpectNoForbiddenIncludes("core", forbidden), 0);  // the scan saw core/
}

TEST(CoreDependencies, InputChecksAreTheLowestRoom) {
  // core/input/ is what every reader of files uses (scenes, renderer, eval, sim/io): it includes
  // nothing of the project but itself, not even the rest of core
  const std::regex forbidden(R"(#include\s*[<"](renderer|scenes|sim|eval|core/(?!input/))/?)",
                             std::regex::icase);
  EXPECT_GT(vwc::tests::ExpectNoForbiddenIncludes("core/input", forbidden), 0);  // saw the room
}

}  // namespace
