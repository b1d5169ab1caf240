// sim/ in rooms (issue 25, DESIGN.md "The desktop window"): each room of the programs may include
// only the rooms below it. From the bottom: process settings; the file formats and audio (beside
// each other); the device engine; the command line and the window on top. The window reaches the
// device only through the engine's interface headers (host.h, snapshot.h, script.h) and core's
// unit constants (core/units.h, constexpr only), which is what lets it link none of the
// workbench (CMakeLists.txt, -z defs).
#include <algorithm>
#include <vector>

#include "tests/include_scan.h"

namespace {

using vwc::tests::ExpectNoForbiddenIncludes;

// An #include of one of the project's folders, or of a GUI, GL, VTK or audio library.
std::regex Includes(const std::string& alternatives) {
  return std::regex(R"(#include\s*[<"]()" + alternatives + ")", std::regex::icase);
}

TEST(SimRooms, ProcessSettingsIncludeNothingOfTheProject) {
  const auto forbidden = Includes(R"(core/|scenes/|renderer/|eval/|sim/(?!process/)|AL/|imgui|GL)");
  EXPECT_GT(ExpectNoForbiddenIncludes("sim/process", forbidden), 0);  // the scan saw the room
}

TEST(SimRooms, AudioIncludesOnlyCoreAndProcessSettings) {
  const auto forbidden =
      Includes(R"(scenes/|renderer/|eval/|sim/(?!audio/|process/)|imgui|GL|vtk)");
  EXPECT_GT(ExpectNoForbiddenIncludes("sim/audio", forbidden), 0);  // the scan saw the room
}

TEST(SimRooms, FileFormatsIncludeNoOtherRoomOfSim) {
  const auto forbidden = Includes(R"(sim/(?!io/)|AL/|imgui|GL)");
  EXPECT_GT(ExpectNoForbiddenIncludes("sim/io", forbidden), 0);  // the scan saw the room
}

TEST(SimRooms, EngineIncludesNeitherTheCommandLineNorTheWindow) {
  const auto forbidden = Includes(R"(sim/cli/|sim/window/|imgui|GL)");
  EXPECT_GT(ExpectNoForbiddenIncludes("sim/engine", forbidden), 0);  // the scan saw the room
}

TEST(SimRooms, WindowReachesTheDeviceOnlyThroughTheEngineInterface) {
  const auto forbidden = Includes(
      R"(core/(?!units\.h)|scenes/|renderer/|eval/|sim/(?!window/|engine/(host|snapshot|script)\.h)|AL/|vtk)");
  EXPECT_GT(ExpectNoForbiddenIncludes("sim/window", forbidden), 0);  // the scan saw the room
}

TEST(SimRooms, CommandLineLoadsNoWindowLibrary) {
  const auto forbidden = Includes(R"(sim/window/|imgui|GLFW|GL/)");
  EXPECT_GT(ExpectNoForbiddenIncludes("sim/cli", forbidden), 0);  // the scan saw the room
}

TEST(SimRooms, EveryFolderOfSimIsARoomWithARule) {
  // the six rooms above, and nothing at sim/'s top: a new file goes into a room
  std::vector<std::string> entries;
  for (const auto& e : std::filesystem::directory_iterator(std::string(VWC_SOURCE_DIR) + "/sim"))
    entries.push_back(e.path().filename().string());
  std::sort(entries.begin(), entries.end());
  const std::vector<std::string> rooms = {"audio", "cli", "engine", "io", "process", "window"};
  EXPECT_EQ(entries, rooms);
}

}  // namespace
