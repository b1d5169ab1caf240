#include "scenes/scene_file.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "renderer/sensor_profile.h"
#include "scenes/mesh_import.h"
#include "tests/scenes/mesh_checks.h"

namespace vwc::scenes {
namespace {

using testing::IsClosed;
using testing::SignedVolume;

const std::filesystem::path kSourceDir(VWC_SOURCE_DIR);
const std::filesystem::path kDataDir = kSourceDir / "tests" / "data";

// The one-line message of a rejected scene, or "" when it parses.
std::string ErrorOf(const std::string& yaml) {
  try {
    ParseScene(yaml, "scene.yaml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

struct Located {
  int line = 0;
  int column = 0;
  std::string field;
  std::string what;
};

// Splits "FILE:LINE:COL: field: what" (scenes/yaml_reader.h); fails the test if it does not match.
Located Locate(const std::string& message) {
  static const std::regex kFormat(R"(^scene\.yaml:(\d+):(\d+): ([A-Za-z0-9_.\[\]]+): ([^\n]+)$)");
  std::smatch m;
  EXPECT_TRUE(std::regex_match(message, m, kFormat))
      << "not FILE:LINE:COL: field: what: " << message;
  if (m.empty()) return {};
  return {std::stoi(m[1]), std::stoi(m[2]), m[3], m[4]};
}

// A valid scene to break one line at a time; line numbers are counted from the first line.
const char* kValid = R"(name: inline
description: One of everything.
duration_s: 12
materials:
  - {name: blue_carpet, reflectivity: 0.18}
objects:
  - floor: {rects_m: [[-2, -1, 2, 6]], material: blue_carpet}
  - wall:
      name: left
      from_m: [-2, -1]
      to_m: [-2, 6]
      openings: [{offset_m: 2, width_m: 0.9, height_m: 2.0}]
  - door: {wall: left, opening: 0, open_deg: 90}
  - box: {name: crate, position_m: [0.5, 2], size_m: [0.5, 0.4, 0.3], yaw_deg: 10}
  - table: {position_m: [0, 4], size_m: [1.2, 0.8]}
  - stairs: {going: down, start_m: [0, 6], steps: 3}
  - pole: {position_m: [1, 1], height_m: 2.6, class: clutter, material: wood}
  - person: {path: {points_m: [[1, 5], [1, 0]], speed_m_s: 1.0, start_s: 2}}
trajectory:
  keyframes:
    - {t_s: 0, position_m: [0, 0], height_m: 1.1, yaw_deg: 0, tilt_deg: 35}
    - {t_s: 6, position_m: [0, 3]}
    - {t_s: 12, yaw_deg: 20, roll_deg: 5}
  walking: {bob_amplitude_m: 0.015}
)";

// kValid with one line replaced (1-based line number).
std::string WithLine(int line, const std::string& text) {
  std::istringstream in(kValid);
  std::string out, l;
  for (int i = 1; std::getline(in, l); ++i) out += (i == line ? text : l) + "\n";
  return out;
}

std::string MaterialName(const Scene& s, const SceneObject& o) {
  return s.materials[o.material].name;
}

TEST(ParseScene, ValidSceneGivesObjectsIdsClassesAndMaterials) {
  const Scene s = ParseScene(kValid, "scene.yaml");
  EXPECT_EQ(s.name, "inline");
  EXPECT_EQ(s.description, "One of everything.");
  EXPECT_EQ(s.duration_s, 12.0);
  EXPECT_EQ(s.sensor, "phab2pro");  // the default (scenes/FORMAT.md)
  EXPECT_EQ(s.FrameCount(), 60);    // 12 s at 5 FPS
  ASSERT_EQ(s.objects.size(), 8u);  // the eight items of `objects`
  // ids 1..N in file order, with the default class and material of each type (FORMAT.md)
  const std::vector<std::tuple<std::string, SemanticClass, std::string>> expected = {
      {"floor_1", SemanticClass::kFloor, "blue_carpet"},
      {"left", SemanticClass::kWall, "white_wall"},
      {"door_3", SemanticClass::kDoor, "wood"},
      {"crate", SemanticClass::kClutter, "wood"},
      {"table_5", SemanticClass::kFurniture, "wood"},
      {"stairs_6", SemanticClass::kStairsDown, "concrete"},
      {"pole_7", SemanticClass::kClutter, "wood"},  // class and material given in the file
      {"person_8", SemanticClass::kPerson, "skin_clothes"},
  };
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const SceneObject& o = s.objects[i];
    EXPECT_EQ(o.id, i + 1);
    EXPECT_EQ(o.name, std::get<0>(expected[i]));
    EXPECT_EQ(o.semantic, std::get<1>(expected[i])) << o.name;
    EXPECT_EQ(MaterialName(s, o), std::get<2>(expected[i])) << o.name;
    EXPECT_FALSE(o.mesh.triangles.empty()) << o.name;
  }
  // the file's material is added to the built-in ones
  EXPECT_EQ(s.materials.size(), BuiltinMaterials().size() + 1);
  EXPECT_DOUBLE_EQ(s.materials[s.objects[0].material].reflectivity, 0.18);
  // only the person moves: 5 m at 1 m/s from t = 2 s
  EXPECT_TRUE(s.objects[0].motion.IsStatic());
  ASSERT_EQ(s.objects[7].motion.waypoints.size(), 2u);
  EXPECT_DOUBLE_EQ(s.objects[7].motion.waypoints[1].t_s, 7.0);
  // keyframes carry omitted fields over from the previous one
  ASSERT_EQ(s.trajectory.keyframes.size(), 3u);
  EXPECT_DOUBLE_EQ(s.trajectory.keyframes[2].height_m, 1.1);
  EXPECT_DOUBLE_EQ(s.trajectory.keyframes[2].tilt_deg, 35);
  EXPECT_TRUE(s.trajectory.keyframes[2].position_m.isApprox(Eigen::Vector2d(0, 3)));
  EXPECT_DOUBLE_EQ(s.trajectory.walking.bob_amplitude_m, 0.015);
  EXPECT_EQ(s.trajectory.orientation, HoldOrientation::kPortrait);  // the default
}

TEST(ParseScene, DoorLeafFillsItsWallOpening) {
  const Scene s = ParseScene(WithLine(13, "  - door: {wall: left, opening: 0}"), "scene.yaml");
  const Eigen::AlignedBox3d leaf = testing::BoundsOf(s.objects[2].mesh);
  // the opening: 2 m along the wall from (-2, -1) towards +y, 0.9 m wide and 2 m high
  EXPECT_NEAR(leaf.min().y(), 1.0, 1e-5);
  EXPECT_NEAR(leaf.max().y(), 1.9, 1e-5);
  EXPECT_NEAR(leaf.max().z(), 2.0, 1e-5);
  EXPECT_NEAR(leaf.center().x(), -2.0, 1e-5);  // closed: in the wall's plane
}

TEST(ParseScene, PersonFollowsTimedWaypointsAndKeepsItsHeadingWhileWaiting) {
  const Scene s = ParseScene(R"(
duration_s: 10
objects:
  - person: {waypoints: [{t_s: 0, position_m: [0, 0]}, {t_s: 2, position_m: [2, 0]}, {t_s: 4, position_m: [2, 0]}]}
trajectory: {keyframes: [{t_s: 0}]}
)",
                             "scene.yaml");
  const Motion& motion = s.objects[0].motion;
  // halfway along the first segment, at t = 1 s
  EXPECT_TRUE(motion.PoseAt(1.0).translation().isApprox(Eigen::Vector3d(1, 0, 0)));
  // waiting at (2, 0): still facing +x, where it walked (the body faces its +y, scene.h)
  const Eigen::Vector3d facing = motion.PoseAt(3.0).linear() * Eigen::Vector3d::UnitY();
  EXPECT_TRUE(facing.isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));
}

TEST(ParseScene, ErrorsNameFileLineColumnAndField) {
  struct Case {
    int line;             // the line of kValid to replace
    std::string text;     // its replacement
    int expected_line;    // where the error must point
    std::string field;    // the dotted path of the bad value
    std::string message;  // part of the message
  };
  const std::vector<Case> cases = {
      // unknown key, at the key
      {14, "  - box: {name: crate, position_m: [0.5, 2], size_m: [1, 1, 1], colour: red}", 14,
       "objects[3].box.colour", "unknown key"},
      // missing required field, where its map starts
      {14, "  - box: {name: crate, position_m: [0.5, 2]}", 14, "objects[3].box.size_m",
       "missing required field"},
      // a text where a number belongs
      {3, "duration_s: long", 3, "duration_s", "expected a number"},
      {14, "  - box: {position_m: [0.5, 2], size_m: [1, \"1\", 1]}", 14, "objects[3].box.size_m[1]",
       "expected a number"},
      // a list of the wrong length
      {14, "  - box: {position_m: [0.5, 2], size_m: [1, 1]}", 14, "objects[3].box.size_m",
       "expected a list of 3 numbers, got 2"},
      // negative and zero sizes
      {14, "  - box: {position_m: [0.5, 2], size_m: [1, 1, -0.4]}", 14, "objects[3].box.size_m[2]",
       "must be > 0, got -0.4"},
      {15, "  - table: {position_m: [0, 4], size_m: [0, 0.8]}", 15, "objects[4].table.size_m[0]",
       "must be > 0"},
      // holding height outside 0.3-2.5 m
      {22, "    - {t_s: 6, position_m: [0, 3], height_m: 2.7}", 22,
       "trajectory.keyframes[1].height_m", "must be between 0.3 and 2.5, got 2.7"},
      // keyframe time going backwards
      {23, "    - {t_s: 5, yaw_deg: 20}", 23, "trajectory.keyframes[2].t_s",
       "keyframe time going backwards"},
      // unknown class and material
      {17, "  - pole: {position_m: [1, 1], height_m: 2.6, class: tree}", 17,
       "objects[6].pole.class", "unknown class 'tree'"},
      {17, "  - pole: {position_m: [1, 1], height_m: 2.6, material: gold}", 17,
       "objects[6].pole.material", "unknown material 'gold'"},
      // unknown type, duration and reflectivity out of range
      {16, "  - staircase: {going: down}", 16, "objects[5]", "unknown object type 'staircase'"},
      {3, "duration_s: 0", 3, "duration_s", "must be > 0"},
      {5, "  - {name: blue_carpet, reflectivity: 1.2}", 5, "materials[0].reflectivity",
       "must be between 0 and 1"},
      // an unknown top-level key and a bad choice
      {2, "descriptoin: typo", 2, "descriptoin", "unknown key"},
      {16, "  - stairs: {going: sideways}", 16, "objects[5].stairs.going",
       "unknown value 'sideways'"},
      // a door naming a wall that does not exist
      {13, "  - door: {wall: right}", 13, "objects[2].door.wall", "no wall named 'right'"},
      // YAML syntax error: an unclosed flow list
      {14, "  - box: {position_m: [0.5, 2, size_m: [1, 1, 1]}", 14, "syntax", ""},
  };
  for (const Case& c : cases) {
    const std::string message = ErrorOf(WithLine(c.line, c.text));
    ASSERT_FALSE(message.empty()) << c.text;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "exactly one line: " << message;
    const Located at = Locate(message);
    EXPECT_EQ(at.line, c.expected_line) << message;
    EXPECT_EQ(at.field, c.field) << message;
    EXPECT_NE(at.what.find(c.message), std::string::npos) << message;
  }
}

TEST(ParseScene, ColumnPointsAtTheBadValue) {
  const std::string message =
      ErrorOf(WithLine(14, "  - box: {position_m: [0.5, 2], size_m: [1, 1, -0.4]}"));
  // "  - box: {position_m: [0.5, 2], size_m: [1, 1, " is 47 characters: -0.4 starts at column 48
  EXPECT_EQ(Locate(message).column, 48) << message;
}

TEST(ParseScene, MissingTrajectoryAndOverlappingOpeningsAreRejected) {
  std::string no_trajectory = kValid;
  no_trajectory = no_trajectory.substr(0, no_trajectory.find("trajectory:"));
  EXPECT_EQ(Locate(ErrorOf(no_trajectory)).field, "trajectory");
  const Located overlap =
      Locate(ErrorOf(WithLine(12, "      openings: [{offset_m: 2}, {offset_m: 2.5}]")));
  EXPECT_EQ(overlap.field, "objects[1].wall.openings[1].offset_m");
  EXPECT_NE(overlap.what.find("overlaps"), std::string::npos);
}

TEST(ParseScene, ExampleInFormatMdParses) {
  // the complete example of scenes/FORMAT.md is the last ```yaml block
  std::ifstream in(kSourceDir / "scenes" / "FORMAT.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t start = doc.rfind("```yaml\n") + 8;
  const Scene s = ParseScene(doc.substr(start, doc.find("```", start) - start), "example.yaml");
  EXPECT_EQ(s.name, "hallway_demo");
  EXPECT_EQ(s.objects.size(), 7u);  // the seven objects of the example
}

TEST(ImportMesh, ReadsObjAndPlyIntoOutwardTriangles) {
  // tests/data/cube.obj: the unit cube with six quads, split into 12 triangles
  const TriangleMesh cube = ImportMesh(kDataDir / "cube.obj");
  EXPECT_EQ(cube.TriangleCount(), 12u);
  EXPECT_TRUE(IsClosed(cube));
  EXPECT_NEAR(SignedVolume(cube), 1.0, 1e-6);
  // tests/data/pyramid.ply: a quad base and four triangles, volume base * height / 3
  const TriangleMesh pyramid = ImportMesh(kDataDir / "pyramid.ply");
  EXPECT_EQ(pyramid.TriangleCount(), 6u);
  EXPECT_TRUE(IsClosed(pyramid));
  EXPECT_NEAR(SignedVolume(pyramid), 1.0 / 3.0, 1e-6);
}

TEST(ImportMesh, ErrorsNameTheFile) {
  const std::filesystem::path missing = kDataDir / "no_such_mesh.obj";
  try {
    ImportMesh(missing);
    FAIL() << "a missing file must throw";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(missing.string() + ": ", 0), 0u) << e.what();
  }
  EXPECT_THROW(ImportMesh(kDataDir / "../../scenes/FORMAT.md"), SceneError);  // not a mesh format
}

TEST(ParseScene, MeshObjectsLoadFromObjAndPly) {
  // mesh paths are relative to the scene file, here tests/data/
  const Scene s = ParseScene(R"(
duration_s: 10
objects:
  - mesh: {file: cube.obj, position_m: [1, 2], scale: 2}
  - mesh: {file: pyramid.ply, position_m: [0, 0, 0.5], yaw_deg: 90, class: furniture}
trajectory: {keyframes: [{t_s: 0}]}
)",
                             kDataDir / "scene.yaml");
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_NEAR(SignedVolume(s.objects[0].mesh), 8.0, 1e-5);  // scale 2: volume x 8
  EXPECT_TRUE(testing::BoundsOf(s.objects[0].mesh).min().isApprox(Eigen::Vector3d(1, 2, 0)));
  EXPECT_EQ(s.objects[1].semantic, SemanticClass::kFurniture);
  EXPECT_NEAR(testing::BoundsOf(s.objects[1].mesh).min().z(), 0.5, 1e-6);  // lifted by z
  // a mesh file that is not there is an error at the `file` field
  const std::string missing = [&] {
    try {
      ParseScene(
          "duration_s: 10\nobjects:\n  - mesh: {file: gone.obj}\ntrajectory: {keyframes: "
          "[{t_s: 0}]}\n",
          "scene.yaml");
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  const Located at = Locate(missing);
  EXPECT_EQ(at.line, 3);
  EXPECT_EQ(at.field, "objects[0].mesh.file");
  EXPECT_NE(at.what.find("mesh file not found"), std::string::npos);
}

// The built-in library: exactly these twenty-two scenes (issue 2, §2; scanner_sweep and
// wall_approach for the warning timing, issue 10 §2; cluttered_floor and low_platform for
// Figs. 5.2 and 5.3, issue 11 §1; corridor_hole, dark_rug, kerb_drop, platform_edge, ramp_walk
// and stairs_down_side for the drop-offs, issue 14).
const std::vector<std::string> kLibrary = {
    "carpet_far",     "cluttered_floor",  "corridor",    "corridor_hole", "dark_rug",
    "empty_room",     "height_sweep",     "kerb_drop",   "large_table",   "low_platform",
    "office_clutter", "overhang",         "platform_edge", "ramp_walk",   "rolled_device",
    "scanner_sweep",  "stairs_down",      "stairs_down_side", "stairs_up", "thin_poles",
    "tilt_sweep",     "wall_approach"};

TEST(Library, HasTheTwentyTwoScenesSortedByName) {
  std::vector<std::string> names;
  for (const LibraryEntry& e : ListLibrary()) {
    names.push_back(e.name);
    EXPECT_FALSE(e.description.empty()) << e.name;
    EXPECT_EQ(e.path.parent_path(), LibraryDir());
  }
  EXPECT_EQ(names, kLibrary);
}

TEST(Library, EverySceneLoadsWithinTheAgreedRanges) {
  for (const std::string& name : kLibrary) {
    const Scene s = LoadScene(name);
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.description.empty()) << name;
    // 10-30 s at 5 FPS (issue 2, §2)
    EXPECT_GE(s.duration_s, 10.0) << name;
    EXPECT_LE(s.duration_s, 30.0) << name;
    EXPECT_EQ(s.trajectory.orientation, HoldOrientation::kPortrait) << name;
    // every keyframe inside the room's height range and within the scene's time
    for (const DeviceKeyframe& k : s.trajectory.keyframes) {
      EXPECT_GE(k.height_m, 0.8) << name;  // §3.1: 0.8-1.3 m below the device
      EXPECT_LE(k.height_m, 1.3) << name;
      EXPECT_LE(k.t_s, s.duration_s) << name;
    }
    // the scene has a floor and stays cheap to render
    EXPECT_TRUE(std::any_of(s.objects.begin(), s.objects.end(), [](const SceneObject& o) {
      return o.semantic == SemanticClass::kFloor;
    })) << name;
    EXPECT_LT(s.TriangleCount(), 5000u) << name;
  }
}

// scenes/examples: files outside the suite (issue 5's 30 s audio scene), loadable by path.
TEST(Examples, EveryExampleSceneLoads) {
  const std::filesystem::path dir = kSourceDir / "scenes" / "examples";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const Scene s = LoadScene(entry.path().string());
    EXPECT_EQ(s.name, entry.path().stem().string());  // the file is named after its scene
    ++count;
  }
  EXPECT_GE(count, 1);  // at least office_walk_30s
  // issue 5: the audio goal's scene is 30 s long
  EXPECT_EQ(LoadScene((dir / "office_walk_30s.yaml").string()).duration_s, 30.0);
}

