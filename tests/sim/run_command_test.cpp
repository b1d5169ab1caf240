// `vwc run` end to end: on a scene, on a folder written by `vwc render`, and on PCD files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sim/pcd_reader.h"
#include "sim/pcd_writer.h"
#include "tests/sim/vwc_process.h"

namespace vwc::sim {
namespace {

namespace fs = std::filesystem;

// A floor 1 m below a camera pitched 40 deg down, as an organized W x H cloud (NaN above the
// horizon), in the camera frame (x right, y down, z forward), for an undistorted pinhole camera.
struct Grid {
  int width = 64, height = 48;
  double f = 60, cx = 31.5, cy = 23.5;
};
std::vector<float> FloorGrid(const Grid& g, double pitch_deg, double height_m) {
  const double p = pitch_deg * M_PI / 180.0;
  std::vector<float> xyz;
  for (int v = 0; v < g.height; ++v)
    for (int u = 0; u < g.width; ++u) {
      const double xn = (u - g.cx) / g.f, yn = (v - g.cy) / g.f;
      const double down = std::cos(p) * yn + std::sin(p);  // Eq. of PIPELINE.md step 3
      const double z = down > 0.05 ? height_m / down : NAN;
      xyz.insert(xyz.end(), {float(xn * z), float(yn * z), float(z)});
    }
  return xyz;
}

fs::path WritePcd(const fs::path& dir, const std::vector<float>& xyz, std::size_t w, std::size_t h,
                  bool organized) {
  std::vector<float> x, y, z;
  for (std::size_t i = 0; i < xyz.size(); i += 3) {
    if (!organized && std::isnan(xyz[i + 2])) continue;  // unorganized: valid points only
    x.push_back(xyz[i]), y.push_back(xyz[i + 1]), z.push_back(xyz[i + 2]);
  }
  const std::size_t n = x.size();
  PcdTable t(n);
  t.AddFloat("x", x);
  t.AddFloat("y", y);
  t.AddFloat("z", z);
  t.AddFloat("intensity", std::vector<float>(n, 0.5f));
  const fs::path file = dir / (organized ? "organized.pcd" : "loose.pcd");
  std::ofstream(file, std::ios::binary) << (organized ? t.Serialize(w, h) : t.Serialize());
  return file;
}

// Gravity of a camera pitched down by p, in its frame: g (0, cos p, sin p) (y down, z forward).
std::string Gravity(double pitch_deg, double g) {
  const double p = pitch_deg * M_PI / 180.0;
  return "0," + std::to_string(g * std::cos(p)) + "," + std::to_string(g * std::sin(p));
}

TEST(RunCommand, OrganizedPcdGetsItsPointsBackLabelled) {
  const fs::path dir = TempDir("run_pcd");
  const Grid g;
  const std::vector<float> xyz = FloorGrid(g, 15, 1.0);
  const fs::path pcd = WritePcd(dir, xyz, g.width, g.height, true);
  // pitched 15 deg with a 21 deg half field of view: the top rows look above the horizon
  const std::string gravity = Gravity(15, 9.81);
  const Result r = RunVwc("run --cloud " + pcd.string() + " --intrinsics 60,60,31.5,23.5 --gravity " +
                          gravity + " --out " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const PcdData out = ReadPcd(dir / "out" / "organized_labelled.pcd");
  EXPECT_EQ(out.width, 64u);   // the input's grid is kept
  EXPECT_EQ(out.height, 48u);
  ASSERT_TRUE(out.Has("label") && out.Has("intensity"));  // every input field, plus the label
  int floor = 0, none = 0, obstacle = 0;
  for (std::size_t i = 0; i < out.points; ++i) {
    const float label = out.columns.at("label")[i];
    EXPECT_EQ(out.columns.at("z")[i] == out.columns.at("z")[i], label != 0) << i;  // NaN -> 0
    floor += label == 1, none += label == 0, obstacle += label == 2;
  }
  EXPECT_GT(floor, 0.95 * (floor + obstacle));  // a bare floor 1 m below is floor (§3.2)
  EXPECT_GT(none, 0);                           // the rows above the horizon have no return
  EXPECT_TRUE(fs::exists(dir / "out" / "overlay_0000.png"));
}

TEST(RunCommand, UnorganizedPcdIsOrganizedByTheIntrinsics) {
  const fs::path dir = TempDir("run_loose");
  const Grid g;
  const fs::path pcd = WritePcd(dir, FloorGrid(g, 40, 1.1), g.width, g.height, false);
  const std::string gravity = Gravity(40, 1.0);  // any length (issue 3 §6)
  const Result r = RunVwc("run --cloud " + pcd.string() +
                          " --intrinsics 60,60,31.5,23.5 --size 64x48 --gravity " + gravity +
                          " --out " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const PcdData out = ReadPcd(dir / "out" / "loose_labelled.pcd");
  int floor = 0;
  for (float label : out.columns.at("label")) floor += label == 1;
  EXPECT_GT(floor, 0.95 * out.points);  // the same floor, unorganized, is still floor
}

TEST(RunCommand, BadIntrinsicsFailWithOneMessageAndNoOutput) {
  const fs::path dir = TempDir("run_bad");
  const Grid g;
  const fs::path pcd = WritePcd(dir, FloorGrid(g, 40, 1.0), g.width, g.height, true);
  const Result r = RunVwc("run --cloud " + pcd.string() + " --intrinsics 60,abc,31.5,23.5 --gravity 0,1,0 --out " +
                          (dir / "out").string());
  EXPECT_EQ(r.status, 1);  // DESIGN.md: exit 1 on bad input
  EXPECT_NE(r.output.find("--intrinsics"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(RunCommand, CorruptPcdNamesTheFile) {
  const fs::path dir = TempDir("run_corrupt");
  std::ofstream(dir / "junk.pcd") << "not a point cloud\n";
  const Result r = RunVwc("run --cloud " + (dir / "junk.pcd").string() +
                          " --intrinsics 60,60,31.5,23.5 --gravity 0,1,0 --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("junk.pcd"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(RunCommand, SceneAndRenderedFolderGiveTheSameLabels) {
  const fs::path dir = TempDir("run_scene");
  ASSERT_EQ(RunVwc("render empty_room --frames 3 --out " + (dir / "frames").string()).status, 0);
  const Result a = RunVwc("run empty_room --frames 3 --out " + (dir / "a").string());
  ASSERT_EQ(a.status, 0) << a.output;
  const Result b = RunVwc("run " + (dir / "frames").string() + " --out " + (dir / "b").string());
  ASSERT_EQ(b.status, 0) << b.output;
  for (const char* f : {"frame_0002.json"}) {
    const auto ja = nlohmann::json::parse(ReadAll(dir / "a" / f));
    const auto jb = nlohmann::json::parse(ReadAll(dir / "b" / f));
    EXPECT_EQ(ja["labels"], jb["labels"]);  // the folder holds exactly what the scene renders
    EXPECT_EQ(ja["plane"]["verdict"], "accepted");  // an empty room's floor is found (§3.2)
  }
  EXPECT_TRUE(fs::exists(dir / "a" / "vdisparity_0000.png"));
  EXPECT_TRUE(fs::exists(dir / "a" / "run.json"));
}

}  // namespace
}  // namespace vwc::sim
