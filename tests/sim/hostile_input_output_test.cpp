// Issue 24, the second hostile-input campaign's classes 3 to 5 end to end: files outside the
// output never read or replaced (paths and names from inputs), outputs checked before the work and
// committed as a set, and memory bounded by the data rather than by declared sizes. Every refusal
// is exit 1 with one line naming the file (or option) and the field, and nothing written.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/input/input_checks.h"
#include "core/input/input_limits.h"
#include "eval/hazard_truth.h"
#include "scenes/builders.h"
#include "scenes/scene_file.h"
#include "sim/io/pcd_writer.h"
#include "sim/io/png_io.h"
#include "tests/input_error_message.h"
#include "tests/sim/hostile_input.h"
#include "tests/sim/vwc_process.h"

namespace vwc::sim {
namespace {

namespace fs = std::filesystem;

class HostileOutput : public TempDirTest {
 protected:
  fs::path Out() const { return dir_ / "out"; }

  // A folder written by `vwc render` (`frames` frames of empty_room), frames.json edited.
  fs::path EditedFrames(int frames, const std::function<void(nlohmann::json&)>& edit) {
    return sim::EditedFrames(dir_, edit, frames);
  }

  // A shard's report folder of one frame of empty_room, combined only.
  fs::path Shard() {
    const fs::path shard = dir_ / "shard";
    EXPECT_EQ(
        RunVwc("eval empty_room --frames 1 --methods combined --report " + shard.string()).status,
        0);
    return shard;
  }
};

// A scene file with this name line (or none) around one floor.
std::string SceneText(const std::string& name_line, double floor_to_m = 4) {
  return name_line + "duration_s: 1\nobjects:\n  - floor:\n      rects_m: [[-2, -1, 2, " +
         std::to_string(floor_to_m) + "]]\ntrajectory: {keyframes: [{t_s: 0}]}\n";
}

// --- class 3: nothing outside the output folder read or replaced ---------------------------------

TEST_F(HostileOutput, ReportMergeRefusesPicturePathsOutsideTheReport) {
  // "../../victim.txt" (or an absolute path) as a worst frame's picture copied that file
  const fs::path victim = WriteFile(dir_ / "victim.txt", "precious\n");
  const fs::path shard = Shard();
  const fs::path report = shard / "report.json";
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(ReadAll(report));
  ASSERT_FALSE(j["scenes"][0]["methods"]["combined"]["worst_frame"].is_null());
  for (const std::string& path : {std::string("../../victim.txt"), victim.string()}) {
    j["scenes"][0]["methods"]["combined"]["worst_frame"]["overlay_png"] = path;
    const std::string text = j.dump(1);
    WriteFile(report, text);
    const std::string why = path[0] == '/' ? "'" + path + "' is absolute, not inside the folder"
                                           : "'" + path +
                                                 "' is not a path inside the folder: '..' starts "
                                                 "with '.'";  // input::RelativePathProblem
    ExpectRefused(RunVwc("report merge " + report.string() + " --report " + Out().string()),
                  report.string() + ":" + PositionOf(text, "\"" + path + "\"") +
                      ": scenes[0].methods.combined.worst_frame.overlay_png: " + why);
    EXPECT_FALSE(fs::exists(Out()));
  }
  EXPECT_EQ(ReadAll(victim), "precious\n");
}

TEST_F(HostileOutput, ReportMergeRefusesPicturesBehindSymbolicLinks) {
  // a plain relative path whose file is a link to a file outside the report folder
  const fs::path victim = WriteFile(dir_ / "victim.txt", "precious\n");
  const fs::path shard = Shard();
  const fs::path report = shard / "report.json";
  const nlohmann::json j = nlohmann::json::parse(ReadAll(report));
  const std::string picture = j["scenes"][0]["methods"]["combined"]["worst_frame"]["overlay_png"];
  ASSERT_TRUE(fs::is_regular_file(shard / picture)) << picture;
  fs::remove(shard / picture);
  fs::create_symlink(victim, shard / picture);
  ExpectRefused(RunVwc("report merge " + report.string() + " --report " + Out().string()),
                report.string() + ": worst_frame: the picture " + picture +
                    " is a symbolic link (" + (shard / picture).string() +
                    "), not a file inside the report's folder");
  EXPECT_FALSE(fs::exists(Out()));
  // the pictures folder itself a link
  fs::remove(shard / picture);
  fs::rename(shard / "pictures", dir_ / "elsewhere");
  fs::create_directory_symlink(dir_ / "elsewhere", shard / "pictures");
  ExpectRefused(RunVwc("report merge " + report.string() + " --report " + Out().string()),
                report.string() + ": worst_frame: the picture " + picture +
                    " is a symbolic link (" + (shard / "pictures").string() +
                    "), not a file inside the report's folder");
  EXPECT_EQ(ReadAll(victim), "precious\n");
}

TEST_F(HostileOutput, SceneNamesMustBePlainFileNames) {
  // "../../X" wrote pictures beside the report folder; "a/b" failed at the end of the run; a
  // 240-character name failed or not with the PID's digits; control bytes were printed raw
  const std::string long_name(240, 'n');
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"../../X", "'../../X' has characters other than A-Z a-z 0-9 . _ -"},
      {"a/b", "'a/b' has characters other than A-Z a-z 0-9 . _ -"},
      {long_name, "240 characters, more than 64"},                           // input::kMaxNameChars
      {"a\\x1bb", "'a\\x1Bb' has characters other than A-Z a-z 0-9 . _ -"},  // ESC as \x1b
      {".hidden", "'.hidden' starts with '.'"}};
  for (const auto& [name, why] : cases) {
    const fs::path scene = WriteFile(dir_ / "s.yaml", SceneText("name: \"" + name + "\"\n"));
    // the name's value starts at line 1, column 7 ("name: " is 6 characters)
    ExpectRefused(RunVwc("eval " + scene.string() + " --frames 1 --report " + Out().string()),
                  scene.string() + ":1:7: name: " + why);
    EXPECT_FALSE(fs::exists(Out()));
  }
  // a name taken from the file's own name is held to the same rule
  const fs::path unnamed = WriteFile(dir_ / "a b.yaml", SceneText(""));
  ExpectRefused(RunVwc("run '" + unnamed.string() + "' --frames 1 --out " + Out().string()),
                unnamed.string() +
                    ":1:1: document: name (from the file name): 'a b' has characters other "
                    "than A-Z a-z 0-9 . _ -");
  // every library scene's name passes
  for (const fs::directory_entry& e : fs::directory_iterator(scenes::LibraryDir()))
    EXPECT_EQ(input::FileNameProblem(e.path().stem().string(), input::kMaxNameChars), "");
}

