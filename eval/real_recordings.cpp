#include "eval/real_recordings.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_perpendicular_plane.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "core/input/input_checks.h"
#include "core/input/input_limits.h"
#include "core/input/json_file.h"
#include "core/pipeline.h"
#include "core/units.h"
#include "eval/report.h"

namespace vwc::eval {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using core::kDegToRad;
// a plane normal is unit when its length is within this of 1 (manifests print 6 decimals)
constexpr double kUnitNormalTolerance = 0.01;

// An array of exactly n finite numbers.
std::vector<double> Numbers(const input::JsonIn& v, std::size_t n) {
  const std::string expected = "expected " + std::to_string(n) + " finite numbers";
  if (!v.value.is_array() || v.value.size() != n) v.Fail(expected);
  std::vector<double> out;
  for (const json& x : v.value) {
    if (!x.is_number() || !std::isfinite(x.get<double>())) v.Fail(expected);
    out.push_back(x.get<double>());
  }
  return out;
}

int PositiveInt(const input::JsonIn& v) {
  if (!v.value.is_number_integer() || v.value.get<std::int64_t>() < 1 ||
      v.value.get<std::int64_t>() > input::kMaxImageSidePx)
    v.Fail("expected a positive whole number of pixels (at most " +
           std::to_string(input::kMaxImageSidePx) + ")");
  return v.value.get<int>();
}

// What is wrong with a recording's file, as NotARegularFile says it: "F does not exist", "F is a
// folder, not a file", "F: too many levels of symbolic links".
std::string FileProblem(const fs::path& file, const std::string& what) {
  const std::string shown = input::Shown(file.string());
  if (what == "no such file") return shown + " does not exist";
  if (what.rfind("a ", 0) == 0) return shown + " is " + what + ", not a file";
  return shown + ": " + what;
}

RealRecording RecordingOf(const input::JsonIn& j, const fs::path& folder, const std::string& name) {
  RealRecording r;
  r.name = name;
  // the file, relative to the manifest
  const input::JsonIn file = j.At("file");
  if (!file.value.is_string() || file.value.get<std::string>().empty())
    file.Fail("expected a path");
  r.file = folder / file.String();
  if (const std::string what = input::NotARegularFile(r.file); !what.empty())
    file.Fail(FileProblem(r.file, what));
  if (j.Has("description") && j.At("description").value.is_string())
    r.description = j.At("description").value.get<std::string>();
  // the camera: size and pinhole
  r.intrinsics.width_px = PositiveInt(j.At("width"));
  r.intrinsics.height_px = PositiveInt(j.At("height"));
  const input::JsonIn intrinsics = j.At("intrinsics");
  const std::vector<double> k = Numbers(intrinsics, 4);
  if (!(k[0] > 0) || !(k[1] > 0)) intrinsics.Fail("focal lengths fx, fy must be positive");
  r.intrinsics.fx_px = k[0], r.intrinsics.fy_px = k[1];
  r.intrinsics.cx_px = k[2], r.intrinsics.cy_px = k[3];
  r.intrinsics.k1 = r.intrinsics.k2 = r.intrinsics.p1 = r.intrinsics.p2 = r.intrinsics.k3 = 0;
  // the whole camera checked here, before any recording is run: the principal point in the image
  if (const std::string why = core::IntrinsicsProblem(r.intrinsics); !why.empty())
    intrinsics.Fail(why + " (image " + std::to_string(r.intrinsics.width_px) + "x" +
                    std::to_string(r.intrinsics.height_px) + ")");
  // the floor plane, with a unit normal
  const input::JsonIn plane = j.At("floor_plane");
  const std::vector<double> p = Numbers(plane, 4);
  r.floor_plane = Eigen::Vector4d(p[0], p[1], p[2], p[3]);
  const double norm = r.floor_plane.head<3>().norm();
  if (std::abs(norm - 1) > kUnitNormalTolerance)
    plane.Fail("the normal (a, b, c) has length " + std::to_string(norm) + ", expected 1");
  // gravity, any non-zero length
  const input::JsonIn gravity = j.At("gravity_down");
  const std::vector<double> g = Numbers(gravity, 3);
  r.gravity_down = Eigen::Vector3d(g[0], g[1], g[2]);
  if (const std::string why = core::GravityProblem(r.gravity_down); !why.empty()) gravity.Fail(why);
  // a PNG's scale, and only a PNG's
  const bool png = r.IsPng();
  if (j.Has("depth_scale")) {
    const input::JsonIn s = j.At("depth_scale");
    if (!png) s.Fail("only for a 16-bit PNG file, not " + r.file.string());
    if (!s.value.is_number() || !std::isfinite(s.value.get<double>()) ||
        !(s.value.get<double>() > 0))
      s.Fail("expected a positive number of stored units per metre");
    r.depth_scale = s.value.get<double>();
  } else if (png) {
    j.FailMember("depth_scale", "missing (a PNG needs its units per metre, e.g. 5000 for TUM)");
  }
  return r;
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Key(core::Method m) { return std::string(core::MethodName(m)); }

json Ratio(const std::optional<double>& x) { return x ? json(*x) : json(); }

nlohmann::ordered_json ScoreJson(const RealScore& s, bool device) {
  const Metrics m = MetricsOf(s.counts);
  nlohmann::ordered_json j = {
      {"floor_iou", Ratio(m.floor_iou)},       {"floor_precision", Ratio(m.floor_precision)},
      {"floor_recall", Ratio(m.floor_recall)}, {"ms", s.counts.pipeline_ms},
      {"floor_tp", s.counts.floor_tp},         {"floor_fp", s.counts.floor_fp},
      {"floor_fn", s.counts.floor_fn},         {"floor_tn", s.counts.floor_tn}};
  if (device) {
    j["verdict"] = s.verdict;
    j["plane_height_m"] = s.plane_height_m;
  } else {
    j["label"] = kPeerLabel;
  }
  j["overlay_png"] = s.overlay_png;
  return j;
}

RealScore ScoreFrom(const input::OrderedJsonIn& j, std::int64_t valid_points, bool device) {
  RealScore s;
  s.counts.frames = 1;
  s.counts.valid_points = valid_points;
  s.counts.floor_tp = j.At("floor_tp").Count();
  s.counts.floor_fp = j.At("floor_fp").Count();
  s.counts.floor_fn = j.At("floor_fn").Count();
  s.counts.floor_tn = j.At("floor_tn").Count();
  s.counts.pipeline_ms = j.At("ms").Number();
  if (device) {
    s.verdict = j.At("verdict").String();
    s.plane_height_m = j.At("plane_height_m").Number();
  }
  s.overlay_png = j.At("overlay_png").RelativePath();
  return s;
}

}  // namespace

bool RealRecording::IsPng() const { return Lower(file.extension().string()) == ".png"; }

RealManifest RealManifestFromJson(const json& j, const fs::path& path, std::string_view text) {
  const input::JsonIn top{j, path, text};
  RealManifest m;
  m.path = path;
  if (!j.is_object()) top.Fail("expected an object with \"recordings\"");
  if (top.Has("about") && j["about"].is_string()) m.about = j["about"].get<std::string>();
  const input::JsonIn list = top.At("recordings");
  if (!list.value.is_array() || list.value.empty()) list.Fail("expected a non-empty array");
  for (std::size_t i = 0; i < list.Size(); ++i) {
    // a recording, named once
    const input::JsonIn r = list.At(i);
    if (!r.value.is_object()) r.Fail("expected an object");
    const input::JsonIn name = r.At("name");
    if (!name.value.is_string() || name.value.get<std::string>().empty())
      name.Fail("expected a name");
    // the name becomes a part of the pictures' file names
    if (const std::string why =
            input::FileNameProblem(name.value.get<std::string>(), input::kMaxNameChars);
        !why.empty())
      name.Fail(why);
    for (const RealRecording& before : m.recordings)
      if (before.name == name.value.get<std::string>())
        name.Fail("repeated (names must be unique)");
    m.recordings.push_back(RecordingOf(r, path.parent_path(), name.String()));
  }
  return m;
}

RealManifest ReadRealManifest(const fs::path& path) {
  const input::JsonDocument document = input::ReadJsonDocument(path);
  return RealManifestFromJson(json(document.value), path, document.text);
}

fs::path DefaultRealManifest() {
  if (const char* env = std::getenv("VWC_REAL_MANIFEST")) return env;
  return fs::path(VWC_REAL_DIR) / "recordings.json";
}

std::vector<bool> FloorTruth(const core::SensorFrame& frame, const Eigen::Vector4d& plane,
                             double band_m) {
  std::vector<bool> truth(frame.points.size(), false);
  // the valid returns as the pipeline sees them (finite, in front of the camera)
  const std::vector<core::PointLabel> returns = core::InitialLabels(frame.points);
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    const core::PointXYZC& p = frame.points[i];
    if (returns[i] == core::PointLabel::kNoReturn) continue;
    // the point's distance to the plane (unit normal)
    const double d = plane.head<3>().dot(Eigen::Vector3d(p.x_m, p.y_m, p.z_m)) + plane[3];
    truth[i] = std::abs(d) <= band_m;
  }
  return truth;
}

