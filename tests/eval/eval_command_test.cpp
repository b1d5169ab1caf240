// `vwc eval`, `vwc report merge` and `vwc calibrate` end to end (label gl): the report folder,
// its JSON against the schema, the baseline's exit status 3, a merge of shards, the calibration.
// A `vwc` that cannot open an OpenGL context exits 1 and these tests fail on its status, with its
// message: they never skip (a skip would pass a broken install).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "eval/calibration.h"
#include "eval/report.h"
#include "tests/eval/json_schema.h"
#include "tests/sim/vwc_process.h"

namespace vwc::eval {
namespace {

namespace fs = std::filesystem;
using sim::ReadAll;
using sim::RunVwc;
using sim::TempDir;

nlohmann::ordered_json ReadReport(const fs::path& dir) {
  return nlohmann::ordered_json::parse(ReadAll(dir / "report.json"));
}

TEST(EvalCommand, RealRecordingsGoIntoTheReportTheCsvTheHtmlAndTheBaseline) {
  const fs::path tmp = TempDir("eval_real");
  // a manifest of one recording: the project's TUM frame, by its absolute path
  const fs::path real = fs::path(VWC_SOURCE_DIR) / "eval/real";
  nlohmann::json manifest = nlohmann::json::parse(ReadAll(real / "recordings.json"));
  nlohmann::json tum;
  for (const nlohmann::json& r : manifest["recordings"])
    if (r["name"] == "tum") tum = r;
  tum["file"] = (real / "TUM_depth.png").string();
  manifest["recordings"] = nlohmann::json::array({tum});
  std::ofstream(tmp / "one.json") << manifest.dump();
  const std::string run =
      "eval thin_poles --frames 1 --methods combined,ransac --real=" + (tmp / "one.json").string() +
      " --report " + (tmp / "r").string();
  const sim::Result r = RunVwc(run + " --write-baseline " + (tmp / "b.json").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::ordered_json j = ReadReport(tmp / "r");
  std::ifstream schema(std::string(VWC_SOURCE_DIR) + "/eval/report.schema.json");
  EXPECT_EQ(testing::SchemaValidator(nlohmann::json::parse(schema)).Validate(j), "");
  ASSERT_EQ(j["real"].size(), 1u);  // the manifest's one recording
  const nlohmann::ordered_json& x = j["real"][0];
  EXPECT_EQ(x["recording"], "tum");
  for (const char* m : {"combined", "ransac"}) {  // the methods asked for, each with its scores
    ASSERT_TRUE(x["methods"].contains(m)) << m;
    for (const char* f : {"floor_iou", "floor_precision", "floor_recall", "ms"})
      EXPECT_TRUE(x["methods"][m].contains(f)) << m << " " << f;
    EXPECT_TRUE(fs::exists(tmp / "r" / x["methods"][m]["overlay_png"].get<std::string>())) << m;
  }
  EXPECT_EQ(x["peer"]["label"], "peer: gravity RANSAC (not a device method)");
  EXPECT_TRUE(fs::exists(tmp / "r" / "real.csv"));
  EXPECT_NE(ReadAll(tmp / "r" / "report.html").find("<h2>Real recordings</h2>"), std::string::npos);
  // the baseline carries the real figures, and the same run passes against it
  const nlohmann::json b = nlohmann::json::parse(ReadAll(tmp / "b.json"));
  EXPECT_TRUE(b["real"]["tum"]["combined"].contains("floor_iou"));
  EXPECT_FALSE(b["real"]["tum"].contains("peer_gravity_ransac"));  // the peer is no device method
  const sim::Result again = RunVwc(run + " --baseline " + (tmp / "b.json").string());
  EXPECT_EQ(again.status, 0) << again.output;
}

TEST(EvalCommand, ABadManifestFieldFailsBeforeTheSweep) {
  const fs::path tmp = TempDir("eval_real_bad");
  std::ofstream(tmp / "bad.json") << R"({"recordings": [{"name": "x", "file": "missing.pcd"}]})";
  const sim::Result r = RunVwc("eval thin_poles --frames 1 --real=" + (tmp / "bad.json").string() +
                               " --report " + (tmp / "r").string());
  EXPECT_EQ(r.status, 1) << r.output;  // DESIGN.md: bad input
  // the file's value "missing.pcd" starts at line 1, column 39
  EXPECT_NE(r.output.find((tmp / "bad.json").string() + ":1:39: recordings[0].file: " +
                          (tmp / "missing.pcd").string() + " does not exist"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(tmp / "r"));  // no report written
}

TEST(EvalCommand, WritesTheThreeReportFilesAndPictures) {
  const fs::path dir = TempDir("eval_report") / "report";
  const sim::Result r = RunVwc("eval thin_poles --frames 2 --report " + dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"report.json", "report.csv", "report.html"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const nlohmann::ordered_json j = ReadReport(dir);
  std::ifstream schema(std::string(VWC_SOURCE_DIR) + "/eval/report.schema.json");
  EXPECT_EQ(testing::SchemaValidator(nlohmann::json::parse(schema)).Validate(j), "");
  // every picture the report names is beside it
  for (const auto& [method, m] : j["scenes"][0]["methods"].items()) {
    ASSERT_FALSE(m["worst_frame"].is_null()) << method;
    EXPECT_TRUE(fs::exists(dir / m["worst_frame"]["overlay_png"].get<std::string>())) << method;
  }
  EXPECT_EQ(j["scenes"][0]["frames"].get<int>(), 2);  // --frames 2
  EXPECT_EQ(j["seed"].get<int>(), 1);                 // the default seed
  // progress on stderr names the scene
  EXPECT_NE(r.output.find("eval: thin_poles"), std::string::npos);
}

TEST(EvalCommand, PlantedRegressionExitsThreeNamingTheScene) {
  const fs::path tmp = TempDir("eval_baseline");
  // a baseline no pipeline can meet: floor IoU 1.5 on thin_poles, combined
  const nlohmann::json planted = {
      {"frames_limit", 2},
      {"seed", 1},
      {"seeds", 1},
      {"tolerance", {{"floor_iou", 0.01}}},
      {"scenes", {{"thin_poles", {{"combined", {{"floor_iou", 1.5}}}}}}}};
  std::ofstream(tmp / "planted.json") << planted.dump();
  const sim::Result r =
      RunVwc("eval thin_poles --frames 2 --methods combined --report " + (tmp / "r").string() +
             " --baseline " + (tmp / "planted.json").string());
  EXPECT_EQ(r.status, 3) << r.output;  // DESIGN.md: 3 regression below baseline
  EXPECT_NE(r.output.find("thin_poles combined floor_iou"), std::string::npos) << r.output;
  // the run's own baseline passes
  const sim::Result own =
      RunVwc("eval thin_poles --frames 2 --methods combined --report " + (tmp / "r").string() +
             " --write-baseline " + (tmp / "own.json").string());
  ASSERT_EQ(own.status, 0) << own.output;
  const sim::Result again =
      RunVwc("eval thin_poles --frames 2 --methods combined --report " + (tmp / "r").string() +
             " --baseline " + (tmp / "own.json").string());
  EXPECT_EQ(again.status, 0) << again.output;
}

TEST(ReportMergeCommand, ShardsMergeIntoTheUnshardedReport) {
  const fs::path tmp = TempDir("eval_merge");
  const std::string run =
      "eval thin_poles stairs_up --frames 2 --seeds 2 --methods combined,ransac";
  const sim::Result whole = RunVwc(run + " --report " + (tmp / "whole").string());
  ASSERT_EQ(whole.status, 0) << whole.output;
  for (int i = 0; i < 2; ++i) {
    const std::string shard = std::to_string(i) + "/2";
    const sim::Result r = RunVwc(run + " --shard " + shard + " --report " +
                                 (tmp / ("s" + std::to_string(i))).string());
    ASSERT_EQ(r.status, 0) << r.output;
  }
  const sim::Result merged =
      RunVwc("report merge " + (tmp / "s1" / "report.json").string() + " " +
             (tmp / "s0" / "report.json").string() + " --report " + (tmp / "merged").string());
  ASSERT_EQ(merged.status, 0) << merged.output;
  EXPECT_EQ(WithoutTiming(ReadReport(tmp / "merged")).dump(),
            WithoutTiming(ReadReport(tmp / "whole")).dump());
  EXPECT_EQ(ReadAll(tmp / "merged" / "report.csv").substr(0, 200),
            ReadAll(tmp / "whole" / "report.csv").substr(0, 200));
  // the worst frames' pictures came along
  const nlohmann::ordered_json j = ReadReport(tmp / "merged");
  EXPECT_TRUE(fs::exists(
      tmp / "merged" /
      j["scenes"][1]["methods"]["ransac"]["worst_frame"]["overlay_png"].get<std::string>()));
}

TEST(ReportMergeCommand, MissingShardIsAnError) {
  const fs::path tmp = TempDir("eval_merge_missing");
  const sim::Result r = RunVwc(
      "eval thin_poles --frames 1 --seeds 2 --methods combined --shard 0/2 "
      "--report " +
      (tmp / "s0").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const sim::Result merged = RunVwc("report merge " + (tmp / "s0" / "report.json").string() +
                                    " --report " + (tmp / "m").string());
  EXPECT_EQ(merged.status, 1);
  EXPECT_NE(merged.output.find("missing"), std::string::npos) << merged.output;
  EXPECT_FALSE(fs::exists(tmp / "m"));  // no half-written output
}

TEST(ReportCompareCommand, IgnoresTheRecordedTimesAndNamesTheFirstFieldThatDiffers) {
  const fs::path tmp = TempDir("report_compare");
  const sim::Result r =
      RunVwc("eval thin_poles --frames 1 --methods combined --report " + (tmp / "r").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const fs::path a = tmp / "r" / "report.json";
  nlohmann::ordered_json j = ReadReport(tmp / "r");
  // another run time: the same report apart from the recorded times (eval/report.h)
  j["run"]["wall_s"] = j["run"]["wall_s"].get<double>() + 1;
  std::ofstream(tmp / "timed.json") << j.dump();
  const sim::Result same =
      RunVwc("report compare " + a.string() + " " + (tmp / "timed.json").string());
  EXPECT_EQ(same.status, 0) << same.output;
  // another seed: a different report, the field named
  j["seed"] = 2;
  std::ofstream(tmp / "seed.json") << j.dump();
  const sim::Result other =
      RunVwc("report compare " + a.string() + " " + (tmp / "seed.json").string());
  EXPECT_EQ(other.status, 1) << other.output;
  EXPECT_NE(other.output.find("first at /seed"), std::string::npos) << other.output;
}

TEST(EvalCommand, BadInputIsOneMessageAndStatusOne) {
  const sim::Result scene =
      RunVwc("eval no_such_scene --frames 1 --report " + (TempDir("eval_bad") / "r").string());
  EXPECT_EQ(scene.status, 1);
  EXPECT_NE(scene.output.find("no_such_scene"), std::string::npos) << scene.output;
  const sim::Result methods = RunVwc("eval thin_poles --methods combined,hough");
  EXPECT_EQ(methods.status, 1);
  EXPECT_NE(methods.output.find("hough"), std::string::npos) << methods.output;
  const sim::Result shard = RunVwc("eval thin_poles --shard 2/2");
  EXPECT_EQ(shard.status, 1);
  EXPECT_NE(shard.output.find("--shard"), std::string::npos) << shard.output;
}

TEST(CalibrateCommand, PrintsTheFitAndWritesTheProfile) {
  const fs::path tmp = TempDir("calibrate");
  const fs::path profile = tmp / "phab2pro.yaml";
  std::ofstream(profile) << "name: phab2pro\nmax_range_m: 4.0\n";
  const sim::Result r = RunVwc("calibrate --frames 40 --json --profile-file " + profile.string());
  ASSERT_EQ(r.status, 0) << r.output;
  // issue 4 §4: {"k", "d", "r2", "thesis": {"k": 0.1478, "d": 163.223}} on stdout's first line
  const nlohmann::json j = nlohmann::json::parse(r.output.substr(0, r.output.find('\n')));
  for (const char* key : {"k", "d", "r2", "thesis"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_DOUBLE_EQ(j["thesis"]["k"].get<double>(), 0.1478);
  // the floor line tilts with the device: a positive slope near the thesis's 163 deg offset
  EXPECT_GT(j["k"].get<double>(), 0.05);
  EXPECT_NEAR(j["d"].get<double>(), 163.223, 3.0);
  const std::string yaml = ReadAll(profile);
  EXPECT_NE(yaml.find("hough_k: "), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("hough_d_deg: "), std::string::npos) << yaml;
}

TEST(CalibrateCommand, WithoutAProfileFileWritesNothing) {
  // issue 24: a calibrate with another seed once rewrote the built-in profile and so changed
  // every later result; without --profile-file it only prints
  const fs::path builtin = Phab2ProProfileFile();
  const std::string before = ReadAll(builtin);
  const auto mtime = fs::last_write_time(builtin);
  const sim::Result r = RunVwc("calibrate --frames 12 --seed 7");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("vwc calibrate tilt_sweep: "), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("written to"), std::string::npos) << r.output;
  EXPECT_EQ(ReadAll(builtin), before);
  EXPECT_EQ(fs::last_write_time(builtin), mtime);
}

}  // namespace
}  // namespace vwc::eval