TEST_F(HostileOutput, RecordingAndFramesNamesMustBePlainFileNames) {
  // a recording's name makes the file names of its pictures
  const fs::path manifest = WriteFile(dir_ / "recordings.json",
                                      R"({"recordings": [{"name": "../../X", "file": "x.pcd"}]})");
  ExpectRefused(RunVwc("eval empty_room --frames 1 --report " + Out().string() +
                       " --real=" + manifest.string()),
                manifest.string() + ":" + PositionOf(ReadAll(manifest), "\"../../X\"") +
                    ": recordings[0].name: '../../X' has characters other than A-Z a-z 0-9 . _ -");
  EXPECT_FALSE(fs::exists(Out()));
  // a frames folder's scene name names what is written of it
  const fs::path frames = EditedFrames(1, [](nlohmann::json& j) { j["scene"] = "a/b"; });
  ExpectRefused(RunVwc("run " + frames.string() + " --out " + Out().string()),
                (frames / "frames.json").string() + ":" +
                    PositionOf(ReadAll(frames / "frames.json"), "\"a/b\"") +
                    ": scene: 'a/b' has characters other than A-Z a-z 0-9 . _ -");
  EXPECT_FALSE(fs::exists(Out()));
}

TEST(InputNames, PathsInAReportStayInsideItsFolder) {
  // the rule every path read from a report passes (input::RelativePathProblem): plain parts only
  EXPECT_EQ(input::RelativePathProblem("pictures/office_clutter_combined_s1_f0003_overlay.png"),
            "");
  EXPECT_EQ(input::RelativePathProblem("pictures//x.png"),
            "'pictures//x.png' is not a path inside the folder: must not be empty");
  EXPECT_EQ(input::RelativePathProblem("pictures/"),
            "'pictures/' is not a path inside the folder: must not be empty");
  EXPECT_EQ(input::RelativePathProblem("./x.png"),
            "'./x.png' is not a path inside the folder: '.' starts with '.'");
  EXPECT_EQ(input::RelativePathProblem("a\\..\\x.png"),
            "'a\\..\\x.png' is not a path inside the folder: 'a\\..\\x.png' has characters "
            "other than A-Z a-z 0-9 . _ -");
  EXPECT_EQ(input::RelativePathProblem(""), "must not be empty");
  // a part of 255 characters is a file name (NAME_MAX), one of 256 is not
  EXPECT_EQ(input::RelativePathProblem(std::string(255, 'p')), "");
  EXPECT_NE(input::RelativePathProblem(std::string(256, 'p')), "");
}