Counts FloorCounts(const core::SensorFrame& frame, const std::vector<core::PointLabel>& labels,
                   const std::vector<bool>& truth) {
  Counts c;
  c.frames = 1;
  const std::vector<core::PointLabel> returns = core::InitialLabels(frame.points);
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    if (returns[i] == core::PointLabel::kNoReturn) continue;
    ++c.valid_points;
    const bool said = labels[i] == core::PointLabel::kFloor;
    // floor is the positive class
    if (said && truth[i]) ++c.floor_tp;
    if (said && !truth[i]) ++c.floor_fp;
    if (!said && truth[i]) ++c.floor_fn;
    if (!said && !truth[i]) ++c.floor_tn;
  }
  return c;
}

std::vector<core::PointLabel> GravityRansacLabels(const core::SensorFrame& frame,
                                                  const RealScoreParams& params) {
  // every valid point an obstacle (the pipeline's start), and the valid points' cloud
  std::vector<core::PointLabel> labels = core::InitialLabels(frame.points);
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  std::vector<std::size_t> source;
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    if (labels[i] == core::PointLabel::kNoReturn) continue;
    const core::PointXYZC& p = frame.points[i];
    cloud->push_back({p.x_m, p.y_m, p.z_m});
    source.push_back(i);
  }
  if (cloud->size() < 3) return labels;
  // RANSAC for a plane whose normal lies within the angle of gravity (PCL's fixed seed)
  auto model =
      std::make_shared<pcl::SampleConsensusModelPerpendicularPlane<pcl::PointXYZ>>(cloud, false);
  model->setAxis(frame.gravity_camera.normalized().cast<float>());
  model->setEpsAngle(params.peer_max_angle_deg * kDegToRad);
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, params.ransac.distance_threshold_m);
  ransac.setMaxIterations(params.ransac.max_iterations);
  if (!ransac.computeModel()) return labels;
  Eigen::VectorXf coefficients;
  ransac.getModelCoefficients(coefficients);
  if (coefficients.size() != 4) return labels;
  // floor: the points within the band of that plane
  const Eigen::Vector3d n = coefficients.head<3>().cast<double>();
  const double scale = n.norm();
  for (std::size_t k = 0; k < source.size(); ++k) {
    const pcl::PointXYZ& q = (*cloud)[k];
    const double d = (n.dot(Eigen::Vector3d(q.x, q.y, q.z)) + coefficients[3]) / scale;
    if (std::abs(d) <= params.floor_band_m) labels[source[k]] = core::PointLabel::kFloor;
  }
  return labels;
}

