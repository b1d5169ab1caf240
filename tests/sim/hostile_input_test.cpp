// Issue 13 end to end: `vwc` on the hostile-input campaign's classes of bad input, each built
// here. Every case must exit 1 with one line on stderr naming the file or option and the field,
// and leave no output behind.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "sim/io/pcd_reader.h"
#include "sim/io/pcd_writer.h"
#include "tests/input_error_message.h"
#include "tests/sim/hostile_input.h"
#include "tests/sim/vwc_process.h"

namespace vwc::sim {
namespace {

namespace fs = std::filesystem;

const std::string kCamera = "--intrinsics 60,60,31.5,23.5 --gravity 0,9.81,0";

std::string PcdHeader(const std::string& fields, const std::string& size, const std::string& type,
                      const std::string& count, const std::string& width, const std::string& points,
                      const std::string& data) {
  return "VERSION 0.7\nFIELDS " + fields + "\nSIZE " + size + "\nTYPE " + type + "\nCOUNT " +
         count + "\nWIDTH " + width + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + points +
         "\nDATA " + data + "\n";
}

class HostileInput : public TempDirTest {
 protected:
  Result RunCloud(const fs::path& pcd, const std::string& extra = "") {
    return RunVwc("run --cloud " + pcd.string() + " " + kCamera + " " + extra + " --out " +
                  Out().string());
  }
  fs::path Out() const { return dir_ / "out"; }
};

TEST_F(HostileInput, PcdSizesThatWrapAroundAreRefused) {
  // COUNT x SIZE x POINTS wrapped the header's pre-check and crashed PCL
  const fs::path pcd = WriteFile(
      dir_ / "wrap.pcd",
      PcdHeader("x y z", "4 4 4", "F F F", "1 1 4611686018427387904", "1", "1", "binary"));
  ExpectRefused(RunCloud(pcd),
                // line 5 "COUNT 1 1 4611...": the third value starts at column 11
                pcd.string() + ":5:11: COUNT: must be between 1 and 1024, got 4611686018427387904",
                Out());
  const fs::path big = WriteFile(
      dir_ / "big.pcd", PcdHeader("x y z", "4 4 4", "F F F", "1 1 1", "18446744073709551615",
                                  "18446744073709551615", "binary"));
  ExpectRefused(
      RunCloud(big),
      // line 6 "WIDTH 1844...": the value at column 7
      big.string() + ":6:7: WIDTH: must be between 0 and 20000000, got 18446744073709551615",
      Out());
}

TEST_F(HostileInput, PcdTypesMustBeKnown) {
  // an unknown TYPE was read as 0
  const fs::path pcd =
      WriteFile(dir_ / "type.pcd",
                PcdHeader("x y z", "4 4 4", "F F Q", "1 1 1", "1", "1", "ascii") + "0 0 1\n");
  // line 4 "TYPE F F Q": z's TYPE at column 10
  ExpectRefused(RunCloud(pcd),
                pcd.string() +
                    ":4:10: TYPE: field z: TYPE 'Q' of SIZE 4 (expected I or U of 1, 2 "
                    "or 4 bytes, F of 4 or 8)",
                Out());
  const fs::path size =
      WriteFile(dir_ / "size.pcd",
                PcdHeader("x y z", "4 4 3", "F F F", "1 1 1", "1", "1", "ascii") + "0 0 1\n");
  // line 4 "TYPE F F F": z's TYPE at column 10
  ExpectRefused(RunCloud(size),
                size.string() +
                    ":4:10: TYPE: field z: TYPE 'F' of SIZE 3 (expected I or U of 1, 2 "
                    "or 4 bytes, F of 4 or 8)",
                Out());
}

TEST_F(HostileInput, CompressedPcdSizesAreChecked) {
  // an uncompressed size of 0 crashed PCL; one of 4 GB took 23 s and 8.5 GB
  const std::string header =
      PcdHeader("x y z", "4 4 4", "F F F", "1 1 1", "2", "2", "binary_compressed");
  auto sizes = [](std::uint32_t packed, std::uint32_t unpacked) {
    std::string b(8, '\0');
    std::memcpy(b.data(), &packed, 4);
    std::memcpy(b.data() + 4, &unpacked, 4);
    return b + std::string(16, '\0');
  };
  const fs::path zero = WriteFile(dir_ / "zero.pcd", header + sizes(16, 0));
  ExpectRefused(RunCloud(zero),
                zero.string() +
                    ":10:1: DATA: compressed body unpacks to 0 bytes, the 2 points "
                    "take 24",
                Out());
  const fs::path huge = WriteFile(dir_ / "huge.pcd", header + sizes(16, 4000000000u));
  ExpectRefused(RunCloud(huge),
                huge.string() +
                    ":10:1: DATA: compressed body unpacks to 4000000000 bytes, the 2 "
                    "points take 24",
                Out());
}

TEST_F(HostileInput, CommandLineNumbersAreChecked) {
  PcdTable t(1);
  for (const char* f : {"x", "y", "z"}) t.AddFloat(f, {1.0f});
  const fs::path pcd = WriteFile(dir_ / "one.pcd", t.Serialize());
  // "--size 224x" crashed; inf focal lengths, NaN distortion and cx outside the image passed
  ExpectRefused(RunCloud(pcd, "--size 224x"), "--size: expected WxH, e.g. 224x172, got '224x'",
                Out());
  ExpectRefused(RunVwc("run --cloud " + pcd.string() +
                       " --intrinsics inf,60,31,23 --gravity "
                       "0,1,0 --out " +
                       Out().string()),
                "--intrinsics: 'inf' is not a number", Out());
  ExpectRefused(RunVwc("run --cloud " + pcd.string() +
                       " --intrinsics 60,60,31,23,nan,0,0,0,0 "
                       "--gravity 0,1,0 --out " +
                       Out().string()),
                "--intrinsics: 'nan' is not a number", Out());
  ExpectRefused(RunVwc("run --cloud " + pcd.string() +
                       " --intrinsics 60,60,300,23 --gravity "
                       "0,1,0 --size 224x172 --out " +
                       Out().string()),
                "--intrinsics: the principal point must lie inside the image (image 224x172)",
                Out());
  // a gravity whose length overflows
  ExpectRefused(RunVwc("run --cloud " + pcd.string() +
                       " --intrinsics 60,60,31,23 --gravity "
                       "1e200,1e200,0 --out " +
                       Out().string()),
                "--gravity: must be a non-zero vector of finite length", Out());
  // --seed -1 became 2^64 - 1; --seconds nan and 429496730 gave 0.2 s of audio
  ExpectRefused(RunVwc("run empty_room --seed -1 --out " + Out().string()),
                "--seed: '-1' is not a whole number >= 0 (see --help)", Out());
  ExpectRefused(RunVwc("audio empty_room --seconds nan -o " + (dir_ / "a.wav").string()),
                "--seconds: 'nan' is not a number (see --help)");
  ExpectRefused(RunVwc("audio empty_room --seconds 429496730 -o " + (dir_ / "a.wav").string()),
                "--seconds: 429496730 is out of range (at most 86400 in magnitude) (see --help)");
}

TEST_F(HostileInput, DeepJsonBaselinesFailBeforeTheRun) {
  // a 100 000-deep array overflowed the stack, after the whole evaluation
  const fs::path deep = WriteFile(dir_ / "deep.json", std::string(100000, '['));
  ExpectRefused(RunVwc("eval empty_room --frames 1 --baseline " + deep.string() + " --report " +
                       Out().string()),
                deep.string() + ": nested deeper than 64 levels; not a file vwc wrote", Out());
  // a wrong type is named by its field, not by nlohmann's type_error.302
  const fs::path typed = WriteFile(dir_ / "typed.json", R"({"frames_limit": "8", "seed": 1})");
  ExpectRefused(RunVwc("eval empty_room --frames 1 --baseline " + typed.string() + " --report " +
                       Out().string()),
                // line 1, the "8" at column 18
                typed.string() +
                    ":1:18: frames_limit: expected a whole number between 0 and 1000000000, got "
                    "a text",
                Out());
}

TEST_F(HostileInput, ABaselineOfAnotherSweepFailsBeforeTheRun) {
  // eval/baseline_ci.json is of --frames 8: a --frames 1 run learnt so only at its end
  const std::string baseline = std::string(VWC_SOURCE_DIR) + "/eval/baseline_ci.json";
  ExpectRefused(
      RunVwc("eval empty_room --frames 1 --baseline " + baseline + " --report " + Out().string()),
      "baseline: written for --frames 8 --seed 1 --seeds 1, this run is --frames 1 "
      "--seed 1 --seeds 1",
      Out());
}

TEST_F(HostileInput, ScenesFromDevicesAreRefused) {
  // /dev/zero as a scene ran up to the memory limit
  ExpectRefused(RunVwc("run /dev/zero --out " + Out().string()),
                "/dev/zero:1:1: file: not a regular file", Out());
}

TEST_F(HostileInput, OutputNeverReplacesSomethingElse) {
  // --out onto a file deleted it and put a folder in its place, with exit 0
  const fs::path victim = WriteFile(dir_ / "victim.txt", "precious\n");
  ExpectRefused(RunVwc("run empty_room --frames 1 --out " + victim.string()),
                victim.string() + ": exists and is not a folder; refusing to replace it");
  EXPECT_EQ(ReadAll(victim), "precious\n");
  // a folder of someone else's is kept too
  fs::create_directories(dir_ / "theirs");
  WriteFile(dir_ / "theirs" / "notes.txt", "mine\n");
  ExpectRefused(RunVwc("run empty_room --frames 1 --out " + (dir_ / "theirs").string()),
                (dir_ / "theirs").string() +
                    ": a folder vwc did not write (no .vwc-output); refusing to replace it");
  EXPECT_EQ(ReadAll(dir_ / "theirs" / "notes.txt"), "mine\n");
  // vwc's own output is replaced, and a dead process's staging folder is cleaned up
  fs::create_directories(dir_ / "out.partial-999999999");
  WriteFile(dir_ / "out.partial-999999999" / ".vwc-output", "");
  ASSERT_EQ(RunVwc("run empty_room --frames 1 --out " + Out().string()).status, 0);
  const Result again = RunVwc("run empty_room --frames 1 --out " + Out().string());
  EXPECT_EQ(again.status, 0) << again.output;
  EXPECT_TRUE(fs::exists(Out() / "run.json"));
  EXPECT_FALSE(fs::exists(dir_ / "out.partial-999999999"));
}

TEST_F(HostileInput, CalibrateWritesOnlyIntoAProfile) {
  // --profile-file /dev/full grew without end; a binary file was rewritten as a profile
  const Result r = RunVwc("calibrate --frames 1 --profile-file /dev/full");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("/dev/full: no such sensor profile"), std::string::npos) << r.output;
  const fs::path binary = WriteFile(dir_ / "x.bin", std::string("\x7f"
                                                                "ELF\x02\x01",
                                                                6));
  const Result b = RunVwc("calibrate --frames 1 --profile-file " + binary.string());
  EXPECT_EQ(b.status, 1);
  EXPECT_EQ(ReadAll(binary), std::string("\x7f"
                                         "ELF\x02\x01",
                                         6));  // untouched
  EXPECT_EQ(b.output.find('\x7f'), std::string::npos) << "raw bytes echoed";
}

TEST_F(HostileInput, FramesFoldersAreChecked) {
  // negative timestamps: a bad_alloc on the audio thread that nothing caught
  const fs::path frames =
      EditedFrames(dir_, [](nlohmann::json& j) { j["frames"][0]["timestamp"] = -1.0; });
  // frames.json is one line here: the position of the -1.0
  ExpectRefused(RunVwc("audio " + frames.string() + " -o " + (dir_ / "a.wav").string()),
                (frames / "frames.json").string() + ":" +
                    PositionOf(ReadAll(frames / "frames.json"), "-1.0") +
                    ": frames[0].timestamp: must be >= 0");
  EXPECT_FALSE(fs::exists(dir_ / "a.wav"));
  // a gravity of [0, 0, 0] (rejected as --gravity) and one whose length overflows
  for (const nlohmann::json& g : {nlohmann::json{0, 0, 0}, nlohmann::json{1e200, 1e200, 0}}) {
    std::ofstream edit;
    nlohmann::json j = nlohmann::json::parse(ReadAll(frames / "frames.json"));
    j["frames"][0]["timestamp"] = 0;
    j["frames"][1]["gravity"] = g;
    const std::string text = j.dump();
    std::ofstream(frames / "frames.json") << text;
    // the position of the list after "gravity": (10 bytes)
    ExpectRefused(RunVwc("run " + frames.string() + " --out " + Out().string()),
                  (frames / "frames.json").string() + ":" +
                      PositionOf(text, "\"gravity\":" + g.dump(), 10) +
                      ": frames[1].gravity: must be a non-zero vector of finite length",
                  Out());
  }
}

TEST_F(HostileInput, ReportMergeNamesABrokenFieldAtItsPosition) {
  // a hand-broken report.json: nlohmann's type_error became "not a report written by vwc eval"
  // with no field
  const fs::path shard = dir_ / "shard";
  ASSERT_EQ(
      RunVwc("eval empty_room --frames 1 --methods combined --report " + shard.string()).status, 0);
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(ReadAll(shard / "report.json"));
  j["scenes"][0]["methods"]["combined"]["counts"]["floor_tp"] = "many";
  const std::string text = j.dump(2);
  WriteFile(shard / "report.json", text);
  ExpectRefused(
      RunVwc("report merge " + (shard / "report.json").string() + " --report " + Out().string()),
      (shard / "report.json").string() + ":" + PositionOf(text, "\"many\"") +
          ": scenes[0].methods.combined.counts.floor_tp: expected a whole number between 0 and "
          "9007199254740992, got a text",  // 2^53, input::kMaxJsonCount
      Out());
  // a missing field at its object's brace: the counts' '{' (the scene's, 10 spaces in; the
  // summary's are 6 in)
  j["scenes"][0]["methods"]["combined"]["counts"].erase("floor_tp");
  const std::string missing = j.dump(2);
  WriteFile(shard / "report.json", missing);
  ExpectRefused(
      RunVwc("report merge " + (shard / "report.json").string() + " --report " + Out().string()),
      (shard / "report.json").string() + ":" +
          PositionOf(missing, "\n          \"counts\": {", 21) +
          ": scenes[0].methods.combined.counts.floor_tp: missing",
      Out());
}

TEST_F(HostileInput, CorruptFramesPcdIsAnErrorForRunAndAudio) {
  // a binary_compressed cloud with an unpacked size of 0 inside a render folder crashed both
  const fs::path frames = EditedFrames(dir_, [](nlohmann::json&) {});
  std::string bad =
      PcdHeader("x y z confidence", "4 4 4 4", "F F F F", "1 1 1 1", "1", "1", "binary_compressed");
  bad += std::string("\x10\0\0\0\0\0\0\0", 8) + std::string(16, '\0');
  WriteFile(frames / "cloud_0001.pcd", bad);
  const std::string expected = (frames / "cloud_0001.pcd").string() +
                               ":10:1: DATA: compressed body unpacks to 0 bytes, the 1 points "
                               "take 16";
  ExpectRefused(RunVwc("run " + frames.string() + " --out " + Out().string()), expected, Out());
  ExpectRefused(RunVwc("audio " + frames.string() + " -o " + (dir_ / "a.wav").string()), expected);
}

TEST_F(HostileInput, BadMeshesInAScene) {
  // a PLY without x/y/z crashed VTK; now a message at the scene's mesh field
  WriteFile(dir_ / "m.ply",
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float u\nelement "
            "face 0\nproperty list uchar int vertex_indices\nend_header\n0\n");
  WriteFile(dir_ / "s.yaml",
            "duration_s: 1\nobjects:\n  - mesh: {file: m.ply}\ntrajectory: "
            "{keyframes: [{t_s: 0}]}\n");
  ExpectRefused(RunVwc("run " + (dir_ / "s.yaml").string() + " --out " + Out().string()),
                (dir_ / "s.yaml").string() +
                    ":3:18: objects[0].mesh.file: " + (dir_ / "m.ply").string() +
                    ": element vertex: needs scalar properties x, y and z",
                Out());
}

TEST_F(HostileInput, ABadSensorProfileNamesTheSceneLine) {
  // the profile's error named no line of the scene that asked for it
  WriteFile(dir_ / "s.yaml",
            "duration_s: 1\nsensor: nothere.yaml\nobjects: []\ntrajectory: "
            "{keyframes: [{t_s: 0}]}\n");
  const Result r = RunVwc("run " + (dir_ / "s.yaml").string() + " --out " + Out().string());
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.output.rfind("vwc: " + (dir_ / "s.yaml").string() + ":2:9: sensor: " +
                               (dir_ / "nothere.yaml").string() + ": no such sensor profile",
                           0),
            0u)
      << r.output;
  EXPECT_FALSE(fs::exists(Out()));
}

TEST_F(HostileInput, ConcurrentWritersLeaveOneWholeOutput) {
  // concurrent writers to one --out failed spuriously or left *.old-PID behind
  const std::string run = std::string(VWC_BINARY) + " run empty_room --frames 1 --out " +
                          Out().string() + " >/dev/null 2>&1";
  // three at once, each one's exit status checked
  const std::string three = "s=0; " + run + " & a=$!; " + run + " & b=$!; " + run +
                            " & c=$!; wait $a || s=1; wait $b || s=1; wait $c || s=1; exit $s";
  for (int round = 0; round < 2; ++round) EXPECT_EQ(std::system(three.c_str()), 0);
  EXPECT_TRUE(fs::exists(Out() / "run.json"));
  EXPECT_TRUE(fs::exists(Out() / ".vwc-output"));
  for (const fs::directory_entry& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename(), "out") << "left behind: " << e.path();
}

}  // namespace
}  // namespace vwc::sim