// --- class 4: outputs checked first, committed as a set
// -------------------------------------------

// FNV-1a 64 as the tune record line states it, computed here.
std::string Fnv1a64(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;                      // the FNV-1a offset basis
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ull;  // the FNV 64-bit prime
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

TEST_F(HostileOutput, TuneChecksBothOutputsBeforeTheSearch) {
  // --out onto a folder wrote X.search.json first and failed only then
  const std::string search =
      "tune --scenes empty_room --budget 1 --frames 1 --train-seeds 1 "
      "--test-seeds 2 --out ";
  fs::create_directories(dir_ / "folder");
  ExpectRefused(
      RunVwc(search + (dir_ / "folder").string()),
      (dir_ / "folder").string() + ": exists and is not a regular file; refusing to replace it");
  EXPECT_FALSE(fs::exists(dir_ / "folder.search.json"));
  ExpectRefused(RunVwc(search + "''"), "--out: must name a file");
  // a device: as root, /dev/full.search.json was created beside it
  ExpectRefused(RunVwc(search + "/dev/full"),
                "/dev/full: exists and is not a regular file; refusing to replace it");
  EXPECT_FALSE(fs::exists("/dev/full.search.json"));
  ExpectRefused(RunVwc(search + (dir_ / "sub").string() + "/"),
                (dir_ / "sub").string() + "/: not a file name");
  // the record's name unusable: the set is not written either
  fs::create_directories(dir_ / "t.search.json");
  ExpectRefused(RunVwc(search + (dir_ / "t.yaml").string()),
                (dir_ / "t.search.json").string() +
                    ": exists and is not a regular file; refusing to replace it");
  EXPECT_FALSE(fs::exists(dir_ / "t.yaml"));
}

TEST_F(HostileOutput, TunedSetNamesTheHashOfItsSearchRecord) {
  // a kill between the two renames paired a set with another search's record: the set now names
  // its record's hash, and the record is put in place first
  const Result r = RunVwc(
      "tune --scenes empty_room --budget 1 --frames 1 --train-seeds 1 --test-seeds 2 --out " +
      (dir_ / "tuned.yaml").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string record = ReadAll(dir_ / "tuned.search.json");
  const std::string yaml = ReadAll(dir_ / "tuned.yaml");
  EXPECT_NE(yaml.find("# search record: tuned.search.json, FNV-1a 64 " + Fnv1a64(record) + "\n"),
            std::string::npos)
      << yaml;
  for (const fs::directory_entry& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  // a reader of the set takes it with its own record
  const std::string eval = "eval empty_room --frames 1 --methods combined --params " +
                           (dir_ / "tuned.yaml").string() + " --report " + Out().string();
  const Result matching = RunVwc(eval);
  EXPECT_EQ(matching.status, 0) << matching.output;
  fs::remove_all(Out());
  // and detects another search's record beside it (a kill between the two renames)
  const std::string other = record + " ";
  WriteFile(dir_ / "tuned.search.json", other);
  const std::size_t at = yaml.find("# search record: ");
  const auto line = 1 + std::count(yaml.begin(), yaml.begin() + static_cast<long>(at), '\n');
  ExpectRefused(RunVwc(eval), (dir_ / "tuned.yaml").string() + ":" + std::to_string(line) +
                                  ":1: search record: tuned.search.json beside it has FNV-1a 64 " +
                                  Fnv1a64(other) + ", not the " + Fnv1a64(record) +
                                  " this set names: the set and the record are of two searches");
  EXPECT_FALSE(fs::exists(Out()));
}

TEST_F(HostileOutput, AudioChecksEveryTrackBeforeReplacingTheWav) {
  // the WAV was replaced before the vibration track was known writable
  const fs::path wav = WriteFile(dir_ / "a.wav", "old wav\n");
  fs::create_directories(dir_ / "a.vibration.json");
  ExpectRefused(RunVwc("audio empty_room --seconds 0.4 -o " + wav.string()),
                (dir_ / "a.vibration.json").string() +
                    ": exists and is not a regular file; refusing to replace it");
  EXPECT_EQ(ReadAll(wav), "old wav\n");
  EXPECT_FALSE(fs::exists(dir_ / "a.vibration.csv"));
}

TEST_F(HostileOutput, EvalChecksTheBaselinePathBeforeTheRun) {
  // the report was replaced, then the baseline path refused
  const fs::path shard = Shard();
  const std::string before = ReadAll(shard / "report.json");
  fs::create_directories(dir_ / "baseline_folder");
  ExpectRefused(RunVwc("eval empty_room --frames 1 --methods combined --report " + shard.string() +
                       " --write-baseline " + (dir_ / "baseline_folder").string()),
                (dir_ / "baseline_folder").string() +
                    ": exists and is not a regular file; refusing to replace it");
  EXPECT_EQ(ReadAll(shard / "report.json"), before);
  // nor inside the report folder, which the run replaces whole
  ExpectRefused(RunVwc("eval empty_room --frames 1 --methods combined --report " + shard.string() +
                       " --write-baseline " + (shard / "b.json").string()),
                "--write-baseline: " + (shard / "b.json").string() +
                    " is inside the --report folder, which is replaced whole");
  EXPECT_EQ(ReadAll(shard / "report.json"), before);
}

TEST_F(HostileOutput, SoakChecksItsCsvBeforeTheSoak) {
  // the samples' file was opened only after the whole soak
  fs::create_directories(dir_ / "samples");
  ExpectRefused(
      RunVwc("soak --frames 5 --csv " + (dir_ / "samples").string()),
      (dir_ / "samples").string() + ": exists and is not a regular file; refusing to replace it");
  const Result r = RunVwc("soak --frames 5 --csv " + (dir_ / "s.csv").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(ReadAll(dir_ / "s.csv").rfind("frames,simulated_s,wall_s,rss_mb\n", 0), 0u);
}

TEST_F(HostileOutput, StaleTemporariesOfDeadWritersAreRemoved) {
  // a killed write left a.wav.tmp-PID for ever; a live writer's temporary is kept
  const fs::path dead = WriteFile(dir_ / "a.wav.tmp-999999999", "half");  // above pid_max
  const fs::path live =
      WriteFile(dir_ / ("a.wav.tmp-" + std::to_string(::getpid())), "another writer's");
  const Result r = RunVwc("audio empty_room --seconds 0.4 -o " + (dir_ / "a.wav").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "a.wav"));
}

// --- class 5: memory from the data, not from declared sizes
// ---------------------------------------

TEST_F(HostileOutput, DepthPngSizeIsBoundedBeforeItsPixels) {
  // an all-zero 8192 x 8192 PNG of 131 kB took 6.2 GB
  const std::string camera =
      " --depth-scale 1000 --intrinsics 60,60,31.5,23.5 --gravity 0,9.81,0 --out ";
  const fs::path wide =
      WriteFile(dir_ / "wide.png", EncodePngGray16(4097, 1, std::vector<std::uint16_t>(4097, 0)));
  ExpectRefused(
      RunVwc("run --depth " + wide.string() + camera + Out().string()),
      wide.string() +
          ": image sides must be 1 to 4096 pixels, the header says 4097x1");  // kMaxImageSidePx
  const std::size_t pixels = 2049u * 2048u;
  const fs::path big = WriteFile(
      dir_ / "big.png", EncodePngGray16(2049, 2048, std::vector<std::uint16_t>(pixels, 0)));
  ExpectRefused(
      RunVwc("run --depth " + big.string() + camera + Out().string()),
      big.string() +
          ": an image of 2049x2048 pixels; the limit is 4194304 pixels");  // kMaxSensorPixels
  EXPECT_FALSE(fs::exists(Out()));
}

TEST_F(HostileOutput, CloudImageSizeIsBoundedByTheLimitAndThePoints) {
  // --size 16384x16384 took 6.3 GB, then OpenCV's "Insufficient memory"
  PcdTable table(1);
  table.AddFloat("x", {0.1f});
  table.AddFloat("y", {0.2f});
  table.AddFloat("z", {1.0f});
  const fs::path pcd = WriteFile(dir_ / "one.pcd", table.Serialize());
  const std::string run = "run --cloud " + pcd.string() +
                          " --intrinsics 60,60,31.5,23.5 --gravity 0,9.81,0 --out " +
                          Out().string() + " --size ";
  ExpectRefused(RunVwc(run + "16384x16384"),
                "--size: must be between 1 and 4096, got 16384");  // kMaxImageSidePx
  // one point cannot need four million pixels (kMaxPixelsPerPoint, kMinImagePixels)
  ExpectRefused(RunVwc(run + "2000x2000"),
                "--size: an image of 2000x2000 pixels for a cloud of 1 points; the limit is 256 "
                "pixels per point (or 1048576)");
  EXPECT_FALSE(fs::exists(Out()));
  // frames.json's intrinsics: 8192 x 8192 for a 224 x 172 cloud took 3.2 GB
  const fs::path frames = EditedFrames(1, [](nlohmann::json& j) {
    j["sensor"]["intrinsics"]["width_px"] = 8192;
    j["sensor"]["intrinsics"]["height_px"] = 8192;
  });
  const std::string text = ReadAll(frames / "frames.json");
  ExpectRefused(
      RunVwc("run " + frames.string() + " --out " + Out().string()),
      (frames / "frames.json").string() + ":" + PositionOf(text, "\"width_px\":8192", 11) +
          ": sensor.intrinsics.width_px: expected a whole number between 1 and 4096, "
          "got 8192");  // 2048 x 2048 is within the limit, but not for a cloud of one point
  fs::remove_all(frames);
  const fs::path few = EditedFrames(1, [](nlohmann::json& j) {
    j["sensor"]["intrinsics"]["width_px"] = 2048;
    j["sensor"]["intrinsics"]["height_px"] = 2048;
  });
  WriteFile(few / "cloud_0000.pcd", table.Serialize());
  ExpectRefused(RunVwc("run " + few.string() + " --out " + Out().string()),
                (few / "cloud_0000.pcd").string() +
                    ": POINTS: an image of 2048x2048 pixels for a cloud of 1 points; the limit is "
                    "256 pixels per point (or 1048576) (frames.json sensor.intrinsics)");
  EXPECT_FALSE(fs::exists(Out()));
  // a sensor profile: 4096 x 4096 is within the sides, not the pixels in all
  const fs::path profile =
      WriteFile(dir_ / "big.yaml",
                "name: big\nintrinsics:\n  width_px: 4096\n  height_px: 4096\n  cx_px: 100\n"
                "  cy_px: 100\n");
  ExpectRefused(
      RunVwc("run empty_room --frames 1 --sensor " + profile.string() + " --out " + Out().string()),
      profile.string() +
          ":3:3: intrinsics: an image of 4096x4096 pixels; the limit is 4194304 "
          "pixels");  // the intrinsics map starts at line 3, column 3
}

TEST_F(HostileOutput, FramesFolderReadsOnlyTheFramesPlayed) {
  // one cloud listed 12 000 times took 4.3 GB with --frames 1: a frame's files are read only
  // when it is played, so a second frame whose cloud is missing does not matter to --frames 1
  const fs::path frames =
      EditedFrames(2, [](nlohmann::json& j) { j["frames"][1]["cloud"] = "no_such_cloud.pcd"; });
  const Result one = RunVwc("run " + frames.string() + " --frames 1 --out " + Out().string());
  EXPECT_EQ(one.status, 0) << one.output;
  // the whole folder reaches the missing file, and writes nothing
  fs::remove_all(Out());
  const Result all = RunVwc("run " + frames.string() + " --out " + Out().string());
  EXPECT_EQ(all.status, 1) << all.output;
  EXPECT_NE(all.output.find("no_such_cloud.pcd"), std::string::npos) << all.output;
  EXPECT_FALSE(fs::exists(Out()));
}

TEST_F(HostileOutput, ScenesBeyondTheWorldLimitAreRefusedAtRead) {
  // a 100 km floor ended in "out of memory" with no file or field; a box 700 m away took 3 GB
  const fs::path far_floor = WriteFile(dir_ / "far.yaml", SceneText("", 150));
  ExpectRefused(RunVwc("run " + far_floor.string() + " --frames 1 --out " + Out().string()),
                far_floor.string() +
                    ":3:5: objects[0]: the object reaches 150 m from the origin; the world's "
                    "limit is +-100 m in x, y and z");  // "  - floor:" at line 3, column 5
  const fs::path far_walk = WriteFile(
      dir_ / "walk.yaml",
      "duration_s: 1\nobjects: []\ntrajectory: {keyframes: [{t_s: 0, position_m: [0, 700]}]}\n");
  ExpectRefused(RunVwc("run " + far_walk.string() + " --frames 1 --out " + Out().string()),
                far_walk.string() +
                    ":3:13: trajectory: the device reaches 700 m from the origin; the world's "
                    "limit is +-100 m in x, y and z");  // the trajectory's '{' at column 13
  EXPECT_FALSE(fs::exists(Out()));
}

TEST(HazardMapReach, HoldsOnlyTheDevicesReachAndAnswersAsTheWholePlan) {
  // a 60 x 32 m floor ending 2 m ahead of a device near the origin: the whole plan's map and the
  // map of the device's reach give the same truth
  scenes::Scene scene;
  scenes::SceneObject floor;
  floor.id = 1, floor.semantic = scenes::SemanticClass::kFloor;
  floor.mesh = scenes::MakeFloor({{-30, -30, 30, 2}});
  scene.objects.push_back(floor);
  eval::HazardTruthParams reach;
  reach.device_positions_m = {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.5, 0)};
  reach.reach_m = 4.0;
  const eval::HazardMap whole(scene), near(scene, reach);
  constexpr double kFacingPlusY = 270;  // beta = atan2(-y, x) (core/frames.h)
  for (const Eigen::Vector2d& at : {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.5, 0.3)}) {
    const eval::TrueHazard a = whole.Ahead(at, kFacingPlusY), b = near.Ahead(at, kFacingPlusY);
    EXPECT_TRUE(a.Present());  // the floor's end at y = 2 m, within the 3 m range
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.distance_m, b.distance_m);
    EXPECT_EQ(a.bearing_deg, b.bearing_deg);
  }
  // the cells held: about (0.5 + 2 x 4 m) x (4 + 2 m) in 2 cm cells with a few cells of margin,
  // not the 60 x 32 m floor plan's 4.8 million
  EXPECT_LT(near.CellCount(), 440u * 310u);
  EXPECT_GT(whole.CellCount(), 3000u * 1600u);
}