RealScored ScoreRecording(const RealRecording& recording, const core::SensorFrame& frame,
                          const std::vector<core::Method>& methods, const ErrorPictureHook& picture,
                          const RealScoreParams& params) {
  RealScored out;
  RealResult& r = out.result;
  r.recording = recording.name;
  // the truth: the manifest plane's band
  const std::vector<bool> truth = FloorTruth(frame, recording.floor_plane, params.floor_band_m);
  auto draw = [&](const core::OrganizedCloud& image, const std::vector<core::PointLabel>& labels,
                  const std::string& key) {
    if (!picture) return std::string();
    const std::string path = "pictures/real_" + recording.name + "_" + key + ".png";
    out.pictures.push_back({path, picture(image, labels, truth)});
    return path;
  };
  // every method, as `vwc run --cloud` runs it: no calibrated Hough window for another camera
  core::OrganizedCloud image;
  for (core::Method m : methods) {
    core::PipelineParams p;
    p.ground.method = m;
    p.ground.line.mode = core::WindowMode::kGeometric;
    const core::FrameResult f = core::RunPipeline(frame, p);
    RealScore s;
    s.counts = FloorCounts(frame, f.ground.labels, truth);
    s.counts.pipeline_ms = f.ground.times.total_ms + f.cph_ms;
    s.verdict = std::string(core::VerdictName(f.ground.plane.verdict));
    s.plane_height_m = f.ground.plane.height_m;
    s.overlay_png = draw(f.ground.organized, f.ground.labels, Key(m));
    if (image.point.empty()) image = f.ground.organized;
    r.methods.push_back(s);
  }
  // the peer, on the same image
  if (image.point.empty()) image = core::OrganizeFrame(frame);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<core::PointLabel> peer = GravityRansacLabels(frame, params);
  const std::chrono::duration<double, std::milli> peer_ms =
      std::chrono::steady_clock::now() - start;
  r.peer.counts = FloorCounts(frame, peer, truth);
  r.peer.counts.pipeline_ms = peer_ms.count();
  r.peer.overlay_png = draw(image, peer, kPeerKey);
  r.valid_points = r.peer.counts.valid_points;
  r.floor_points = r.peer.counts.floor_tp + r.peer.counts.floor_fn;
  return out;
}

