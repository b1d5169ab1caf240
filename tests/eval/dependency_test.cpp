// DESIGN.md: the folder tree is the dependency graph; eval/ may use core, scenes and renderer,
// never sim (the programs), nor the GUI, VTK or audio libraries.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace {

TEST(EvalDependencies, EvalIncludesNoProgramCode) {
  const std::regex forbidden(R"(#include\s*[<"](sim/|imgui|vtk|AL/|GLFW))", std::regex::icase);
  int files = 0;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(std::string(VWC_SOURCE_DIR) + "/eval")) {
    if (!entry.is_regular_file()) continue;
    ++files;
    std::ifstream in(entry.path());
    std::string line;
    for (int n = 1; std::getline(in, line); ++n)
      EXPECT_FALSE(std::regex_search(line, forbidden)) << entry.path() << ":" << n << ": " << line;
  }
  EXPECT_GT(files, 0);  // the scan saw eval/ at all
}

}  // namespace
