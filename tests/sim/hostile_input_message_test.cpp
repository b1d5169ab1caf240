// Issue 24, hostile-input classes 6 and 7 end to end: `vwc sim`'s headless options and script
// under the input rules, and messages that name the file and field, quote the input escaped and
// carry no library text. Every refusal: exit 1, one line "vwc: FILE:LINE: FIELD: what", no output.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/input/input_checks.h"
#include "core/input/input_limits.h"
#include "core/input/json_file.h"
#include "core/virtual_clock_runtime.h"
#include "eval/real_recordings.h"
#include "eval/report.h"
#include "eval/tune.h"
#include "scenes/scene_file.h"
#include "tests/input_error_message.h"
#include "tests/sim/hostile_input.h"
#include "tests/sim/vwc_process.h"

namespace vwc::sim {
namespace {

namespace fs = std::filesystem;

class HostileMessage : public TempDirTest {
 protected:
  fs::path Shot() const { return dir_ / "shot.png"; }
  // A headless `vwc sim` of empty_room with these options.
  Result Sim(const std::string& options) {
    return RunVwc("sim empty_room --screenshot " + Shot().string() + " " + options);
  }
  // A headless run of this script text; the message of its line 1 is `where` + what.
  Result SimScript(const std::string& text) {
    return Sim("--script " + WriteFile(Script(), text).string());
  }
  fs::path Script() const { return dir_ / "walk.txt"; }
  std::string Line1() const { return Script().string() + ":1: "; }
};

TEST_F(HostileMessage, SimSecondsAndSeedFollowTheOptionRules) {
  // --seconds inf ran one frame, nan became 4 s, 1e9 hung; --seed -1 and 2^64 were accepted
  ExpectRefused(Sim("--seconds inf"), "--seconds: 'inf' is not a number (see --help)", Shot());
  ExpectRefused(Sim("--seconds nan"), "--seconds: 'nan' is not a number (see --help)", Shot());
  // at most 3600 s, the live scene's length (sim/cli/commands_sim.cpp, docs/limits-and-errors.md)
  ExpectRefused(Sim("--seconds 1e9"),
                "--seconds: 1e9 is out of range (at most 3600 in magnitude) (see --help)", Shot());
  ExpectRefused(Sim("--seconds 0"), "--seconds: must be > 0, got 0 (see --help)", Shot());
  ExpectRefused(Sim("--seed -1"), "--seed: '-1' is not a whole number >= 0 (see --help)", Shot());
  // 2^64, one past the largest seed
  ExpectRefused(Sim("--seed 18446744073709551616"),
                "--seed: must be at most 18446744073709551615, got 18446744073709551616 (see "
                "--help)",
                Shot());
}

TEST_F(HostileMessage, SimScriptIsReadAsABoundedRegularFile) {
  // a folder was an empty script, /dev/zero took 4.2 GB, a FIFO blocked for ever
  ExpectRefused(Sim("--script " + dir_.string()), dir_.string() + ": not a regular file", Shot());
  ExpectRefused(Sim("--script /dev/zero"), "/dev/zero: not a regular file", Shot());
  const fs::path fifo = dir_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ExpectRefused(Sim("--script " + fifo.string()), fifo.string() + ": not a regular file", Shot());
  ExpectRefused(Sim("--script " + (dir_ / "none.txt").string()),
                (dir_ / "none.txt").string() + ": no such file", Shot());
  // a symlink loop: the system's reason (ELOOP), not std::filesystem's text
  fs::create_symlink(dir_ / "loop", dir_ / "loop");
  ExpectRefused(Sim("--script " + (dir_ / "loop").string()),
                (dir_ / "loop").string() + ": too many levels of symbolic links", Shot());
}

TEST_F(HostileMessage, SimKeptParametersFileMustBeARegularFile) {
  // --keep-params read sim_params.ini with a bare stream: a FIFO there blocked for ever
  fs::create_directories(dir_ / "vwc");
  const fs::path kept = dir_ / "vwc" / "sim_params.ini";  // beside the layout (docs/window.md)
  ASSERT_EQ(::mkfifo(kept.c_str(), 0600), 0);
  setenv("XDG_CONFIG_HOME", dir_.c_str(), 1);
  const Result r = Sim("--keep-params");
  unsetenv("XDG_CONFIG_HOME");
  ExpectRefused(r, kept.string() + ": not a regular file", Shot());
}

TEST_F(HostileMessage, SymlinkLoopIsNamedWithoutLibraryText) {
  // std::filesystem's "filesystem error: status: Too many levels of symbolic links [loop]"
  const fs::path loop = dir_ / "loop";
  fs::create_symlink(loop, loop);
  ExpectRefused(RunVwc("run " + loop.string() + " --out " + (dir_ / "out").string()),
                loop.string() + ": too many levels of symbolic links", dir_ / "out");
}

TEST_F(HostileMessage, SimScriptFieldsAndNumbersAreCheckedBeforeTheRun) {
  // each of these ran to exit 0: unknown fields and nan ignored, fx_px 0 clamped to 1
  ExpectRefused(SimScript("0 set ground.no_such_field 1\n"),
                Line1() +
                    "ground.no_such_field: unknown field (the Controls panel lists every "
                    "field)",
                Shot());
  ExpectRefused(SimScript("0 set ground.classify.floor_band_m nan\n"),
                Line1() + "ground.classify.floor_band_m: 'nan' is not a number", Shot());
  ExpectRefused(SimScript("0 set ground.classify.floor_band_m inf\n"),
                Line1() + "ground.classify.floor_band_m: 'inf' is not a number", Shot());
  // the field's range in the registry (renderer/sensor_parameters.cpp: fx_px 1 to 100000)
  ExpectRefused(SimScript("0 set sensor.intrinsics.fx_px 0\n"),
                Line1() + "sensor.intrinsics.fx_px: must be between 1 and 100000, got 0", Shot());
  // a value the params file reader refuses (y_filter_m -3 to 0, core/parameters.cpp) is refused
  // here with its words; the name as the script gives it (the old "ground." one too)
  ExpectRefused(SimScript("0 set ground.ransac.y_filter_m 0.5\n"),
                Line1() + "ground.ransac.y_filter_m: must be between -3 and 0, got 0.5", Shot());
  // an integer field (RANSAC iterations) takes whole numbers only
  ExpectRefused(SimScript("0 set ground.ransac.max_iterations 2.5\n"),
                Line1() + "ground.ransac.max_iterations: expected a whole number, got 2.5", Shot());
  // a value beyond a double: the parser's message, never std::stod's
  ExpectRefused(SimScript("0 set ground.classify.floor_band_m 1e999\n"),
                Line1() +
                    "ground.classify.floor_band_m: 1e999 is out of range (at most 1e+300 in "
                    "magnitude)",
                Shot());
}

TEST_F(HostileMessage, SimScriptNamesAndRangesAreChecked) {
  ExpectRefused(SimScript("0 method magic\n"),
                Line1() + "method: expected combined, vdisparity, ransac or adaptive, got 'magic'",
                Shot());
  std::string timings;  // the profiles of core/virtual_clock_runtime.h, "a, b or c"
  const std::vector<std::string> names = core::TimingProfileNames();
  for (std::size_t i = 0; i < names.size(); ++i)
    timings += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  ExpectRefused(SimScript("0 timing slow\n"),
                Line1() + "timing: expected " + timings + ", got 'slow'", Shot());
  ExpectRefused(SimScript("0 window wide\n"),
                Line1() + "window: expected thesis or geometric, got 'wide'", Shot());
  // the engine's speeds: 0 or 0.1 to 10 (sim/engine/script.h)
  ExpectRefused(SimScript("0 speed -5\n"),
                Line1() + "speed: must be 0 (as fast as possible) or between 0.1 and 10, got -5",
                Shot());
  // the walk height the engine holds: 0.3 to 2.5 m
  ExpectRefused(SimScript("0 height 7\n"), Line1() + "height: must be between 0.3 and 2.5, got 7",
                Shot());
  ExpectRefused(SimScript("0 seed 1.5\n"), Line1() + "seed: '1.5' is not a whole number >= 0",
                Shot());
  // 2^64: out of range, not std::stoull's exception
  ExpectRefused(SimScript("0 seed 18446744073709551616\n"),
                Line1() + "seed: must be at most 18446744073709551615, got 18446744073709551616",
                Shot());
  ExpectRefused(SimScript("0 seed -1\n"), Line1() + "seed: '-1' is not a whole number >= 0",
                Shot());
  // an event's time: 0 to 1e7 s (scenes' kMaxTimestampS)
  ExpectRefused(SimScript("-1 play\n"), Line1() + "time: must be between 0 and 1e+07, got -1",
                Shot());
  ExpectRefused(SimScript("0 mouse wheel 1e6\n"),
                Line1() + "mouse wheel: must be between -100 and 100, got 1e6", Shot());
}

TEST_F(HostileMessage, SimScriptOpenOfABadSceneFailsBeforeTheRun) {
  // a failed `open` was only shown on screen, exit 0
  const fs::path broken = WriteFile(dir_ / "broken.yaml", "name: broken\nduration_s: -1\n");
  const std::string why = MessageOf([&] { scenes::LoadScene(broken.string()); });
  ASSERT_FALSE(why.empty());  // the scene reader refuses it
  ExpectRefused(SimScript("0.4 open " + broken.string() + "\n"),
                Line1() + "open: " + input::Printable(why, 600), Shot());
}

TEST_F(HostileMessage, SimScriptEchoesNoRawBytes) {
  // ESC and BEL of a script line were echoed to the terminal as they were
  const Result r = SimScript("0 set \x1b]0;title\x07 1\n");
  ExpectRefused(
      r, Line1() + "\\x1B]0;title\\x07: unknown field (the Controls panel lists every field)",
      Shot());
  EXPECT_EQ(r.output.find('\x1b'), std::string::npos);
  // a line of a second, unknown command: named with its line, escaped
  const Result c = SimScript("0 walk on\n1 j\x1bump\n");
  EXPECT_EQ(c.status, 1) << c.output;
  EXPECT_EQ(c.output.rfind("vwc: " + Script().string() + ":2: j\\x1Bump: unknown command (", 0), 0u)
      << c.output;
  EXPECT_EQ(c.output.find('\x1b'), std::string::npos);
}

// A sensor profile with one line changed, run on one frame of empty_room.
class HostileProfile : public HostileMessage {
 protected:
  Result RunWithProfile(const std::string& yaml) {
    WriteFile(profile_, yaml);
    return RunVwc("run empty_room --frames 1 --sensor " + profile_.string() + " --out " +
                  (dir_ / "out").string());
  }
  void SetUp() override {
    HostileMessage::SetUp();
    profile_ = dir_ / "cam.yaml";
  }
  fs::path profile_;
};

TEST_F(HostileProfile, EveryProfileFieldHasARange) {
  // hough_k: 1e308 ended in OpenCV's "hough.cpp:131: error"; |hough_k| <= 1 (renderer/
  // sensor_profile.cpp), the value at column 10 of line 1
  ExpectRefused(RunWithProfile("hough_k: 1e308\n"),
                profile_.string() + ":1:10: hough_k: must be between -1 and 1, got 1e+308",
                dir_ / "out");
  // k1: 1e300 and fx_px: 1e-300 asked for "more memory than any machine has"
  ExpectRefused(RunWithProfile("intrinsics:\n  k1: 1e300\n"),
                profile_.string() + ":2:7: intrinsics.k1: must be between -10 and 10, got 1e+300",
                dir_ / "out");
  ExpectRefused(
      RunWithProfile("intrinsics:\n  fx_px: 1e-300\n"),
      profile_.string() + ":2:10: intrinsics.fx_px: must be between 1 and 100000, got 1e-300",
      dir_ / "out");
  ExpectRefused(
      RunWithProfile("noise:\n  saturation_amplitude: 1e300\n"),
      profile_.string() + ":2:25: noise.saturation_amplitude: must be > 0 and <= 1000, got 1e+300",
      dir_ / "out");
  // the image side's limit is core/input/input_limits.h's, as docs/limits-and-errors.md says
  ExpectRefused(RunWithProfile("intrinsics:\n  width_px: 20000\n"),
                profile_.string() + ":2:13: intrinsics.width_px: must be between 1 and " +
                    std::to_string(input::kMaxImageSidePx) + ", got 20000",
                dir_ / "out");
}

TEST(HostileReadme, SensorWidthLimitIsTheReaders) {
  // docs/limits-and-errors.md states the limit of core/input/input_limits.h (the reader's 4096,
  // which the README once gave as 16 384)
  const std::string limits = ReadAll(fs::path(VWC_SOURCE_DIR) / "docs" / "limits-and-errors.md");
  EXPECT_NE(limits.find("a sensor's `width_px`/`height_px`, frames.json's intrinsics) | 1..4 096 "
                        "pixels a side"),
            std::string::npos);
  EXPECT_EQ(input::kMaxImageSidePx, 4096);  // the limits page's "4 096"
}

// A manifest of one recording: `fields` replace the defaults of a 64 x 48 PCD camera.
std::string Manifest(const std::string& file, const std::string& intrinsics) {
  return "{\"recordings\": [{\"name\": \"r\", \"file\": \"" + file +
         "\", \"width\": 64, \"height\": 48,\n  \"intrinsics\": " + intrinsics +
         ", \"floor_plane\": [0, -1, 0, 1], \"gravity_down\": [0, 1, 0]}]}\n";
}

TEST_F(HostileMessage, ManifestCameraIsCheckedWhenRead) {
  // a principal point outside the image failed after the whole sweep as "--intrinsics: ..."
  WriteFile(dir_ / "r.pcd", "");
  const std::string text = Manifest("r.pcd", "[60, 60, 500, 23.5]");
  const fs::path manifest = WriteFile(dir_ / "recordings.json", text);
  EXPECT_EQ(MessageOf([&] { eval::ReadRealManifest(manifest); }),
            manifest.string() + ":" + PositionOf(text, "[60, 60, 500") +
                ": recordings[0].intrinsics: the principal point must lie inside the image "
                "(image 64x48)");
}

TEST_F(HostileMessage, ManifestFileSaysWhatItIs) {
  // a folder or a device as `file` was "does not exist"
  fs::create_directory(dir_ / "folder");
  const std::string text = Manifest("folder", "[60, 60, 31.5, 23.5]");
  const fs::path manifest = WriteFile(dir_ / "recordings.json", text);
  EXPECT_EQ(MessageOf([&] { eval::ReadRealManifest(manifest); }),
            manifest.string() + ":" + PositionOf(text, "\"folder\"") +
                ": recordings[0].file: " + (dir_ / "folder").string() + " is a folder, not a file");
  const std::string device = Manifest("/dev/null", "[60, 60, 31.5, 23.5]");
  const fs::path with_device = WriteFile(dir_ / "device.json", device);
  EXPECT_EQ(MessageOf([&] { eval::ReadRealManifest(with_device); }),
            with_device.string() + ":" + PositionOf(device, "\"/dev/null\"") +
                ": recordings[0].file: " + (dir_ / "/dev/null").string() +
                " is a character device, not a file");
}

TEST_F(HostileMessage, TuneMergePartsNameTheirFileAndField) {
  // "train_seeds": "x" was refused as "vwc: --train-seeds: ...", naming no file
  const std::string search =
      "{\"search\": {\"scenes\": [], \"train_seeds\": \"x\", \"test_seeds\": \"4-6\", "
      "\"budget\": 2, \"search_seed\": 1, \"frames\": 0, \"params_file\": \"\", "
      "\"params_text\": \"\"}, \"trials\": []}\n";
  fs::create_directory(dir_ / "part");
  const fs::path part = WriteFile(dir_ / "part" / "trials.json", search);
  const Result r =
      RunVwc("tune merge " + (dir_ / "part").string() + " --out " + (dir_ / "tuned.yaml").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_EQ(r.output.rfind("vwc: " + part.string() + ":" + PositionOf(search, "\"x\"") +
                               ": search.train_seeds: ",
                           0),
            0u)
      << r.output;
  EXPECT_EQ(r.output.find("--train-seeds"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "tuned.yaml"));
}

TEST_F(HostileMessage, TuneMergePartOfAnImpossibleSearchNamesTheFile) {
  // test seeds 2-4 overlap the training seeds 1-3: "vwc: vwc tune: ..." named no file
  const std::string search =
      "{\"search\": {\"scenes\": [], \"train_seeds\": \"1-3\", \"test_seeds\": \"2-4\", "
      "\"budget\": 2, \"search_seed\": 1, \"frames\": 0, \"params_file\": \"\", "
      "\"params_text\": \"\"}, \"trials\": []}\n";
  fs::create_directory(dir_ / "part");
  const fs::path part = WriteFile(dir_ / "part" / "trials.json", search);
  ExpectRefused(
      RunVwc("tune merge " + (dir_ / "part").string() + " --out " + (dir_ / "tuned.yaml").string()),
      part.string() + ":" + PositionOf(search, "{\"scenes\"") +
          ": search: the test seeds overlap the training seeds",
      dir_ / "tuned.yaml");
}

TEST_F(HostileMessage, TuneMergeTrialFiguresHaveTheirRanges) {
  // a trial's floor_iou of -0.5 was accepted: an IoU is a ratio in [0, 1]
  eval::TrialResult t;
  t.params = eval::TrialParams(core::PipelineParams{}, 1, 0);  // trial 0 of search seed 1
  t.train.floor_iou = -0.375;
  const std::string text = eval::TrialJson(t).dump(1);
  const fs::path file = WriteFile(dir_ / "trials.json", text);
  const input::JsonDocument document = input::ReadJsonDocument(file);
  EXPECT_EQ(MessageOf([&] { eval::TrialFromJson(document.In(), core::PipelineParams{}, 1); }),
            file.string() + ":" + PositionOf(text, "-0.375") +
                ": train.floor_iou: must be between 0 and 1, got -0.375");
}

TEST(HostileCsv, CellsAreQuotedAsRfc4180) {
  // plain text as it is; a comma, a quote or a line break in double quotes, quotes doubled
  EXPECT_EQ(eval::CsvCell("office_clutter"), "office_clutter");
  EXPECT_EQ(eval::CsvCell("a,b"), "\"a,b\"");
  EXPECT_EQ(eval::CsvCell("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(eval::CsvCell("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(eval::CsvCell(" padded"), "\" padded\"");
}

// The cells of one CSV record (RFC 4180) starting at `text[pos]`; `pos` moves past it.
std::vector<std::string> CsvRecord(const std::string& text, std::size_t& pos) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (; pos < text.size(); ++pos) {
    const char c = text[pos];
    if (quoted && c == '"' && pos + 1 < text.size() && text[pos + 1] == '"') {
      cells.back() += '"', ++pos;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (!quoted && c == ',') {
      cells.emplace_back();
    } else if (!quoted && c == '\n') {
      ++pos;
      break;
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

TEST(HostileCsv, ReportCsvKeepsItsColumnsForAnyName) {
  // a scene named with a comma and a newline shifted the row's columns
  eval::Report report;
  report.methods = {core::MethodNamed("combined")};
  eval::SceneReport scene;
  scene.scene = "hall, north\nwing";
  scene.methods.push_back({core::MethodNamed("combined"), {}, std::nullopt});
  report.scenes.push_back(scene);
  const std::string csv = eval::ReportCsv(report);
  std::size_t pos = 0;
  const std::vector<std::string> header = CsvRecord(csv, pos);
  const std::vector<std::string> row = CsvRecord(csv, pos);
  EXPECT_EQ(row.size(), header.size()) << csv;
  ASSERT_FALSE(row.empty());
  EXPECT_EQ(row[0], scene.scene);
  EXPECT_EQ(row[1], "combined");
  // the real recordings' CSV the same way
  eval::RealResult real;
  real.recording = "desk \"A\", left";
  real.methods.resize(1);
  const std::string real_csv = eval::RealCsv({real}, report.methods);
  pos = 0;
  const std::vector<std::string> real_header = CsvRecord(real_csv, pos);
  const std::vector<std::string> real_row = CsvRecord(real_csv, pos);
  EXPECT_EQ(real_row.size(), real_header.size()) << real_csv;
  ASSERT_FALSE(real_row.empty());
  EXPECT_EQ(real_row[0], real.recording);
}

TEST_F(HostileMessage, ProgressLinesEscapeNames) {
  // a frames folder whose scene is named with ESC and BEL: `vwc run DIR` printed the name raw;
  // such a name is no file name (input::FileNameProblem), and the message says so escaped
  const fs::path frames = dir_ / "frames";
  const Result render = RunVwc("render empty_room --frames 1 --out " + frames.string());
  ASSERT_EQ(render.status, 0) << render.output;
  nlohmann::json header = nlohmann::json::parse(ReadAll(frames / "frames.json"));
  header["scene"] = "room\x1b[31m\x07";
  WriteFile(frames / "frames.json", header.dump());
  const Result r = RunVwc("run " + frames.string() + " --out " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 1) << r.output;  // DESIGN.md: 1 bad input
  EXPECT_EQ(r.output.find('\x1b'), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('\x07'), std::string::npos) << r.output;
  // the name escaped as every message quotes input (input::Printable)
  EXPECT_NE(r.output.find("room\\x1B[31m\\x07"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace vwc::sim