nlohmann::ordered_json ToJson(const RealResult& r, const std::vector<core::Method>& methods) {
  nlohmann::ordered_json by_method = nlohmann::ordered_json::object();
  for (std::size_t m = 0; m < methods.size() && m < r.methods.size(); ++m)
    by_method[Key(methods[m])] = ScoreJson(r.methods[m], true);
  return {{"recording", r.recording},
          {"valid_points", r.valid_points},
          {"floor_points", r.floor_points},
          {"methods", by_method},
          {"peer", ScoreJson(r.peer, false)}};
}

RealResult RealResultFromJson(const input::OrderedJsonIn& j,
                              const std::vector<core::Method>& methods) {
  RealResult r;
  r.recording = j.At("recording").String();
  r.valid_points = j.At("valid_points").Count();
  r.floor_points = j.At("floor_points").Count();
  const input::OrderedJsonIn by_method = j.At("methods");
  for (core::Method m : methods)
    r.methods.push_back(ScoreFrom(by_method.At(Key(m).c_str()), r.valid_points, true));
  r.peer = ScoreFrom(j.At("peer"), r.valid_points, false);
  return r;
}

std::string RealCsv(const std::vector<RealResult>& results,
                    const std::vector<core::Method>& methods) {
  std::ostringstream out;
  out << "recording,method,floor_iou,floor_precision,floor_recall,ms,verdict,floor_tp,floor_fp,"
         "floor_fn,floor_tn\n";
  auto num = [](const std::optional<double>& x) {
    if (!x) return std::string();
    std::ostringstream s;
    s.precision(6);
    s << *x;
    return s.str();
  };
  auto row = [&](const std::string& recording, const std::string& method, const RealScore& s) {
    const Metrics m = MetricsOf(s.counts);
    out << CsvCell(recording) << ',' << method << ',' << num(m.floor_iou) << ','
        << num(m.floor_precision) << ',' << num(m.floor_recall) << ',' << num(s.counts.pipeline_ms)
        << ',' << CsvCell(s.verdict) << ',' << s.counts.floor_tp << ',' << s.counts.floor_fp << ','
        << s.counts.floor_fn << ',' << s.counts.floor_tn << '\n';
  };
  for (const RealResult& r : results) {
    for (std::size_t m = 0; m < methods.size() && m < r.methods.size(); ++m)
      row(r.recording, Key(methods[m]), r.methods[m]);
    row(r.recording, kPeerKey, r.peer);
  }
  return out.str();
}

}  // namespace vwc::eval
