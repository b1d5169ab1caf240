// The report (issue 4 §3, §6): report.json against its JSON Schema (eval/report.schema.json),
// the JSON round trip merge relies on, merging shards, the CSV rows, and the §5.1 claims.
#include "eval/report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/input/json_file.h"
#include "eval/html_report.h"
#include "eval/thesis.h"
#include "tests/eval/json_schema.h"
#include "tests/eval/report_fixture.h"
#include "tests/input_error_message.h"

namespace vwc::eval {
namespace {

using testing::AllMethods;
using testing::CountsOf;
using testing::ReportOf;
using testing::SceneOf;

testing::SchemaValidator ReportSchema() {
  std::ifstream in(std::string(VWC_SOURCE_DIR) + "/eval/report.schema.json");
  return testing::SchemaValidator(nlohmann::json::parse(in));
}

// The keys of a schema object's "properties", in order.
std::vector<std::string> Keys(const nlohmann::ordered_json& properties) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : properties.items()) keys.push_back(key);
  return keys;
}

Report Sample() {
  return ReportOf(
      {SceneOf("carpet_far", 1,
               {CountsOf(90, 5, 5, 50), CountsOf(70, 5, 25, 50), CountsOf(80, 10, 10, 40)},
               AllMethods()),
       SceneOf("stairs_up", 1,
               {CountsOf(60, 30, 10, 20), CountsOf(50, 30, 20, 20), CountsOf(40, 50, 10, 0)},
               AllMethods())},
      AllMethods());
}

TEST(ReportJson, ValidatesAgainstTheSchema) {
  const std::string error = ReportSchema().Validate(ToJson(Sample()));
  EXPECT_EQ(error, "");
}

TEST(ReportJson, SchemaCatchesAMissingKeyAndAWrongType) {
  // the validator is not a yes-machine: drop the summary, then make a count a string
  nlohmann::ordered_json j = ToJson(Sample());
  j.erase("summary");
  EXPECT_NE(ReportSchema().Validate(j).find("missing summary"), std::string::npos);
  j = ToJson(Sample());
  j["scenes"][0]["methods"]["combined"]["missed_warnings"] = "one";
  EXPECT_NE(ReportSchema().Validate(j), "");
  j = ToJson(Sample());
  j["scenes"][0]["methods"]["combined"]["floor_iou"] = 1.5;  // a ratio above 1
  EXPECT_NE(ReportSchema().Validate(j), "");
}

TEST(ReportJson, HasTheIssueShape) {
  // issue 4 §3: {"protocol", "params", "seed", "scenes": [{"scene", "frames", "methods":
  // {"combined": {...}}}], "summary": {"combined": {...}}}
  const nlohmann::ordered_json j = ToJson(Sample());
  for (const char* key : {"protocol", "params", "seed", "scenes", "summary"})
    EXPECT_TRUE(j.contains(key)) << key;
  const auto& combined = j["scenes"][0]["methods"]["combined"];
  for (const char* key : {"floor_iou", "floor_precision", "floor_recall", "floor_f1",
                          "obstacle_recall", "obstacle_recall_2m", "cph_error_m", "missed_warnings",
                          "false_warnings", "warning_frames_gt", "ms_per_frame"}) {
    EXPECT_TRUE(combined.contains(key)) << key;
    EXPECT_TRUE(j["summary"]["ransac"].contains(key)) << key;
  }
  // TP 90, FP 5, FN 5: IoU 90 / 100
  EXPECT_DOUBLE_EQ(combined["floor_iou"].get<double>(), 0.9);
  // summary pooled over the scenes as counts: (90 + 60) / (100 + 100)
  EXPECT_DOUBLE_EQ(j["summary"]["combined"]["floor_iou"].get<double>(), 150.0 / 200.0);
}