TEST(Library, LoadSceneTakesNamesAndPaths) {
  const std::filesystem::path file = LibraryDir() / "empty_room.yaml";
  EXPECT_EQ(LoadScene(file.string()).name, "empty_room");
  EXPECT_EQ(LoadScene("empty_room").source_file, file.string());
  EXPECT_THROW(LoadScene("no_such_scene"), SceneError);
}

TEST(Library, DirectoryCanBeOverriddenFromTheEnvironment) {
  ::setenv("VWC_SCENE_LIBRARY", kDataDir.c_str(), 1);
  EXPECT_EQ(LibraryDir(), kDataDir);
  ::unsetenv("VWC_SCENE_LIBRARY");
  EXPECT_EQ(LibraryDir(), std::filesystem::path(kSourceDir / "scenes" / "library"));
}

// Field by field: SensorProfile has no operator==.
void ExpectSameProfile(const renderer::SensorProfile& a, const renderer::SensorProfile& b) {
  EXPECT_EQ(a.name, b.name);
  const core::Intrinsics &p = a.intrinsics, &q = b.intrinsics;
  EXPECT_EQ(p.width_px, q.width_px);
  EXPECT_EQ(p.height_px, q.height_px);
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{p.fx_px, q.fx_px},
                                                                   {p.fy_px, q.fy_px},
                                                                   {p.cx_px, q.cx_px},
                                                                   {p.cy_px, q.cy_px},
                                                                   {p.k1, q.k1},
                                                                   {p.k2, q.k2},
                                                                   {p.p1, q.p1},
                                                                   {p.p2, q.p2},
                                                                   {p.k3, q.k3},
                                                                   {a.min_range_m, b.min_range_m},
                                                                   {a.max_range_m, b.max_range_m},
                                                                   {a.hough_k, b.hough_k},
                                                                   {a.hough_d_deg, b.hough_d_deg}})
    EXPECT_DOUBLE_EQ(x, y);
  const renderer::ToFNoiseParams &n = a.noise, &m = b.noise;
  EXPECT_EQ(n.axial_noise, m.axial_noise);
  EXPECT_EQ(n.dropout, m.dropout);
  EXPECT_EQ(n.flying_pixels, m.flying_pixels);
  EXPECT_EQ(n.range_limits, m.range_limits);
  EXPECT_EQ(n.specular_holes, m.specular_holes);
  for (const auto& [x, y] :
       std::vector<std::pair<double, double>>{{n.sigma_floor_m, m.sigma_floor_m},
                                              {n.sigma_ref_m, m.sigma_ref_m},
                                              {n.sigma_ref_amplitude, m.sigma_ref_amplitude},
                                              {n.dropout_amplitude, m.dropout_amplitude},
                                              {n.dropout_softness, m.dropout_softness},
                                              {n.flying_threshold_m, m.flying_threshold_m},
                                              {n.flying_probability, m.flying_probability},
                                              {n.confidence_amplitude, m.confidence_amplitude}})
    EXPECT_DOUBLE_EQ(x, y);
}

