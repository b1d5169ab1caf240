// The real-recordings suite (eval/real_recordings.h): the manifest's known answers and the
// message of each bad field, the floor truth and its counts, the gravity-RANSAC peer, and the
// baseline's comparison of the real figures.
#include "eval/real_recordings.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <unistd.h>
#include "eval/baseline.h"
#include "eval/depth_png.h"
#include "eval/report.h"

namespace vwc::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("vwc_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A folder with an empty PCD and PNG to point at (the reader only checks that they exist).
fs::path ManifestDir() {
  const fs::path dir = TempDir("real_manifest");
  std::ofstream(dir / "a.pcd") << "";
  std::ofstream(dir / "d.png") << "";
  return dir;
}

// One recording every field of which is good; the tests break one at a time.
json GoodRecording() {
  return {{"name", "tum"},
          {"file", "d.png"},
          {"description", "desk"},
          {"width", 640},
          {"height", 480},
          {"intrinsics", {525, 525, 319.5, 239.5}},
          {"floor_plane", {0.0, -0.6, -0.8, 1.5}},
          {"gravity_down", {0.0, 0.6, 0.8}},
          {"depth_scale", 5000}};
}

std::string ErrorOf(const json& recording, const fs::path& manifest) {
  try {
    RealManifestFromJson({{"recordings", {recording}}}, manifest);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(RealManifest, ReadsEveryFieldOfARecording) {
  const fs::path dir = ManifestDir();
  json pcd = GoodRecording();
  pcd["name"] = "office", pcd["file"] = "a.pcd";
  pcd.erase("depth_scale");
  const RealManifest m = RealManifestFromJson(
      {{"about", "two"}, {"recordings", {GoodRecording(), pcd}}}, dir / "recordings.json");
  ASSERT_EQ(m.recordings.size(), 2u);  // the two written above
  EXPECT_EQ(m.about, "two");
  const RealRecording& r = m.recordings[0];
  EXPECT_EQ(r.name, "tum");
  EXPECT_EQ(r.file, dir / "d.png");  // relative to the manifest's folder
  EXPECT_EQ(r.description, "desk");
  EXPECT_EQ(r.intrinsics.width_px, 640);
  EXPECT_EQ(r.intrinsics.height_px, 480);
  EXPECT_DOUBLE_EQ(r.intrinsics.fx_px, 525);    // intrinsics[0]
  EXPECT_DOUBLE_EQ(r.intrinsics.cy_px, 239.5);  // intrinsics[3]
  EXPECT_FALSE(r.intrinsics.HasDistortion());   // the manifest has no distortion terms
  EXPECT_DOUBLE_EQ(r.floor_plane[1], -0.6);
  EXPECT_DOUBLE_EQ(r.floor_plane[3], 1.5);  // d = camera height
  EXPECT_DOUBLE_EQ(r.gravity_down[2], 0.8);
  EXPECT_TRUE(r.IsPng());
  EXPECT_DOUBLE_EQ(r.depth_scale, 5000);  // TUM's units per metre
  EXPECT_FALSE(m.recordings[1].IsPng());
  EXPECT_DOUBLE_EQ(m.recordings[1].depth_scale, 0);  // a PCD has none
}

TEST(RealManifest, NamesTheFileRecordingAndFieldOfEachBadValue) {
  const fs::path dir = ManifestDir();
  const fs::path manifest = dir / "recordings.json";
  // made in memory: no LINE:COL (a file's are tested by EvalCommand.ABadManifestField...)
  const std::string at = manifest.string() + ": recordings[0].";
  struct Case {
    const char* field;
    json value;  // null: the field removed
    std::string message;
  };
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Case> cases = {
      {"file", nullptr, "file: missing"},
      {"file", "nope.pcd", "file: " + (dir / "nope.pcd").string() + " does not exist"},
      {"width", 0, "width: expected a positive whole number of pixels"},
      {"height", -480, "height: expected a positive whole number of pixels"},
      {"width", 6.5, "width: expected a positive whole number of pixels"},
      {"intrinsics", {525, 525, 319.5}, "intrinsics: expected 4 finite numbers"},
      {"intrinsics", {525, "x", 319.5, 239.5}, "intrinsics: expected 4 finite numbers"},
      {"intrinsics", {0, 525, 319.5, 239.5}, "intrinsics: focal lengths fx, fy must be positive"},
      {"floor_plane", {0, -0.6, -0.8, inf}, "floor_plane: expected 4 finite numbers"},
      {"floor_plane", {0, -1.2, -1.6, 1.5}, "floor_plane: the normal (a, b, c) has length 2.0"},
      {"floor_plane", nullptr, "floor_plane: missing"},
      {"gravity_down", {0, 0, 0}, "gravity_down: must be a non-zero vector"},
      {"gravity_down", {0, 1}, "gravity_down: expected 3 finite numbers"},
      {"depth_scale", nullptr, "depth_scale: missing (a PNG needs its units per metre"},
      {"depth_scale", -5, "depth_scale: expected a positive number"},
  };
  for (const Case& c : cases) {
    json r = GoodRecording();
    if (c.value.is_null())
      r.erase(c.field);
    else
      r[c.field] = c.value;
    const std::string e = ErrorOf(r, manifest);
    EXPECT_EQ(e.rfind(at + c.message, 0), 0u) << c.field << " " << c.value << ": " << e;
  }
  // a PCD with a scale, a recording without a name, a repeated name
  json pcd = GoodRecording();
  pcd["file"] = "a.pcd";
  EXPECT_EQ(ErrorOf(pcd, manifest).rfind(at + "depth_scale: only for a 16-bit PNG file", 0), 0u);
  json nameless = GoodRecording();
  nameless.erase("name");
  EXPECT_EQ(ErrorOf(nameless, manifest), manifest.string() + ": recordings[0].name: missing");
  try {
    RealManifestFromJson({{"recordings", {GoodRecording(), GoodRecording()}}}, manifest);
    ADD_FAILURE() << "a repeated name was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              manifest.string() + ": recordings[1].name: repeated (names must be unique)");
  }
  // the file itself: missing, not JSON, no recordings
  EXPECT_THROW(ReadRealManifest(dir / "none.json"), std::runtime_error);
  std::ofstream(dir / "bad.json") << "{";
  EXPECT_THROW(ReadRealManifest(dir / "bad.json"), std::runtime_error);
  try {
    RealManifestFromJson({{"recordings", json::array()}}, manifest);
    ADD_FAILURE() << "an empty manifest was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              manifest.string() + ": recordings: expected a non-empty array");
  }
}

TEST(RealManifest, TheProjectsManifestReadsWithItsSixRecordings) {
  const RealManifest m = ReadRealManifest(fs::path(VWC_SOURCE_DIR) / "eval/real/recordings.json");
  ASSERT_EQ(m.recordings.size(), 6u);  // eval/real/README.md: six recordings
  EXPECT_EQ(m.recordings[5].name, "tum");
  EXPECT_TRUE(m.recordings[5].IsPng());
  EXPECT_DOUBLE_EQ(m.recordings[5].depth_scale, 5000);  // TUM's convention (recordings.json)
}

TEST(RealScoring, TheTumFramesTruthHasTheManifestsCounts) {
  const RealManifest m = ReadRealManifest(fs::path(VWC_SOURCE_DIR) / "eval/real/recordings.json");
  const RealRecording& tum = m.recordings[5];
  const core::SensorFrame f = FrameOfDepthGrid(
      ReadDepthPng(tum.file, tum.intrinsics, 1.0 / tum.depth_scale), tum.gravity_down);
  const std::vector<bool> truth = FloorTruth(f, tum.floor_plane, 0.07);
  const Counts c = FloorCounts(f, std::vector<core::PointLabel>(f.points.size()), truth);
  // recordings.json's valid_points and floor_points, counted where the planes were derived
  EXPECT_EQ(c.valid_points, 248250);
  EXPECT_EQ(c.floor_fn, 80012);  // nothing labelled floor: every true floor point is missed
}

// A camera 1 m above a floor, looking straight down (z = down): a 10 x 10 grid of floor points at
// z = 1, a 3 x 3 box top 0.3 m above it at z = 0.7 in one corner, and one hole.
core::SensorFrame FloorAndBox() {
  core::SensorFrame f;
  f.has_pose = false;
  f.gravity_camera = {0, 0, 9.81};  // down = the optical axis
  f.grid_width_px = 10, f.grid_height_px = 10;
  f.intrinsics.width_px = 10, f.intrinsics.height_px = 10;
  f.display_rotation = core::DisplayRotation::kRot0;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int row = 0; row < 10; ++row)
    for (int col = 0; col < 10; ++col) {
      const float z = row < 3 && col < 3 ? 0.7f : 1.0f;
      f.points.push_back({0.1f * (col - 5), 0.1f * (row - 5), z, 1});
    }
  f.points[99] = {nan, nan, nan, 0};
  return f;
}

// The floor plane of FloorAndBox in the manifest's form: z - 1 = 0 with the normal up (-z).
const Eigen::Vector4d kFloorPlane(0, 0, -1, 1);

TEST(RealScoring, TruthIsTheValidPointsWithinTheBand) {
  const core::SensorFrame f = FloorAndBox();
  const std::vector<bool> truth = FloorTruth(f, kFloorPlane, 0.07);
  int floor = 0;
  for (bool t : truth) floor += t;
  EXPECT_EQ(floor, 90);     // 100 points, less the 9 of the box and the hole
  EXPECT_FALSE(truth[0]);   // the box, 0.3 m off the plane
  EXPECT_FALSE(truth[99]);  // the hole is not a point
  EXPECT_TRUE(truth[55]);   // on the floor
}

TEST(RealScoring, CountsFloorAsThePositiveClassOverValidPoints) {
  const core::SensorFrame f = FloorAndBox();
  const std::vector<bool> truth = FloorTruth(f, kFloorPlane, 0.07);
  // labels: every point floor except the last floor row (col 0..8 of row 9: 9 points missed)
  std::vector<core::PointLabel> labels(f.points.size(), core::PointLabel::kFloor);
  for (int col = 0; col < 9; ++col) labels[90 + col] = core::PointLabel::kObstacle;
  labels[99] = core::PointLabel::kNoReturn;
  const Counts c = FloorCounts(f, labels, truth);
  EXPECT_EQ(c.valid_points, 99);  // the hole is not counted
  EXPECT_EQ(c.floor_tp, 81);      // 90 floor points less the 9 missed
  EXPECT_EQ(c.floor_fp, 9);       // the box, labelled floor
  EXPECT_EQ(c.floor_fn, 9);
  EXPECT_EQ(c.floor_tn, 0);
  // IoU 81 / (81 + 9 + 9), precision and recall 81 / 90, by construction
  const Metrics m = MetricsOf(c);
  EXPECT_DOUBLE_EQ(*m.floor_iou, 81.0 / 99.0);
  EXPECT_DOUBLE_EQ(*m.floor_precision, 0.9);
  EXPECT_DOUBLE_EQ(*m.floor_recall, 0.9);
}

TEST(RealScoring, ThePeerFindsTheGravityAlignedPlane) {
  const core::SensorFrame f = FloorAndBox();
  const std::vector<bool> truth = FloorTruth(f, kFloorPlane, 0.07);
  const std::vector<core::PointLabel> peer = GravityRansacLabels(f);
  // the floor holds 90 of 99 points, the box top is 0.3 m off it: exactly the truth
  const Metrics m = MetricsOf(FloorCounts(f, peer, truth));
  EXPECT_DOUBLE_EQ(*m.floor_iou, 1.0);
  EXPECT_EQ(peer[99], core::PointLabel::kNoReturn);  // the hole stays without a return
}

TEST(RealScoring, ThePeerRejectsAPlaneFarFromGravity) {
  core::SensorFrame f = FloorAndBox();
  // gravity along x: the floor's normal is 90 deg from it, beyond the peer's 15 deg
  f.gravity_camera = {9.81, 0, 0};
  const std::vector<core::PointLabel> peer = GravityRansacLabels(f);
  int floor = 0;
  for (core::PointLabel l : peer) floor += l == core::PointLabel::kFloor;
  EXPECT_EQ(floor, 0);  // no plane within 15 deg of x in this frame
}

TEST(RealScoring, ScoresEveryMethodAndThePeerWithPictures) {
  const core::SensorFrame f = FloorAndBox();
  RealRecording r;
  r.name = "tiny";
  r.floor_plane = kFloorPlane;
  int drawn = 0;
  const ErrorPictureHook hook = [&](const core::OrganizedCloud& image,
                                    const std::vector<core::PointLabel>& labels,
                                    const std::vector<bool>& truth) {
    ++drawn;
    EXPECT_EQ(image.width_px, 10);  // the frame's own grid
    EXPECT_EQ(labels.size(), truth.size());
    return std::string("png");
  };
  const std::vector<core::Method> methods = {core::MethodNamed("combined"),
                                             core::MethodNamed("ransac")};
  const RealScored s = ScoreRecording(r, f, methods, hook);
  EXPECT_EQ(s.result.methods.size(), 2u);  // one score per method asked for
  EXPECT_EQ(drawn, 3);                     // two methods and the peer
  EXPECT_EQ(s.result.valid_points, 99);
  EXPECT_EQ(s.result.floor_points, 90);
  EXPECT_EQ(s.result.peer.overlay_png, "pictures/real_tiny_peer_gravity_ransac.png");
  EXPECT_EQ(s.result.methods[1].overlay_png, "pictures/real_tiny_ransac.png");
  // and back from its JSON
  const RealResult back =
      RealResultFromJson(input::OrderedJsonIn(ToJson(s.result, methods), "report.json"), methods);
  EXPECT_EQ(back.peer.counts.floor_tp, s.result.peer.counts.floor_tp);
  EXPECT_EQ(back.methods[0].verdict, s.result.methods[0].verdict);
}

Report ReportWithReal(std::int64_t tp, std::int64_t fp) {
  Report report;
  report.methods = {core::MethodNamed("combined")};
  RealResult r;
  r.recording = "tum";
  RealScore s;
  s.counts.frames = 1;
  s.counts.floor_tp = tp, s.counts.floor_fp = fp, s.counts.floor_fn = 0;
  r.methods.push_back(s);
  report.real.push_back(r);
  return report;
}

TEST(RealBaseline, CarriesAndComparesTheRealFigures) {
  // the baseline: IoU 9 / 10; a run with IoU 8 / 10 falls by 0.1 > floor_iou's 0.01
  const Baseline b = BaselineFromJson(ToJson(BaselineOf(ReportWithReal(9, 1))));
  ASSERT_TRUE(b.real.at("tum").at("combined").at("floor_iou"));
  EXPECT_DOUBLE_EQ(*b.real.at("tum").at("combined").at("floor_iou"), 0.9);
  EXPECT_TRUE(CompareToBaseline(ReportWithReal(9, 1), b).Passed());
  const BaselineComparison worse = CompareToBaseline(ReportWithReal(8, 2), b);
  ASSERT_EQ(worse.regressions.size(), 2u);  // floor_iou and floor_precision fell by 0.1
  EXPECT_EQ(worse.regressions[0].Message(),
            "real tum combined floor_iou 0.8 < baseline 0.9 - 0.01");
  EXPECT_EQ(worse.ExitStatus(), 3);  // DESIGN.md: 3 regression below baseline
  // a run without --real only notes it
  Report none;
  none.methods = {core::MethodNamed("combined")};
  const BaselineComparison c = CompareToBaseline(none, b);
  EXPECT_TRUE(c.Passed());
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_EQ(c.notes[0], "real recordings: not run (the baseline has them)");
}

}  // namespace
}  // namespace vwc::eval
