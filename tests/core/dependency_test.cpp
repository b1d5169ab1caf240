// DESIGN.md: the folder tree is the dependency graph; core/ includes nothing from the renderer,
// scenes, sim, eval, nor GL, ImGui, VTK or OpenAL.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace {

TEST(CoreDependencies, CoreIncludesOnlyItselfAndTheDeviceLibraries) {
  const std::regex forbidden(
      R"(#include\s*[<"](renderer|scenes|sim|eval)/|#include\s*[<"](GL/|imgui|vtk|AL/|GLFW|osmesa))",
      std::regex::icase);
  int files = 0;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(std::string(VWC_SOURCE_DIR) + "/core")) {
    if (!entry.is_regular_file()) continue;
    ++files;
    std::ifstream in(entry.path());
    std::string line;
    for (int n = 1; std::getline(in, line); ++n)
      EXPECT_FALSE(std::regex_search(line, forbidden)) << entry.path() << ":" << n << ": " << line;
  }
  EXPECT_GT(files, 0);  // the scan saw core/ at all
}

}  // namespace
