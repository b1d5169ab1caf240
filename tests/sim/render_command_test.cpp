// `vwc render` end to end, and the file formats it writes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sim/io/atomic_output.h"
#include "sim/io/frame_io.h"
#include "sim/io/pcd_reader.h"
#include "sim/io/pcd_writer.h"
#include "tests/sim/vwc_process.h"

namespace vwc::sim {
namespace {

namespace fs = std::filesystem;

// A small scene: a room corner with a box, 1 s long (5 frames at 5 FPS).
const char* kSmallScene = R"(name: small_test
description: a box in a room corner
duration_s: 1.0
objects:
  - floor: {rects_m: [[-3, -1, 3, 6]]}
  - wall: {from_m: [-3, 6], to_m: [3, 6], height_m: 2.5}
  - box: {position_m: [0.3, 2.0], size_m: [0.5, 0.5, 0.7], material: wood}
trajectory:
  keyframes:
    - {t_s: 0, position_m: [0, 0], height_m: 1.1, yaw_deg: 0, tilt_deg: 35, roll_deg: 0}
    - {t_s: 1, position_m: [0, 0.5], height_m: 1.1, yaw_deg: 5, tilt_deg: 35, roll_deg: 0}
)";

fs::path WriteScene(const fs::path& dir, const std::string& text) {
  const fs::path file = dir / "scene.yaml";
  std::ofstream(file) << text;
  return file;
}

TEST(PcdTable, PclReadsWhatWeWrite) {
  PcdTable table(3);
  table.AddFloat("x", {1.5f, -2.0f, 0.25f});
  table.AddUint16("object", {7, 0, 65535});
  table.AddUint8("class", {1, 2, 3});
  const fs::path file = TempDir("pcd") / "t.pcd";
  WriteFileAtomic(file, table.Serialize());
  const PcdData pcd = ReadPcd(file);
  ASSERT_EQ(pcd.points, 3u);  // three points written above
  EXPECT_EQ(pcd.columns.at("x"), (std::vector<float>{1.5f, -2.0f, 0.25f}));
  EXPECT_EQ(pcd.columns.at("object"), (std::vector<float>{7, 0, 65535}));
  EXPECT_EQ(pcd.columns.at("class"), (std::vector<float>{1, 2, 3}));
}

TEST(PcdReader, CorruptFileNamesTheFile) {
  const fs::path file = TempDir("corrupt") / "broken.pcd";
  std::ofstream(file) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nDATA binary\n";
  try {
    ReadPcd(file);
    FAIL() << "a corrupt PCD was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.pcd"), std::string::npos) << e.what();
  }
}

TEST(StagedDir, NothingAppearsWithoutCommit) {
  const fs::path dir = TempDir("staged") / "out";
  {
    StagedDir staged(dir);
    std::ofstream(staged.Path() / "a.txt") << "half";
  }
  EXPECT_FALSE(fs::exists(dir));  // destroyed without Commit(): no output at all
  {
    StagedDir staged(dir);
    std::ofstream(staged.Path() / "a.txt") << "whole";
    staged.Commit();
  }
  EXPECT_EQ(ReadAll(dir / "a.txt"), "whole");
}

TEST(RenderCommand, WritesFramesThatReadBack) {
  const fs::path dir = TempDir("render");
  const fs::path scene = WriteScene(dir, kSmallScene);
  const Result r = RunVwc("render " + scene.string() + " --out " + (dir / "frames").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(dir / "frames" / "frames.json"));
  EXPECT_EQ(j["scene"], "small_test");
  ASSERT_EQ(j["frames"].size(), 5u);                                 // 1 s at 5 FPS
  EXPECT_DOUBLE_EQ(j["frames"][1]["timestamp"].get<double>(), 0.2);  // 0.2 s steps (§3.1)
  for (const char* key : {"cloud", "truth", "depth", "truth_depth", "labels", "objects"})
    EXPECT_TRUE(fs::exists(dir / "frames" / j["frames"][0][key].get<std::string>())) << key;
  // the folder reads back into the pipeline's input contract
  const FramesDir frames = ReadFramesDir(dir / "frames");
  ASSERT_EQ(frames.frames.size(), 5u);
  EXPECT_GT(frames.frames[0].points.size(), 1000u);  // a room in view returns thousands of points
  EXPECT_EQ(frames.truth[0].size(), frames.frames[0].points.size());
  EXPECT_NEAR(core::TiltDeg(frames.frames[0].gravity_camera), 35.0, 1e-6);  // keyframe tilt
}

TEST(RenderCommand, SameSeedSameBytesOtherSeedOtherNoise) {
  const fs::path dir = TempDir("determinism");
  const fs::path scene = WriteScene(dir, kSmallScene);
  for (const char* run : {"a", "b"})
    ASSERT_EQ(
        RunVwc("render " + scene.string() + " --frames 2 --seed 7 --out " + (dir / run).string())
            .status,
        0);
  ASSERT_EQ(
      RunVwc("render " + scene.string() + " --frames 2 --seed 8 --out " + (dir / "c").string())
          .status,
      0);
  for (const char* f : {"frames.json", "cloud_0001.pcd", "truth_0001.pcd", "depth_0001.png"})
    EXPECT_EQ(ReadAll(dir / "a" / f), ReadAll(dir / "b" / f)) << f;
  EXPECT_NE(ReadAll(dir / "a" / "cloud_0001.pcd"), ReadAll(dir / "c" / "cloud_0001.pcd"));
}

TEST(RenderCommand, BrokenSceneFileFailsWithOneMessageAndWritesNothing) {
  const fs::path dir = TempDir("broken");
  std::string text = kSmallScene;
  text.replace(text.find("height_m: 1.1, yaw_deg: 0"), 13, "height_m: 3.1");  // outside 0.3-2.5
  const fs::path scene = WriteScene(dir, text);
  const Result r = RunVwc("render " + scene.string() + " --out " + (dir / "frames").string());
  EXPECT_EQ(r.status, 1);  // DESIGN.md: exit 1 on bad input
  EXPECT_NE(r.output.find("scene.yaml:10:"), std::string::npos) << r.output;  // line of the field
  EXPECT_NE(r.output.find("height_m"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "frames"));
}

TEST(RenderCommand, BenchPrintsOneJsonLine) {
  const fs::path dir = TempDir("bench");
  const Result r =
      RunVwc("render " + WriteScene(dir, kSmallScene).string() + " --bench --frames 3");
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  EXPECT_EQ(j["frames"], 3);  // --frames 3
  EXPECT_GT(j["fps"].get<double>(), 0.0);
  EXPECT_GT(j["valid_fraction"].get<double>(), 0.0);
  EXPECT_LE(j["valid_fraction"].get<double>(), 1.0);  // a fraction of the pixels
}

TEST(Cli, UnknownSceneAndImpossibleParameterFail) {
  EXPECT_EQ(RunVwc("render no_such_scene --out /tmp/vwc_never").status, 1);
  EXPECT_FALSE(fs::exists("/tmp/vwc_never"));
  EXPECT_EQ(RunVwc("render empty_room --frames -3 --out /tmp/vwc_never").status, 1);
  EXPECT_EQ(RunVwc("render empty_room --noise maybe --out /tmp/vwc_never").status, 1);
  EXPECT_FALSE(fs::exists("/tmp/vwc_never"));
}

}  // namespace
}  // namespace vwc::sim
