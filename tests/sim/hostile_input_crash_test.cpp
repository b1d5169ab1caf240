// Issue 24 end to end: the second hostile-input campaign's crashes (class 1) and silently wrong
// results (class 2), each input built here. Every bad input must exit 1 with one line on stderr
// naming the file or option and the field, and leave no output behind; a good one must give the
// result its data says.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/report.h"
#include "tests/eval/report_fixture.h"
#include "tests/input_error_message.h"
#include "tests/sim/depth_png_files.h"
#include "tests/sim/hostile_input.h"
#include "tests/sim/vwc_process.h"

namespace vwc::sim {
namespace {

namespace fs = std::filesystem;

const std::string kCamera = " --intrinsics 60,60,31.5,23.5 --gravity 0,9.81,0";

// A 64 x 48 depth image of a floor plane for `vwc run --depth` with kCamera (pinhole 60, 60,
// 31.5, 23.5; gravity along +y): the camera 1.2 m above it, so row v below the centre sees the
// floor at depth 1.2 * fy / (v - cy); the rows above the horizon see nothing (0).
std::vector<std::uint16_t> FloorDepthMm() {
  std::vector<std::uint16_t> mm(64 * 48, 0);
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u)
      if (v > 24) mm[v * 64 + u] = static_cast<std::uint16_t>(1200.0 * 60.0 / (v - 23.5));
  return mm;
}

// --- fixtures -------------------------------------------------------------------------------

class HostileCrash : public TempDirTest {
 protected:
  fs::path Out() const { return dir_ / "out"; }
};

// Two shards of one sweep (seeds 1 and 2 of one scene, the combined method), as `vwc eval
// --shard i/2` writes them; `edit` changes both.
std::array<fs::path, 2> Shards(const fs::path& dir,
                               const std::function<void(eval::Report&)>& edit = {}) {
  using namespace eval::testing;
  const std::vector<core::Method> methods = {core::MethodNamed("combined")};
  std::array<fs::path, 2> files;
  for (std::uint64_t seed : {1, 2}) {
    eval::Report r =
        ReportOf({SceneOf("carpet_far", seed, {CountsOf(90, 5, 5, 50)}, methods)}, methods);
    r.seed = 1, r.seeds = 2;
    r.run.shard = std::to_string(seed - 1) + "/2";
    if (edit) edit(r);
    files[seed - 1] = dir / ("shard" + std::to_string(seed) + ".json");
    WriteFile(files[seed - 1], eval::ToJson(r).dump(1));
  }
  return files;
}

// --- class 1: crashes ----------------------------------------------------------------------

TEST_F(HostileCrash, ReportCompareTakesSortedKeysForTheSameReport) {
  // a report re-saved by a tool that sorts keys: the diff was empty, patch[0] a SIGSEGV
  const eval::Report report = eval::testing::ReportOf(
      {eval::testing::SceneOf("carpet_far", 1, {eval::testing::CountsOf(90, 5, 5, 50)},
                              {core::MethodNamed("combined")})},
      {core::MethodNamed("combined")});
  const nlohmann::ordered_json ordered = eval::ToJson(report);
  const fs::path a = WriteFile(dir_ / "a.json", ordered.dump(1));
  const fs::path b = WriteFile(dir_ / "b.json", nlohmann::json(ordered).dump(1));  // keys sorted
  ASSERT_NE(ReadAll(a), ReadAll(b));  // the files do differ, in their key order only
  const Result same = RunVwc("report compare " + a.string() + " " + b.string());
  EXPECT_EQ(same.status, 0) << same.output;
  EXPECT_EQ(same.output, "vwc report compare: " + a.string() + " and " + b.string() +
                             " are identical apart from the recorded times\n");
  // one value changed in the sorted copy: a difference, named, not a crash
  nlohmann::json changed(ordered);
  changed["scenes"][0]["methods"]["combined"]["counts"]["floor_tp"] = 91;
  const fs::path c = WriteFile(dir_ / "c.json", changed.dump());
  const Result other = RunVwc("report compare " + a.string() + " " + c.string());
  EXPECT_EQ(other.status, 1) << other.output;
  // the counts change and so do the figures made of them (floor_iou, floor_f1, ...)
  EXPECT_NE(other.output.find(" differ ("), std::string::npos) << other.output;
  EXPECT_NE(other.output.find("first at /scenes/0/methods/combined/"), std::string::npos)
      << other.output;
}

TEST_F(HostileCrash, FramesFolderHasATruthForEveryFrameOrNone) {
  // frame 0 without a truth: truths were paired by position, frame 1's with frame 0
  const fs::path frames =
      EditedFrames(dir_, [](nlohmann::json& j) { j["frames"][0].erase("truth"); });
  const std::string text = ReadAll(frames / "frames.json");
  // the field is frame 1's truth, which frame 0 lacks (dumped one line, sorted keys)
  const std::string at = (frames / "frames.json").string() + ":" +
                         PositionOf(text, "\"truth_0001.pcd\"") + ": frames[1].truth: ";
  ExpectRefused(RunVwc("run " + frames.string() + " --vtk --out " + Out().string()),
                at + "frame 0 has no truth, frame 1 has (a truth for every frame or for none)",
                Out());
  // frame 1 without one: reported at frame 1's object, which lacks it
  const fs::path second = dir_ / "second";
  fs::create_directories(second);
  const fs::path frames2 =
      EditedFrames(second, [](nlohmann::json& j) { j["frames"][1].erase("truth"); });
  const std::string text2 = ReadAll(frames2 / "frames.json");
  // frame 1's object starts at the second "{" after "frames":[
  const std::size_t frame1 = text2.find("{", text2.find("},{", text2.find("\"frames\":[")));
  ASSERT_NE(frame1, std::string::npos);
  const std::string object1 = text2.substr(frame1, text2.find('}', frame1) - frame1);
  ExpectRefused(RunVwc("run " + frames2.string() + " --vtk --out " + Out().string()),
                (frames2 / "frames.json").string() + ":" + PositionOf(text2, object1) +
                    ": frames[1].truth: missing, frame 0 has one (a truth for every frame or "
                    "for none)",
                Out());
  // no truth at all (null as well as absent) is a folder of real frames: it runs
  const fs::path none = dir_ / "none";
  fs::create_directories(none);
  const fs::path frames3 = EditedFrames(none, [](nlohmann::json& j) {
    j["frames"][0].erase("truth");
    j["frames"][1]["truth"] = nullptr;
  });
  const Result r = RunVwc("run " + frames3.string() + " --vtk --out " + Out().string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(Out() / "walk.pvd")) << r.output;
}

TEST_F(HostileCrash, DepthPngLargerThanTheSensorLimitIsRefusedFromItsHeader) {
  // a constant 8192 x 8192 PNG ended in std::bad_alloc (SIGABRT); this one only declares the
  // size (its data is of one pixel), so the refusal must come from the header, before decoding
  const fs::path big = WriteFile(dir_ / "big.png", PngDeclaring(8192, 8192));
  ExpectRefused(RunVwc("run --depth " + big.string() + " --depth-scale 1000" + kCamera + " --out " +
                       Out().string()),
                // input::kMaxImageSidePx, the sensor profile's width_px limit too
                big.string() + ": image sides must be 1 to 4096 pixels, the header says 8192x8192",
                Out());
  // one pixel past the limit, in one side only
  const fs::path wide = WriteFile(dir_ / "wide.png", PngDeclaring(4097, 1));
  ExpectRefused(RunVwc("run --depth " + wide.string() + " --depth-scale 1000" + kCamera +
                       " --out " + Out().string()),
                wide.string() + ": image sides must be 1 to 4096 pixels, the header says 4097x1",
                Out());
  // the sensor profile's limit is the same number
  const fs::path profile = WriteFile(dir_ / "wide.yaml", "intrinsics:\n  width_px: 4097\n");
  const Result r = RunVwc("render empty_room --frames 1 --sensor " + profile.string() + " --out " +
                          Out().string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("width_px"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("4096"), std::string::npos) << r.output;  // kMaxImageSidePx
  EXPECT_FALSE(fs::exists(Out()));
}

// --- class 2: silently wrong results -------------------------------------------------------

// `vwc run --depth` of a PNG: its frame's result (labels counted, the floor plane found, the
// warnings), from frame_0000.json.
nlohmann::json RunDepth(const fs::path& png, const fs::path& out) {
  const Result r = RunVwc("run --depth " + png.string() + " --depth-scale 1000" + kCamera +
                          " --out " + out.string());
  EXPECT_EQ(r.status, 0) << r.output;
  nlohmann::json frame = nlohmann::json::parse(ReadAll(out / "frame_0000.json"));
  frame.erase("times_ms");  // measured, not computed: differs from run to run
  return frame;
}

TEST_F(HostileCrash, DepthPngColourChunksChangeNoDepth) {
  // gAMA (ImageMagick adds it on re-saving), sRGB, tRNS and a zero alpha turned every depth into
  // another one or into "no return", exit 0; the plain PNG is the reference
  const std::vector<std::uint16_t> mm = FloorDepthMm();
  const auto none = [](png_structp, png_infop) {};
  const fs::path plain = WriteFile(dir_ / "plain.png", Gray16PngWith(64, 48, mm, nullptr, none));
  const nlohmann::json reference = RunDepth(plain, dir_ / "plain");
  // the reference finds the floor the image holds: rows 25 to 47 (23 x 64 pixels), 1.2 m below
  EXPECT_EQ(reference["plane"]["verdict"], "accepted");
  EXPECT_EQ(reference["floor_points"], 23 * 64);
  EXPECT_NEAR(reference["plane"]["height_m"].get<double>(), 1.2, 0.01);  // FloorDepthMm's 1.2 m
  const std::vector<std::uint16_t> alpha(mm.size(), 0);                  // fully transparent
  const std::vector<std::pair<std::string, std::string>> variants = {
      {"gama", Gray16PngWith(64, 48, mm, nullptr,
                             [](png_structp p, png_infop i) { png_set_gAMA(p, i, 1 / 2.2); })},
      {"srgb", Gray16PngWith(64, 48, mm, nullptr,
                             [](png_structp p, png_infop i) {
                               png_set_sRGB(p, i, PNG_sRGB_INTENT_PERCEPTUAL);
                             })},
      {"trns", Gray16PngWith(64, 48, mm, nullptr,
                             [&mm](png_structp p, png_infop i) {
                               // the depth of the bottom row's pixels as the transparent grey
                               png_color_16 grey{};
                               grey.gray = mm.back();
                               png_set_tRNS(p, i, nullptr, 0, &grey);
                             })},
      {"alpha", Gray16PngWith(64, 48, mm, &alpha, none)},
  };
  for (const auto& [name, bytes] : variants) {
    const fs::path png = WriteFile(dir_ / (name + ".png"), bytes);
    EXPECT_EQ(RunDepth(png, dir_ / name), reference) << name;
  }
}

TEST_F(HostileCrash, DepthAndCloudTogetherAreRefused) {
  // --depth with --cloud ran the cloud and ignored the PNG
  const fs::path png = WriteFile(dir_ / "d.png", Gray16PngWith(64, 48, FloorDepthMm(), nullptr,
                                                               [](png_structp, png_infop) {}));
  ExpectRefused(RunVwc("run --cloud " + (dir_ / "c.pcd").string() + " --depth " + png.string() +
                       " --depth-scale 1000" + kCamera + " --out " + Out().string()),
                "--depth: not together with --cloud (one input per run)", Out());
  // a scene beside --depth was ignored the same way
  ExpectRefused(RunVwc("run empty_room --depth " + png.string() + " --depth-scale 1000" + kCamera +
                       " --out " + Out().string()),
                "--depth: not together with a scene or frames folder ('empty_room'; one input "
                "per run)",
                Out());
  // the options of a camera input, given where they would be ignored
  ExpectRefused(RunVwc("run empty_room" + kCamera + " --out " + Out().string()),
                "--intrinsics: only with --cloud or --depth (a scene has its sensor)", Out());
  ExpectRefused(RunVwc("run empty_room --depth-scale 5000 --out " + Out().string()),
                "--depth-scale: only with --depth", Out());
  ExpectRefused(RunVwc("run --depth " + png.string() + " --depth-scale 1000 --size 64x48" +
                       kCamera + " --out " + Out().string()),
                "--size: only with --cloud (a depth PNG and a scene bring their own size)", Out());
}

TEST_F(HostileCrash, NulInAFileNameOfFramesJsonIsRefused) {
  // "cloud_0000.pcd\u0000x" was cut at the NUL and read cloud_0000.pcd
  const fs::path frames = EditedFrames(dir_, [](nlohmann::json& j) {
    j["frames"][0]["cloud"] = std::string("cloud_0000.pcd\0x", 16);
  });
  const std::string text = ReadAll(frames / "frames.json");
  ExpectRefused(RunVwc("run " + frames.string() + " --out " + Out().string()),
                (frames / "frames.json").string() + ":" +
                    PositionOf(text, "\"cloud_0000.pcd\\u0000x\"") +
                    ": frames[0].cloud: a text with a NUL byte (\\u0000)",
                Out());
}

TEST_F(HostileCrash, NulInAYamlTextIsRefused) {
  // the same for the YAML inputs: a scene's mesh file "box.obj\0x" would be opened as box.obj
  const std::string text =
      "name: nul\nduration_s: 1\nobjects:\n  - floor: {rects_m: [[-1, -1, 1, 1]]}\n"
      "  - mesh: {file: \"box.obj\\0x\"}\ntrajectory:\n  keyframes:\n"
      "    - {t_s: 0, position_m: [0, 0], height_m: 1.1, yaw_deg: 0, tilt_deg: 38}\n";
  const fs::path scene = WriteFile(dir_ / "nul.yaml", text);
  ExpectRefused(RunVwc("render " + scene.string() + " --frames 1 --out " + Out().string()),
                // the mesh's file value, at its opening quote
                scene.string() + ":" + PositionOf(text, "\"box.obj") +
                    ": objects[1].mesh.file: a text with a NUL byte (\\0)",
                Out());
}

TEST_F(HostileCrash, SeedAndTrialRangesNeverWrap) {
  // each wrapped to 2^64 - 1, or to trials 0-1, and ran
  const std::string rule = "expected a-b, whole numbers with 0 <= a <= b < a + 1000, got ";
  ExpectRefused(RunVwc("tune --train-seeds -1 --out " + (dir_ / "t.yaml").string()),
                "--train-seeds: " + rule + "'-1' (see --help)", dir_ / "t.yaml");
  ExpectRefused(RunVwc("tune --test-seeds -3--2 --out " + (dir_ / "t.yaml").string()),
                "--test-seeds: " + rule + "'-3--2' (see --help)", dir_ / "t.yaml");
  ExpectRefused(RunVwc("tune --trials 4294967296-4294967297 --out " + Out().string()),
                // the budget's last trial: the default budget 24 - 1
                "--trials: 4294967296-4294967297 goes past the budget's last trial 23", Out());
  // 2^64 - 1 and one more: past the last seed
  ExpectRefused(RunVwc("eval empty_room --frames 1 --seed 18446744073709551615 --seeds 2 "
                       "--report " +
                       Out().string()),
                "--seeds: seed 18446744073709551615 and 2 seeds go past the last seed, "
                "18446744073709551615",
                Out());
  // a report of such a sweep, as report merge reads it: refused at its "seeds"
  const auto shards = Shards(dir_, [](eval::Report& r) { r.seed = UINT64_MAX; });
  const std::string report = ReadAll(shards[0]);
  ExpectRefused(RunVwc("report merge " + shards[0].string() + " " + shards[1].string() +
                       " --report " + Out().string()),
                shards[0].string() + ":" + PositionOf(report, "\"seeds\": 2", 9) +
                    ": seeds: seed 18446744073709551615 and 2 seeds go past the last seed, "
                    "18446744073709551615",
                Out());
  // a part file's range, refused where it stands in the file
  const fs::path part = dir_ / "part";
  fs::create_directories(part);
  const std::string text =
      R"({"search": {"scenes": [], "train_seeds": "1-3", "test_seeds": "-1"}, "trials": []})";
  WriteFile(part / "trials.json", text);
  ExpectRefused(RunVwc("tune merge " + part.string() + " --out " + (dir_ / "m.yaml").string()),
                (part / "trials.json").string() + ":" + PositionOf(text, "\"-1\"") +
                    ": search.test_seeds: " + rule + "'-1'",
                dir_ / "m.yaml");
}

TEST_F(HostileCrash, ReportCompareRefusesWhatIsNotAReport) {
  // `[]` and `[]`, or any two JSON objects, were "identical reports"
  const fs::path list = WriteFile(dir_ / "list.json", "[]");
  const fs::path object = WriteFile(dir_ / "object.json", R"({"a": 1})");
  const Result lists = RunVwc("report compare " + list.string() + " " + list.string());
  EXPECT_EQ(lists.status, 1) << lists.output;
  // the document itself, at its first byte: a report is an object
  EXPECT_EQ(lists.output, "vwc: " + list.string() +
                              ":1:1: document: expected an object with \"protocol\", got a list\n");
  const Result objects = RunVwc("report compare " + object.string() + " " + object.string());
  EXPECT_EQ(objects.status, 1) << objects.output;
  // the first field a report has, missing at the object's brace (1:1)
  EXPECT_EQ(objects.output, "vwc: " + object.string() + ":1:1: protocol: missing\n");
}

TEST_F(HostileCrash, ReportMergeRefusesSumsItsReaderWouldRefuse) {
  // two counts of 2^53 (each within a report's limit) summed to 2^54, written, then refused by
  // the reader; so were run times of 1.2e300
  constexpr std::int64_t kTwoTo53 = std::int64_t{1} << 53;  // input::kMaxJsonCount
  const auto counts =
      Shards(dir_, [](eval::Report& r) { r.scenes[0].methods[0].counts.floor_tn = kTwoTo53; });
  ExpectRefused(
      RunVwc("report merge " + counts[0].string() + " " + counts[1].string() + " --report " +
             Out().string()),
      "report merge: " + counts[0].string() + " + " + counts[1].string() +
          // 2 x 2^53, past input::kMaxJsonCount
          ": scenes[0].methods.combined.counts.floor_tn: expected a whole number between 0 and "
          "9007199254740992, got 18014398509481984 (in the sum of the inputs: more than a "
          "report may hold)",
      Out());
  const auto times = Shards(dir_, [](eval::Report& r) { r.run.wall_s = 1.2e300; });
  const Result r = RunVwc("report merge " + times[0].string() + " " + times[1].string() +
                          " --report " + Out().string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("run.wall_s"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(Out()));
  // the same shards without the huge values merge
  const auto fine = Shards(dir_);
  const Result ok = RunVwc("report merge " + fine[0].string() + " " + fine[1].string() +
                           " --report " + Out().string());
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_TRUE(fs::exists(Out() / "report.json"));
}

}  // namespace
}  // namespace vwc::sim