TEST(LoadSensorProfile, BuiltInIsItsYamlFileOverTheStructDefaults) {
  const renderer::SensorProfile defaults;  // sensor_profile.h: in-class defaults
  ExpectSameProfile(renderer::Phab2ProProfile(), defaults);
  // renderer/profiles/phab2pro.yaml writes the same values out, but for Eq. 3.1, which
  // `vwc calibrate` fits on the simulated camera (§3.1)
  const renderer::SensorProfile file =
      renderer::LoadSensorProfile((kSourceDir / "renderer/profiles/phab2pro.yaml").string());
  renderer::SensorProfile expected = defaults;
  expected.hough_k = file.hough_k;
  expected.hough_d_deg = file.hough_d_deg;
  ExpectSameProfile(file, expected);
  ExpectSameProfile(renderer::LoadSensorProfile("phab2pro"), expected);  // the name reads the file
  // relative names are looked up in the profile folder, with or without .yaml
  ExpectSameProfile(renderer::LoadSensorProfile("phab2pro.yaml"), expected);
  // a fitted Eq. 3.1 stays near the thesis's (k = 0.1478, d = 163.223 deg on the real phone)
  EXPECT_NEAR(file.hough_k, 0.1478, 0.05);
  EXPECT_NEAR(file.hough_d_deg, 163.223, 3.0);
}

