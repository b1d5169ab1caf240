// Issue 13: bad input of every class the hostile-input campaign found, at the readers of scenes/:
// the shared number parsers and file reads (core/input/input_checks.h), the mesh readers, the YAML
// reader and the scene checks. Each input is built here; each expectation is the exact message.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/input/input_checks.h"
#include "core/input/input_limits.h"
#include "scenes/mesh_import.h"
#include "scenes/scene_file.h"
#include "tests/input_error_message.h"

namespace vwc::scenes {
namespace {

std::string MeshError(const std::string& bytes, const std::string& name) {
  return MessageOf([&] { ParseMesh(bytes, name); });
}

std::string SceneErrorOf(const std::string& yaml) {
  return MessageOf([&] { ParseScene(yaml, "s.yaml"); });
}

// --- numbers with a field name ------------------------------------------------------------------

TEST(ParseNumbers, RefuseWhatIsNotAFiniteNumber) {
  EXPECT_EQ(input::ParseDouble("1.5", "--x"), 1.5);
  EXPECT_EQ(input::ParseDouble("+2", "--x"), 2.0);
  EXPECT_EQ(MessageOf([] { input::ParseDouble("nan", "--x"); }), "--x: 'nan' is not a number");
  EXPECT_EQ(MessageOf([] { input::ParseDouble("inf", "--x"); }), "--x: 'inf' is not a number");
  EXPECT_EQ(MessageOf([] { input::ParseDouble("", "--x"); }), "--x: '' is not a number");
  // beyond a double: a short message, never the 309 digits of DBL_MAX
  EXPECT_EQ(MessageOf([] { input::ParseDouble("1e400", "--x"); }),
            "--x: 1e400 is out of range (at most 1e+300 in magnitude)");
  // a denormal is a number (the campaign saw "4e-320 is not a number")
  EXPECT_GT(input::ParseDouble("4e-320", "--x"), 0.0);
}

TEST(ParseNumbers, SeedsAreNeverWrapped) {
  EXPECT_EQ(input::ParseUnsigned("18446744073709551615", "--seed"),
            18446744073709551615ull);  // 2^64-1
  // "-1" was read as 2^64 - 1 by CLI11's conversion
  EXPECT_EQ(MessageOf([] { input::ParseUnsigned("-1", "--seed"); }),
            "--seed: '-1' is not a whole number >= 0");
  EXPECT_EQ(MessageOf([] { input::ParseUnsigned("18446744073709551616", "--seed"); }),
            "--seed: must be at most 18446744073709551615, got 18446744073709551616");
}

TEST(ParseNumbers, ImageSizesNeedBothSides) {
  const input::ImageSize s = input::ParseImageSize("224x172", "--size");
  EXPECT_EQ(s.width_px, 224);  // the Phab 2 Pro's ToF image, §4.4.1
  EXPECT_EQ(s.height_px, 172);
  // "224x" and "x172" crashed vwc run (an empty list indexed)
  EXPECT_EQ(MessageOf([] { input::ParseImageSize("224x", "--size"); }),
            "--size: expected WxH, e.g. 224x172, got '224x'");
  EXPECT_EQ(MessageOf([] { input::ParseImageSize("x172", "--size"); }),
            "--size: expected WxH, e.g. 224x172, got 'x172'");
  EXPECT_EQ(MessageOf([] { input::ParseImageSize("0x172", "--size"); }),
            "--size: must be between 1 and 4096, got 0");  // kMaxImageSidePx
}

TEST(ParseNumbers, ListsHaveOneOfTheirLengths) {
  EXPECT_EQ(input::ParseDoubleList("1,2,3", "--gravity", {3}).size(), 3u);
  EXPECT_EQ(MessageOf([] { input::ParseDoubleList("1,,3", "--gravity", {3}); }),
            "--gravity: '' is not a number");
  EXPECT_EQ(MessageOf([] {
              input::ParseDoubleList("1,2", "--intrinsics", {4, 9});
            }),
            "--intrinsics: expected 4 or 9 comma-separated numbers, got 2");
}

TEST(Printable, NoRawBytesReachTheTerminal) {
  // control bytes and invalid UTF-8 as \xNN; valid UTF-8 (a file name "Küche") as it is
  EXPECT_EQ(input::Printable(std::string("a\x1b[31m\xff", 7)), "a\\x1B[31m\\xFF");
  EXPECT_EQ(input::Printable("K\xc3\xbc"
                             "che"),
            "K\xc3\xbc"
            "che");
  EXPECT_EQ(input::Printable(std::string(100, 'x'), 4), "xxxx...");
}

TEST(JsonDepth, CountsNestingOutsideStrings) {
  EXPECT_EQ(input::JsonDepth(R"({"a": [1, {"b": "[[["}]})"),
            3);  // the brackets in the string do not count
  EXPECT_EQ(input::JsonDepth(std::string(100000, '[')), 100000);  // the campaign's stack overflow
}

// --- files: bounded, regular -------------------------------------------------------------------

TEST(ReadBoundedFile, RefusesDevicesAndLargeFiles) {
  // /dev/zero never ends: a scene file of it ran to the memory limit
  EXPECT_EQ(MessageOf([] { input::ReadBoundedFile("/dev/zero", 100); }),
            "/dev/zero: not a regular file");
  const std::filesystem::path big = std::filesystem::temp_directory_path() / "vwc_bounded_test";
  std::ofstream(big) << std::string(101, 'x');
  EXPECT_EQ(MessageOf([&] { input::ReadBoundedFile(big, 100); }),
            big.string() + ": 101 bytes, more than the limit of 100");
  EXPECT_EQ(input::ReadBoundedFile(big, 101).size(), 101u);
  std::filesystem::remove(big);
}

// --- meshes ------------------------------------------------------------------------------------

TEST(ParseMesh, ReadsObjWithNegativeIndicesAndPolygons) {
  // a unit square as one quad, its corners named from the end: two triangles
  const TriangleMesh m =
      ParseMesh("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf -4 -3/1 -2//1 -1\n", "q.obj");
  EXPECT_EQ(m.vertices.size(), 4u);
  ASSERT_EQ(m.triangles.size(), 2u);  // a fan: (0, 1, 2), (0, 2, 3)
  EXPECT_EQ(m.triangles[1], Eigen::Vector3i(0, 2, 3));
}

TEST(ParseMesh, ObjIndicesOutOfRangeAreErrors) {
  // copied unchecked before: invalid reads and different output on every run
  EXPECT_EQ(MeshError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999\n", "m.obj"),
            "m.obj:4: f: vertex index 99999 out of range (3 vertices so far)");
  EXPECT_EQ(MeshError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "m.obj"),
            "m.obj:4: f: '0' is not a vertex index (1-based, or negative)");
  EXPECT_EQ(MeshError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", "m.obj"),
            "m.obj:4: f: vertex index -4 out of range (3 vertices so far)");
}

TEST(ParseMesh, VerticesMustBeFiniteAndSane) {
  EXPECT_EQ(MeshError("v nan 0 0\n", "m.obj"), "m.obj:1: v: expected three numbers x y z");
  EXPECT_EQ(MeshError("v 1e300 0 0\n", "m.obj"),
            "m.obj:1: vertex coordinate 1e+300 is not a finite number within 1e+06");
}

// A PLY header for `vertices` vertices (x y z float) and `faces` faces (uchar count, int indices).
std::string PlyHeader(const std::string& format, int vertices, int faces,
                      const std::string& vertex_props =
                          "property float x\nproperty float y\n"
                          "property float z\n") {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(vertices) + "\n" +
         vertex_props + "element face " + std::to_string(faces) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

TEST(ParseMesh, ReadsBinaryPly) {
  std::string ply = PlyHeader("binary_little_endian", 3, 1);
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f})
    ply.append(reinterpret_cast<const char*>(&v), 4);
  ply.push_back(3);
  for (int i : {0, 1, 2}) ply.append(reinterpret_cast<const char*>(&i), 4);
  const TriangleMesh m = ParseMesh(ply, "t.ply");
  ASSERT_EQ(m.triangles.size(), 1u);  // the one triangle written
  EXPECT_EQ(m.vertices[1], Eigen::Vector3f(1, 0, 0));
}

TEST(ParseMesh, BrokenPlyFilesAreErrorsNotCrashes) {
  // vertices without x, y, z crashed VTK's reader
  EXPECT_EQ(MeshError(PlyHeader("ascii", 1, 0, "property float u\n") + "0\n", "m.ply"),
            "m.ply: element vertex: needs scalar properties x, y and z");
  // a face list whose count runs past the data crashed it too
  std::string ply = PlyHeader("binary_little_endian", 3, 1);
  ply.append(36, '\0');                   // three vertices at the origin
  ply.push_back(static_cast<char>(200));  // 200 indices announced, none there
  EXPECT_EQ(MeshError(ply, "m.ply"), "m.ply: element face 0: the file ends before its data");
  // a header that lies about its vertex count (VTK printed 3 million lines of log)
  EXPECT_EQ(MeshError(PlyHeader("binary_little_endian", 3000000, 0), "m.ply"),
            "m.ply: element vertex: the file is too short for its 3000000 items");
  // end_header as the file's last bytes, without a newline (an out_of_range found by fuzz_mesh)
  EXPECT_EQ(MeshError("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float "
                      "y\nproperty float z\nend_header",
                      "m.ply"),
            "m.ply: element vertex: the file is too short for its 1 items");
  // an ascii index beyond any integer (undefined behaviour in its cast, found by fuzz_mesh)
  EXPECT_EQ(MeshError(PlyHeader("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 6.6e22\n", "m.ply"),
            "m.ply: element face 0: '6.6e+22' is not a vertex index");
  // an index out of range
  EXPECT_EQ(MeshError(PlyHeader("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 99999\n", "m.ply"),
            "m.ply:element face 0: vertex index 99999 out of range (3 vertices, counted from 0)");
}

// --- the YAML reader and the scene checks ------------------------------------------------------

const std::string kTrajectory = "trajectory: {keyframes: [{t_s: 0}]}\n";

TEST(SceneChecks, TaggedStringsAreNotNumbers) {
  // `!!str 15` is a text by YAML's rules; it was read as the number 15
  EXPECT_EQ(SceneErrorOf("duration_s: !!str 15\nobjects: []\n" + kTrajectory),
            "s.yaml:1:13: duration_s: expected a number, got '15' tagged tag:yaml.org,2002:str");
}

TEST(SceneChecks, ASecondDocumentIsAnError) {
  // it was silently ignored
  EXPECT_EQ(SceneErrorOf("duration_s: 10\nobjects: []\n" + kTrajectory + "---\nduration_s: 5\n"),
            "s.yaml:4:1: document: a second YAML document; a file holds one");  // at its ---
  // markers around the one document are fine
  EXPECT_EQ(SceneErrorOf("%YAML 1.2\n---\nduration_s: 10\nobjects: []\n" + kTrajectory + "...\n"),
            "");
  // a lone ',' made yaml-cpp's LoadAll loop for ever, allocating (found by fuzz_scene_yaml)
  EXPECT_EQ(SceneErrorOf(","), "s.yaml:1:1: document: expected a map, got nothing");
}

TEST(SceneChecks, AnUnclosedQuoteIsNamedAsSuch) {
  // it swallowed the rest of the file and the message said "duration_s: missing required field"
  EXPECT_EQ(SceneErrorOf("name: \"abc\nduration_s: 10\nobjects: []\n" + kTrajectory),
            "s.yaml:1:7: syntax: a quote that is never closed (it would take in the rest of the "
            "file)");
  // quotes inside a plain text, doubled single quotes and quotes in comments are not openings
  EXPECT_EQ(SceneErrorOf("description: It's here # don't\nname: ab\nduration_s: 10\n"
                         "materials:\n  - name: 'a''b'\n    reflectivity: 0.5\n"
                         "objects: []\n" +
                         kTrajectory),
            "");
}

TEST(SceneChecks, TableLegsMustFitUnderTheTop) {
  EXPECT_EQ(SceneErrorOf("duration_s: 10\nobjects:\n  - table: {size_m: [0.4, 0.4], leg_radius_m: "
                         "0.3}\n" +
                         kTrajectory),
            "s.yaml:3:47: objects[0].table.leg_radius_m: legs 0.6 m wide do not fit under a top "
            "0.4 m wide");
}

TEST(SceneChecks, AFloorMayNotCoverAStairWell) {
  // FORMAT.md: the floor must leave the well (1.2 m wide, 8 x 0.28 + 1.5 m long) open
  const std::string stairs = "  - stairs: {going: down, start_m: [0, 2]}\n";
  EXPECT_EQ(SceneErrorOf("duration_s: 10\nobjects:\n  - floor: {rects_m: [[-5, -5, 5, 10]]}\n" +
                         stairs + kTrajectory),
            "s.yaml:3:23: objects[0].floor.rects_m[0]: this floor rectangle covers the stair well "
            "of objects[1].stairs (line 4); leave the well open (FORMAT.md, Stairs down)");
  // the floor around the well, up to its edges, is fine
  EXPECT_EQ(SceneErrorOf("duration_s: 10\nobjects:\n  - floor: {rects_m: [[-5, -5, 5, 2], [-5, "
                         "2, -0.6, 10], [0.6, 2, 5, 10], [-0.6, 5.74, 0.6, 10]]}\n" +
                         stairs + kTrajectory),
            "");
}

TEST(SceneChecks, SceneFilesAreBounded) {
  EXPECT_EQ(MessageOf([] { LoadSceneFile("/dev/zero"); }),
            "/dev/zero:1:1: file: not a regular file");
}

}  // namespace
}  // namespace vwc::scenes