TEST(ReportJson, EachMethodHasTheTimingOfTheIssue) {
  // issue 10 §2: "timing": {"profile", "warning_latency_s": {"p50", "p95", "max"},
  // "distance_at_warning_m": {"min", "p5"}, "frames_dropped", "missed_warnings"}
  const nlohmann::ordered_json j = ToJson(Sample());
  const auto& t = j["scenes"][0]["methods"]["combined"]["timing"];
  EXPECT_EQ(t["profile"], "phab2pro");
  // the fixture's latencies 0.1 and 0.25 s: nearest rank p50 = the 1st, p95 and max the 2nd
  EXPECT_DOUBLE_EQ(t["warning_latency_s"]["p50"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(t["warning_latency_s"]["p95"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(t["warning_latency_s"]["max"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(t["distance_at_warning_m"]["min"].get<double>(), 0.7);
  EXPECT_DOUBLE_EQ(t["distance_at_warning_m"]["p5"].get<double>(), 0.7);
  EXPECT_EQ(t["frames_dropped"], 1);
  EXPECT_EQ(t["missed_warnings"], 2);
  // the summary pools 2 scenes x the fixture's samples: four latencies, two drops
  const auto& s = j["summary"]["combined"]["timing"];
  EXPECT_EQ(s["samples"]["latency_s"].size(), 4u);
  EXPECT_EQ(s["frames_dropped"], 2);
  // virtual-clock figures are results: WithoutTiming keeps them
  EXPECT_EQ(WithoutTiming(j)["scenes"][0]["methods"]["combined"]["timing"], t);
}

TEST(ReportJson, RoundTripIsExact) {
  const nlohmann::ordered_json j = ToJson(Sample());
  EXPECT_EQ(ToJson(ReportFromJson(j)).dump(), j.dump());
}

// A report.json broken by hand: the one line ReadReport gives for its text, and where `marker`
// (a text standing once in the file) starts, found by searching the text, as FILE:LINE:COL.
struct BrokenReport {
  std::string message;
  std::string at;
};

const std::filesystem::path kBrokenFile = "a/report.json";

std::string ReadError(const std::string& text) {
  const nlohmann::ordered_json parsed = input::ParseJsonText(text, kBrokenFile);
  return MessageOf([&] { ReportFromJson(input::OrderedJsonIn(parsed, kBrokenFile, text)); });
}

BrokenReport ReadBroken(const nlohmann::ordered_json& j, const std::string& marker) {
  const std::string text = j.dump(2);
  return {ReadError(text), kBrokenFile.string() + ":" + PositionOf(text, marker)};
}

// A sensor validation entry with the fields ReportFromJson checks, and no cases.
nlohmann::json Validation(const std::string& sensor, int seed) {
  return {{"sensor", sensor},
          {"seed", seed},
          {"frames", 2},
          {"kinect_height_m", 0.9},
          {"kinect_tilt_deg", 30.0},
          {"cases", nlohmann::json::array()}};
}

// "expected a whole number between 0 and 2^53" (input::kMaxJsonCount, a count)
const std::string kCount = "expected a whole number between 0 and 9007199254740992";

TEST(ReportFromJson, ACountOfTheWrongTypeNamesTheFieldAndPosition) {
  // nlohmann's type_error.302 reached the user with neither file nor field
  nlohmann::ordered_json j = ToJson(Sample());
  j["scenes"][1]["methods"]["combined"]["counts"]["floor_tp"] = "floor_tp as a text";
  const BrokenReport r = ReadBroken(j, "\"floor_tp as a text\"");
  EXPECT_EQ(r.message,
            r.at + ": scenes[1].methods.combined.counts.floor_tp: " + kCount + ", got a text");
}

TEST(ReportFromJson, SeedsThatAreANumberAreNamed) {
  // a scene's seeds are a list of seeds
  nlohmann::ordered_json j = ToJson(Sample());
  j["scenes"][0]["seeds"] = 987654321;
  const BrokenReport r = ReadBroken(j, "987654321");
  EXPECT_EQ(r.message, r.at + ": scenes[0].seeds: expected a list, got a number");
}

TEST(ReportFromJson, NegativeAndHugeCountsAreRefused) {
  nlohmann::ordered_json j = ToJson(Sample());
  j["scenes"][1]["methods"]["ransac"]["counts"]["floor_fn"] = -123457;
  const BrokenReport negative = ReadBroken(j, "-123457");
  EXPECT_EQ(negative.message, negative.at + ": scenes[1].methods.ransac.counts.floor_fn: " +
                                  kCount + ", got -123457");
  // 2^53 + 2: beyond what a double counts exactly
  j = ToJson(Sample());
  j["scenes"][0]["methods"]["combined"]["timing"]["episodes"] = std::uint64_t{9007199254740994};
  const BrokenReport huge = ReadBroken(j, "9007199254740994");
  EXPECT_EQ(huge.message, huge.at + ": scenes[0].methods.combined.timing.episodes: " + kCount +
                              ", got 9007199254740994");
}

TEST(ReportFromJson, AMissingProtocolIsReportedAtTheTopBrace) {
  nlohmann::ordered_json j = ToJson(Sample());
  j.erase("protocol");
  // the document's '{' is line 1, column 1
  EXPECT_EQ(ReadError(j.dump(2)), "a/report.json:1:1: protocol: missing");
}

TEST(ReportFromJson, AnUnknownMethodIsNamed) {
  nlohmann::ordered_json j = ToJson(Sample());
  j["methods"][1] = "telepathy";
  const BrokenReport r = ReadBroken(j, "\"telepathy\"");
  EXPECT_EQ(r.message, r.at +
                           ": methods[1]: unknown method \"telepathy\" (combined, vdisparity, "
                           "ransac, adaptive)");
}

TEST(ReportFromJson, ARealRecordingsFieldOfTheWrongTypeIsNamed) {
  Report report = Sample();
  RealResult tum;
  tum.recording = "tum";
  tum.methods.resize(AllMethods().size());
  report.real.push_back(tum);
  nlohmann::ordered_json j = ToJson(report);
  j["real"][0]["methods"]["combined"]["floor_tn"] = "seven";
  const BrokenReport r = ReadBroken(j, "\"seven\"");
  EXPECT_EQ(r.message, r.at + ": real[0].methods.combined.floor_tn: " + kCount + ", got a text");
  j["real"][0]["methods"]["combined"]["floor_tn"] = 7;
  j["real"][0]["peer"]["overlay_png"] = 12345678;
  const BrokenReport peer = ReadBroken(j, "12345678");
  EXPECT_EQ(peer.message, peer.at + ": real[0].peer.overlay_png: expected a text, got a number");
}

TEST(ReportFromJson, TheSensorValidationAndAblationFieldsThatAreReadAreChecked) {
  // merging and report.html read them; a wrong type reached the user as nlohmann's type_error
  Report report = Sample();
  report.sensor_validation = nlohmann::json::array({Validation("phab2pro", 1)});
  report.sensor_ablation = {{"full", nlohmann::json::object()},
                            {"effects",
                             {{{"effect", "multipath"},
                               {"active", true},
                               {"methods",
                                {{"combined",
                                  {{"delta_floor_iou", nullptr},
                                   {"delta_missed_warnings", 0},
                                   {"delta_false_warnings", -1},
                                   {"delta_timed_missed_warnings", 2}}}}}}}}};
  nlohmann::ordered_json j = ToJson(report);
  EXPECT_EQ(ReadError(j.dump(2)), "");  // as written
  j["sensor_validation"][0]["sensor"] = 424242;
  const BrokenReport sensor = ReadBroken(j, "424242");
  EXPECT_EQ(sensor.message,
            sensor.at + ": sensor_validation[0].sensor: expected a text, got a number");
  j = ToJson(report);
  j["sensor_ablation"]["effects"][0]["methods"]["combined"]["delta_false_warnings"] = "some";
  const BrokenReport delta = ReadBroken(j, "\"some\"");
  EXPECT_EQ(delta.message,
            delta.at +
                ": sensor_ablation.effects[0].methods.combined.delta_false_warnings: "
                "expected a whole number between -9007199254740992 and "
                "9007199254740992, got a text");
}

TEST(ReportFromJson, InMemoryReportsNameTheFieldWithoutAPosition) {
  nlohmann::ordered_json j = ToJson(Sample());
  j["seed"] = "one";
  EXPECT_EQ(MessageOf([&] { ReportFromJson(j); }),
            "report.json: seed: expected a whole number >= 0, got a text");
}

TEST(ReportJson, WithoutTimingDropsOnlyTiming) {
  const nlohmann::ordered_json j = WithoutTiming(ToJson(Sample()));
  EXPECT_FALSE(j.contains("run"));
  EXPECT_FALSE(j["summary"]["combined"].contains("ms_per_frame"));
  EXPECT_FALSE(j["summary"]["combined"]["counts"].contains("pipeline_ms"));
  EXPECT_TRUE(j["summary"]["combined"].contains("floor_iou"));
}

// The sweep of two scenes x two seeds, as shard i of 2 (units in order: A1 A2 B1 B2).
Report Shard(int i) {
  const std::vector<SceneReport> units = {
      SceneOf("a", 1, {CountsOf(10, 1, 2, 3), CountsOf(9, 1, 2, 3), CountsOf(8, 1, 2, 3)},
              AllMethods()),
      SceneOf("a", 2, {CountsOf(20, 2, 1, 3), CountsOf(19, 1, 2, 3), CountsOf(18, 1, 2, 3)},
              AllMethods()),
      SceneOf("b", 1, {CountsOf(30, 1, 2, 3), CountsOf(29, 1, 2, 3), CountsOf(28, 1, 2, 3)},
              AllMethods()),
      SceneOf("b", 2, {CountsOf(40, 1, 2, 3), CountsOf(39, 1, 2, 3), CountsOf(38, 1, 2, 3)},
              AllMethods())};
  Report r = ReportOf({units[i], units[i + 2]}, AllMethods());
  r.seeds = 2;
  r.scene_order = {"a", "b"};
  r.scenes[0].methods[0].worst->floor_iou = i == 0 ? 0.5 : 0.2;  // seed 2's worst frame is worse
  return r;
}

TEST(MergeReports, PoolsTheShardsCounts) {
  const Report merged = MergeReports({Shard(1), Shard(0)});
  ASSERT_EQ(merged.scenes.size(), 2u);
  const SceneReport& a = merged.scenes[0];
  EXPECT_EQ(a.scene, "a");
  EXPECT_EQ(a.seeds, (std::vector<std::uint64_t>{1, 2}));
  // TP 10 + 20, frames 10 + 10, seeds in order in the series
  EXPECT_EQ(a.methods[0].counts.floor_tp, 30);
  EXPECT_EQ(a.Frames(), 20);
  EXPECT_EQ(a.series[0].seed, 1u);
  EXPECT_EQ(a.series[1].seed, 2u);
  // the worst frame over both seeds: seed 2's IoU 0.2
  EXPECT_EQ(a.methods[0].worst->seed, 2u);
  EXPECT_EQ(a.methods[0].counts.cph_error.Total(), 4);
  // shard order does not matter
  EXPECT_EQ(WithoutTiming(ToJson(merged)),
            WithoutTiming(ToJson(MergeReports({Shard(0), Shard(1)}))));
}

TEST(MergeReports, KeepsTheRealRecordingsOfTheShardThatRanThem) {
  // vwc eval runs the real recordings in shard 0 only
  Report zero = Shard(0);
  RealResult tum;
  tum.recording = "tum";
  tum.methods.resize(AllMethods().size());
  tum.methods[0].counts.floor_tp = 7;
  zero.real.push_back(tum);
  const Report merged = MergeReports({Shard(1), zero});
  ASSERT_EQ(merged.real.size(), 1u);  // shard 0's one recording
  EXPECT_EQ(merged.real[0].recording, "tum");
  // and through report.json: the counts and the method order come back
  const Report back = ReportFromJson(ToJson(merged));
  ASSERT_EQ(back.real.size(), 1u);
  EXPECT_EQ(back.real[0].methods[0].counts.floor_tp, 7);                          // as set above
  EXPECT_FALSE(WithoutTiming(ToJson(merged))["real"][0]["peer"].contains("ms"));  // timing
}

TEST(MergeReports, RejectsMissingRepeatedAndForeignShards) {
  EXPECT_THROW(MergeReports({Shard(0)}), std::runtime_error);            // seed 2 missing
  EXPECT_THROW(MergeReports({Shard(0), Shard(0)}), std::runtime_error);  // seed 1 twice
  Report foreign = Shard(1);
  foreign.params["pipeline"]["cph"]["angle_bins"] = 36;
  EXPECT_THROW(MergeReports({Shard(0), foreign}), std::runtime_error);  // another sweep
}

TEST(MergeReports, KeepsEachSensorValidationOnceAndRejectsDisagreeingOnes) {
  // two shards of one sweep, each with the validation of its scenes' profiles
  Report a = Shard(0), b = Shard(1);
  a.sensor_validation = nlohmann::json::array({Validation("phab2pro", 1)});
  b.sensor_validation = nlohmann::json::array({Validation("other", 2), Validation("phab2pro", 1)});
  const Report merged = MergeReports({a, b});
  // one entry per profile, by name: "other" before "phab2pro"
  ASSERT_EQ(merged.sensor_validation.size(), 2u);
  EXPECT_EQ(merged.sensor_validation[0]["sensor"], "other");
  EXPECT_EQ(merged.sensor_validation[1]["sensor"], "phab2pro");
  // it survives the JSON round trip
  EXPECT_EQ(ReportFromJson(ToJson(merged)).sensor_validation, merged.sensor_validation);
  // the same profile measured differently: not shards of one sweep
  b.sensor_validation[1]["seed"] = 3;
  EXPECT_THROW(MergeReports({a, b}), std::runtime_error);
}

TEST(ReportCsv, OneRowPerSceneAndMethodPlusTheSummary) {
  const std::string csv = ReportCsv(Sample());
  int lines = 0;
  for (char c : csv) lines += c == '\n';
  // a header, 2 scenes x 3 methods, 3 summary rows
  EXPECT_EQ(lines, 1 + 6 + 3);
  EXPECT_EQ(csv.rfind("scene,method,frames,floor_iou,", 0), 0u);
  EXPECT_NE(csv.find("\ncarpet_far,combined,10,0.9,"), std::string::npos) << csv;
}

TEST(ReportHtml, IsOnePageWithTheTablesAndPictures) {
  const std::string html = ReportHtml(Sample());
  // the warning timing table of issue 10 §2, with its profile
  EXPECT_NE(html.find("Warning timing (virtual clock, profile phab2pro)"), std::string::npos);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("pictures/carpet_far_overlay.png"), std::string::npos);
  EXPECT_NE(html.find("§5.1"), std::string::npos);
  EXPECT_NE(html.find("Tables 5.1 and 5.2"), std::string::npos);
}

// A report whose scenes have the pooled floor IoUs given (combined, vdisparity, ransac).
Report WithIous(const std::string& scene, int c, int v, int r) {
  // IoU = TP / 100 with TP + FP + FN = 100
  auto counts = [](int tp) { return CountsOf(tp, (100 - tp) / 2, 100 - tp - (100 - tp) / 2, 10); };
  return ReportOf({SceneOf(scene, 1, {counts(c), counts(v), counts(r)}, AllMethods())},
                  AllMethods());
}

Verdict VerdictOf(const Report& report, const std::string& scene) {
  for (const Claim& c : ThesisClaims(report))
    if (c.scene == scene) return c.verdict;
  return Verdict::kNotRun;
}

TEST(ThesisClaims, EachClaimAsSection51StatesIt) {
  // carpet_far: combined >= both
  EXPECT_EQ(VerdictOf(WithIous("carpet_far", 90, 80, 85), "carpet_far"), Verdict::kHolds);
  EXPECT_EQ(VerdictOf(WithIous("carpet_far", 90, 80, 95), "carpet_far"), Verdict::kDoesNotHold);
  // large_table: RANSAC alone fails (< 0.5), combined >= v-disparity
  EXPECT_EQ(VerdictOf(WithIous("large_table", 90, 80, 30), "large_table"), Verdict::kHolds);
  EXPECT_EQ(VerdictOf(WithIous("large_table", 90, 80, 60), "large_table"), Verdict::kDoesNotHold);
  // rolled_device: v-disparity alone fails, combined >= RANSAC
  EXPECT_EQ(VerdictOf(WithIous("rolled_device", 90, 20, 85), "rolled_device"), Verdict::kHolds);
  // thin_poles: all within 0.05
  EXPECT_EQ(VerdictOf(WithIous("thin_poles", 90, 88, 92), "thin_poles"), Verdict::kHolds);
  EXPECT_EQ(VerdictOf(WithIous("thin_poles", 90, 80, 92), "thin_poles"), Verdict::kDoesNotHold);
  // a scene the report does not hold
  EXPECT_EQ(VerdictOf(WithIous("carpet_far", 90, 80, 85), "office_clutter"), Verdict::kNotRun);
}

TEST(ThesisClaims, StepsAreObstaclesFromTheStepPoints) {
  Report r = WithIous("stairs_down", 90, 80, 85);
  r.scenes[0].methods[0].counts.steps = 100;
  r.scenes[0].methods[0].counts.steps_detected = 95;  // 0.95 >= 0.9
  EXPECT_EQ(VerdictOf(r, "stairs_down"), Verdict::kHolds);
  r.scenes[0].methods[0].counts.steps_detected = 70;
  EXPECT_EQ(VerdictOf(r, "stairs_down"), Verdict::kDoesNotHold);
}

// The schema names the methods a report may hold: the registered ones (core/method_registry.h),
// so that a method added to the registry and not to the schema fails here (docs/add-a-method.md).
TEST(ReportSchema, NamesEveryRegisteredMethod) {
  std::ifstream in(std::string(VWC_SOURCE_DIR) + "/eval/report.schema.json");
  const nlohmann::ordered_json schema = nlohmann::ordered_json::parse(in);
  const std::vector<std::string> registered = core::MethodNames();
  EXPECT_EQ(schema["$defs"]["method"]["enum"].get<std::vector<std::string>>(), registered);
  const auto& scene = schema["properties"]["scenes"]["items"]["properties"];
  EXPECT_EQ(Keys(scene["methods"]["properties"]), registered);
  EXPECT_EQ(Keys(schema["properties"]["summary"]["properties"]), registered);
}

}  // namespace
}  // namespace vwc::eval
