// `vwc run` end to end: on a scene, on a folder written by `vwc render`, and on PCD files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sim/io/pcd_reader.h"
#include "sim/io/pcd_writer.h"
#include "sim/io/png_io.h"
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
  const Result r =
      RunVwc("run --cloud " + pcd.string() + " --intrinsics 60,60,31.5,23.5 --gravity " + gravity +
             " --out " + (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const PcdData out = ReadPcd(dir / "out" / "organized_labelled.pcd");
  EXPECT_EQ(out.width, 64u);  // the input's grid is kept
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

// The floor grid's depth as a 16-bit PNG in TUM's units (metres = value / 5000, 0 = no reading).
fs::path WriteDepthPng(const fs::path& dir, const std::vector<float>& xyz, const Grid& g) {
  std::vector<std::uint16_t> values;
  for (std::size_t i = 2; i < xyz.size(); i += 3)
    values.push_back(std::isnan(xyz[i]) ? 0
                                        : static_cast<std::uint16_t>(std::lround(xyz[i] * 5000)));
  const fs::path file = dir / "depth.png";
  std::ofstream(file, std::ios::binary) << EncodePngGray16(g.width, g.height, values);
  return file;
}

TEST(RunCommand, DepthPngRunsAsTheSamePcdDoes) {
  const fs::path dir = TempDir("run_depth");
  const Grid g;
  std::vector<float> xyz = FloorGrid(g, 15, 1.0);
  // beyond 13.1 m a PNG in TUM's units cannot hold the depth (65535 / 5000): no reading in both
  for (std::size_t i = 0; i < xyz.size(); i += 3)
    if (xyz[i + 2] > 13) xyz[i] = xyz[i + 1] = xyz[i + 2] = NAN;
  const fs::path png = WriteDepthPng(dir, xyz, g);
  const fs::path pcd = WritePcd(dir, xyz, g.width, g.height, true);
  const std::string camera = " --intrinsics 60,60,31.5,23.5 --gravity " + Gravity(15, 9.81);
  const Result depth = RunVwc("run --depth " + png.string() + " --depth-scale 5000" + camera +
                              " --out " + (dir / "depth").string());
  ASSERT_EQ(depth.status, 0) << depth.output;
  const Result cloud =
      RunVwc("run --cloud " + pcd.string() + camera + " --out " + (dir / "cloud").string());
  ASSERT_EQ(cloud.status, 0) << cloud.output;
  const auto frame = [](const fs::path& out) {
    return nlohmann::json::parse(ReadAll(out / "run.json"))["frames"][0];
  };
  const nlohmann::json d = frame(dir / "depth"), c = frame(dir / "cloud");
  // the same floor from its depth alone (0.2 mm steps): the same verdict, nearly every point
  EXPECT_EQ(d["verdict"], c["verdict"]);
  const double floor_d = d["floor_points"].get<double>(), floor_c = c["floor_points"].get<double>();
  EXPECT_GT(floor_c, 0);
  EXPECT_NEAR(floor_d, floor_c, 0.01 * floor_c);  // within 1 % of the PCD's floor
  EXPECT_TRUE(fs::exists(dir / "depth" / "overlay_0000.png"));
}

TEST(RunCommand, DepthPngNeedsItsScale) {
  const fs::path dir = TempDir("run_depth_scale");
  const Grid g;
  const fs::path png = WriteDepthPng(dir, FloorGrid(g, 15, 1.0), g);
  const Result r =
      RunVwc("run --depth " + png.string() +
             " --intrinsics 60,60,31.5,23.5 --gravity 0,1,0 --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 1);  // DESIGN.md: bad input
  EXPECT_NE(r.output.find("--depth needs --depth-scale"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));  // no half-written output
}

TEST(RunCommand, BadIntrinsicsFailWithOneMessageAndNoOutput) {
  const fs::path dir = TempDir("run_bad");
  const Grid g;
  const fs::path pcd = WritePcd(dir, FloorGrid(g, 40, 1.0), g.width, g.height, true);
  const Result r =
      RunVwc("run --cloud " + pcd.string() +
             " --intrinsics 60,abc,31.5,23.5 --gravity 0,1,0 --out " + (dir / "out").string());
  EXPECT_EQ(r.status, 1);  // DESIGN.md: exit 1 on bad input
  EXPECT_NE(r.output.find("--intrinsics"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(RunCommand, CorruptPcdNamesTheFile) {
  const fs::path dir = TempDir("run_corrupt");
  std::ofstream(dir / "junk.pcd") << "not a point cloud\n";
  const Result r =
      RunVwc("run --cloud " + (dir / "junk.pcd").string() +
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