TEST(LoadSensorProfile, BadFilesGiveOneLocatedMessage) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "vwc_bad_profile.yaml";
  std::ofstream(file) << "name: bad\nintrinsics:\n  fx_px: -5\n";
  try {
    renderer::LoadSensorProfile(file.string());
    FAIL() << "a negative focal length must be rejected";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              // fx_px: 1 to 100 000 px (renderer/sensor_profile.cpp)
              file.string() + ":3:10: intrinsics.fx_px: must be between 1 and 100000, got -5");
  }
  std::filesystem::remove(file);
  EXPECT_THROW(renderer::LoadSensorProfile("no_such_profile"), SceneError);
}

TEST(LoadSensorProfile, OmittedFieldsKeepTheBuiltInValues) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "vwc_far_tof.yaml";
  std::ofstream(file) << "max_range_m: 6.0\nnoise: {flying_pixels: false}\n";
  const renderer::SensorProfile p = renderer::LoadSensorProfile(file.string());
  std::filesystem::remove(file);
  EXPECT_EQ(p.name, "vwc_far_tof");  // the file name, when the file gives none
  EXPECT_DOUBLE_EQ(p.max_range_m, 6.0);
  EXPECT_FALSE(p.noise.flying_pixels);
  EXPECT_DOUBLE_EQ(p.intrinsics.fx_px, renderer::Phab2ProProfile().intrinsics.fx_px);
}

}  // namespace
}  // namespace vwc::scenes