TEST_F(HostileOutput, PreviewLengthIsBoundedByTheSecondsAndTheLimit) {
  // frames at 0, 1 and 3000 s made a 576 MB WAV, and --seconds 1 did not shorten it
  const fs::path gap = EditedFrames(3, [](nlohmann::json& j) {
    j["frames"][1]["timestamp"] = 1.0;
    j["frames"][2]["timestamp"] = 3000.0;
  });
  ExpectRefused(RunVwc("audio " + gap.string() + " -o " + (dir_ / "a.wav").string()),
                (gap / "frames.json").string() + ":" +
                    PositionOf(ReadAll(gap / "frames.json"), "3000.0") +
                    ": frames[2].timestamp: 2999 s after the frame before; the limit is 60 s");
  EXPECT_FALSE(fs::exists(dir_ / "a.wav"));
  fs::remove_all(gap);
  // --seconds cuts the frames after it: frames at 0 and 1 s, the preview one frame long
  const fs::path two =
      EditedFrames(2, [](nlohmann::json& j) { j["frames"][1]["timestamp"] = 1.0; });
  const Result r =
      RunVwc("audio " + two.string() + " --seconds 1 --json -o " + (dir_ / "a.wav").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json summary = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  EXPECT_DOUBLE_EQ(summary["duration_s"].get<double>(), 0.2);  // one 5 FPS warning cycle
  fs::remove_all(two);
  // a folder of 63 frames 59 s apart spans more than the hour a preview may have
  const fs::path hour = EditedFrames(1, [](nlohmann::json& j) {
    for (int i = 1; i < 63; ++i) {
      nlohmann::json f = j["frames"][0];
      f["timestamp"] = 59.0 * i;
      j["frames"].push_back(f);
    }
  });
  ExpectRefused(RunVwc("audio " + hour.string() + " -o " + (dir_ / "b.wav").string()),
                "empty_room: frame 62 comes 3658 s after the first; a preview is at most 3600 s "
                "long (give --seconds)");  // 62 x 59 s; input::kMaxPreviewSeconds
  EXPECT_FALSE(fs::exists(dir_ / "b.wav"));
}

}  // namespace
}  // namespace vwc::sim
