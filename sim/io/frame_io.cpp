#include "sim/io/frame_io.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/input/input_checks.h"
#include "core/input/input_limits.h"
#include "core/input/json_file.h"
#include "eval/params_json.h"
#include "sim/io/atomic_output.h"
#include "sim/io/pcd_reader.h"
#include "sim/io/pcd_writer.h"
#include "sim/io/png_io.h"

namespace vwc::sim {

namespace fs = std::filesystem;
using nlohmann::json;

std::string FrameFileName(const char* stem, int index, const char* ext) {
  char name[64];
  std::snprintf(name, sizeof(name), "%s_%04d.%s", stem, index, ext);
  return name;
}

namespace {

json MatrixJson(const Eigen::Matrix4d& T) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
  return rows;
}

// The sensor's points as a binary PCD: x y z confidence.
std::string CloudPcd(const std::vector<core::PointXYZC>& points) {
  std::vector<float> x, y, z, c;
  for (const core::PointXYZC& p : points) {
    x.push_back(p.x_m), y.push_back(p.y_m), z.push_back(p.z_m), c.push_back(p.confidence);
  }
  PcdTable table(points.size());
  table.AddFloat("x", std::move(x));
  table.AddFloat("y", std::move(y));
  table.AddFloat("z", std::move(z));
  table.AddFloat("confidence", std::move(c));
  return table.Serialize();
}

// Per point ground truth, in the cloud's order.
std::string TruthPcd(const std::vector<renderer::PointTruth>& truth) {
  std::vector<std::uint32_t> pixel;
  std::vector<std::uint16_t> object;
  std::vector<std::uint8_t> cls, walkable, flying;
  for (const renderer::PointTruth& t : truth) {
    pixel.push_back(t.pixel), object.push_back(t.object_id);
    cls.push_back(static_cast<std::uint8_t>(t.semantic));
    walkable.push_back(t.walkable), flying.push_back(t.flying);
  }
  PcdTable table(truth.size());
  table.AddUint32("pixel", std::move(pixel));
  table.AddUint16("object", std::move(object));
  table.AddUint8("class", std::move(cls));
  table.AddUint8("walkable", std::move(walkable));
  table.AddUint8("flying", std::move(flying));
  return table.Serialize();
}

// The measured depth image: each point's z at its pixel.
std::vector<float> MeasuredDepth(const renderer::SimFrame& f) {
  std::vector<float> z(f.truth.clean.PixelCount(), 0.0f);
  for (std::size_t i = 0; i < f.frame.points.size(); ++i)
    z[f.truth.points[i].pixel] = f.frame.points[i].z_m;
  return z;
}

}  // namespace

FrameWriter::FrameWriter(fs::path dir, FramesHeader header)
    : dir_(std::move(dir)), header_(std::move(header)) {}

void FrameWriter::Add(const renderer::SimFrame& f) {
  const renderer::DepthImage& clean = f.truth.clean;
  const int w = clean.width_px, h = clean.height_px;
  const int i = f.index;
  // the sensor data, then the ground truth beside it
  WriteFile(dir_ / FrameFileName("cloud", i, "pcd"), CloudPcd(f.frame.points));
  WriteFile(dir_ / FrameFileName("truth", i, "pcd"), TruthPcd(f.truth.points));
  WriteFile(dir_ / FrameFileName("depth", i, "png"),
            EncodePngGray16(w, h, DepthToMillimetres(MeasuredDepth(f))));
  WriteFile(dir_ / FrameFileName("truth_depth", i, "png"),
            EncodePngGray16(w, h, DepthToMillimetres(clean.z_m)));
  WriteFile(dir_ / FrameFileName("labels", i, "png"),
            EncodePngIndexed(w, h, f.truth.semantic, ClassPalette()));
  WriteFile(dir_ / FrameFileName("objects", i, "png"), EncodePngGray16(w, h, clean.object_id));
  const json entry = {
      {"index", i},
      {"timestamp", f.frame.timestamp_s},
      {"pose", MatrixJson(f.frame.T_world_device)},
      {"gravity",
       {f.frame.gravity_camera.x(), f.frame.gravity_camera.y(), f.frame.gravity_camera.z()}},
      {"display_rotation", static_cast<int>(f.frame.display_rotation)},
      {"points", f.frame.points.size()},
      {"cloud", FrameFileName("cloud", i, "pcd")},
      {"truth", FrameFileName("truth", i, "pcd")},
      {"depth", FrameFileName("depth", i, "png")},
      {"truth_depth", FrameFileName("truth_depth", i, "png")},
      {"labels", FrameFileName("labels", i, "png")},
      {"objects", FrameFileName("objects", i, "png")}};
  frames_json_ += (count_++ ? ",\n    " : "\n    ") + entry.dump();
}

void FrameWriter::Finish() {
  const renderer::SensorProfile& p = header_.profile;
  const json sensor = {{"profile", p.name},
                       {"intrinsics", eval::ToJson(p.intrinsics)},
                       {"min_range_m", p.min_range_m},
                       {"max_range_m", p.max_range_m}};
  // one frame per line keeps the file readable and diffable
  std::string text = "{\n  \"scene\": " + json(header_.scene).dump() +
                     ",\n  \"seed\": " + std::to_string(header_.seed) +
                     ",\n  \"noise\": " + (header_.noise ? "true" : "false") +
                     ",\n  \"sensor\": " + sensor.dump() + ",\n  \"frames\": [" + frames_json_ +
                     "\n  ]\n}\n";
  WriteFile(dir_ / "frames.json", text);
}

namespace {

using input::JsonIn;

[[noreturn]] void Bad(const fs::path& file, const std::string& field, const std::string& what) {
  throw InputError(input::FieldMessage(file, field, what));
}

core::Intrinsics ParseIntrinsics(const JsonIn& j) {
  core::Intrinsics K;
  const int max_side = input::kMaxImageSidePx;
  K.width_px = static_cast<int>(j.At("width_px").Integer(1, max_side));
  K.height_px = static_cast<int>(j.At("height_px").Integer(1, max_side));
  K.fx_px = j.At("fx_px").Number();
  K.fy_px = j.At("fy_px").Number();
  K.cx_px = j.At("cx_px").Number();
  K.cy_px = j.At("cy_px").Number();
  K.k1 = j.At("k1").Number();
  K.k2 = j.At("k2").Number();
  K.p1 = j.At("p1").Number();
  K.p2 = j.At("p2").Number();
  K.k3 = j.At("k3").Number();
  if (const std::string why = core::IntrinsicsProblem(K); !why.empty()) j.Fail(why);
  // at most the pixels the pipeline takes (core/input/input_limits.h)
  if (const std::string why = input::ImageSizeProblem(K.width_px, K.height_px); !why.empty())
    j.Fail(why);
  return K;
}

Eigen::Matrix4d ParsePose(const JsonIn& j) {
  if (j.Size() != 4) j.Fail("expected a 4 x 4 matrix");
  Eigen::Matrix4d T;
  for (std::size_t r = 0; r < 4; ++r) {
    const JsonIn row = j.At(r);
    if (row.Size() != 4) row.Fail("expected a row of 4 numbers");
    for (std::size_t c = 0; c < 4; ++c) T(r, c) = row.At(c).Number(1e9);
  }
  return T;
}

core::DisplayRotation ParseRotation(const JsonIn& j) {
  const auto deg = static_cast<int>(j.Integer(0, 270));
  if (deg != 0 && deg != 90 && deg != 180 && deg != 270)
    j.Fail("expected 0, 90, 180 or 270, got " + std::to_string(deg));
  return static_cast<core::DisplayRotation>(deg);
}

Eigen::Vector3d ParseGravity(const JsonIn& j) {
  if (j.Size() != 3) j.Fail("expected [gx, gy, gz]");
  const Eigen::Vector3d g(j.At(std::size_t{0}).Number(), j.At(1).Number(), j.At(2).Number());
  // the same rule as --gravity
  if (const std::string why = core::GravityProblem(g); !why.empty()) j.Fail(why);
  return g;
}

// A frame's file: a plain name inside the folder (never ../ or an absolute path).
fs::path FrameFile(const fs::path& dir, const JsonIn& j) {
  const std::string name = j.String();
  if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
    j.Fail("expected a file name inside the folder");
  return dir / name;
}

std::vector<core::PointXYZC> ReadCloud(const fs::path& path) {
  const PcdData pcd = ReadPcd(path);
  for (const char* f : {"x", "y", "z"})
    if (!pcd.Has(f)) Bad(path, f, "field missing");
  std::vector<core::PointXYZC> points(pcd.points);
  const bool has_c = pcd.Has("confidence");
  for (std::size_t i = 0; i < pcd.points; ++i)
    points[i] = {pcd.columns.at("x")[i], pcd.columns.at("y")[i], pcd.columns.at("z")[i],
                 has_c ? pcd.columns.at("confidence")[i] : 1.0f};
  return points;
}

std::vector<renderer::PointTruth> ReadTruth(const fs::path& path, std::size_t expected,
                                            std::size_t pixels) {
  const PcdData pcd = ReadPcd(path);
  for (const char* f : {"pixel", "object", "class", "walkable", "flying"})
    if (!pcd.Has(f)) Bad(path, f, "field missing");
  if (pcd.points != expected)
    Bad(path, "POINTS",
        std::to_string(pcd.points) + " points, its cloud has " + std::to_string(expected));
  std::vector<renderer::PointTruth> truth(pcd.points);
  const auto& pixel = pcd.columns.at("pixel");
  const auto& object = pcd.columns.at("object");
  const auto& cls = pcd.columns.at("class");
  for (std::size_t i = 0; i < pcd.points; ++i) {
    // every value an index the evaluation may use: a pixel of the image, a known class
    if (!(pixel[i] >= 0 && pixel[i] < static_cast<float>(pixels)))
      Bad(path, "pixel", "point " + std::to_string(i) + ": not a pixel of the image");
    if (!(cls[i] >= 0 && cls[i] < static_cast<float>(scenes::kClassCount)))
      Bad(path, "class",
          "point " + std::to_string(i) + ": not a class (0 to " +
              std::to_string(scenes::kClassCount - 1) + ")");
    if (!(object[i] >= 0 && object[i] <= 65535))
      Bad(path, "object", "point " + std::to_string(i) + ": not an object id");
    truth[i].pixel = static_cast<std::uint32_t>(pixel[i]);
    truth[i].object_id = static_cast<std::uint16_t>(object[i]);
    truth[i].semantic = static_cast<scenes::SemanticClass>(cls[i]);
    truth[i].walkable = pcd.columns.at("walkable")[i] != 0;
    truth[i].flying = pcd.columns.at("flying")[i] != 0;
  }
  return truth;
}

// Whether frame `i` names a truth file ("truth" absent or null: none). Frame 0 decides for the
// folder: every frame has a truth or none does, so that truths pair with frames one to one.
bool HasTruth(const JsonIn& frame, std::size_t i, const JsonIn& first) {
  const auto named = [](const JsonIn& f) { return f.Has("truth") && !f.value["truth"].is_null(); };
  const bool has = named(frame);
  if (has == named(first)) return has;
  const std::string rule = " (a truth for every frame or for none)";
  if (has)
    frame.At("truth").Fail("frame 0 has no truth, frame " + std::to_string(i) + " has" + rule);
  frame.FailMember("truth", "missing, frame 0 has one" + rule);
}

}  // namespace

FramesIndex ReadFramesIndex(const fs::path& dir, std::size_t max_frames) {
  const fs::path file = dir / "frames.json";
  if (!fs::is_regular_file(file))
    throw InputError(input::Printable(file.string(), 256) +
                     ": no such file (not a folder written by vwc render)");
  const input::JsonDocument read = input::ReadJsonDocument(file);
  const nlohmann::json document(read.value);
  const JsonIn j{document, file, read.text};
  FramesIndex out;
  out.header.scene = j.At("scene").String();
  // the scene's name as a scene file may give it (outputs are named after it)
  if (const std::string why = input::FileNameProblem(out.header.scene, input::kMaxNameChars);
      !why.empty())
    j.At("scene").Fail(why);
  out.header.seed = j.At("seed").Unsigned();
  out.header.profile.intrinsics = ParseIntrinsics(j.At("sensor").At("intrinsics"));
  const core::Intrinsics& K = out.header.profile.intrinsics;
  const JsonIn frames = j.At("frames");
  if (frames.Size() > input::kMaxFrames)
    frames.Fail("more than " + std::to_string(input::kMaxFrames) + " frames");
  const std::size_t count = max_frames > 0 ? std::min(max_frames, frames.Size()) : frames.Size();
  for (std::size_t i = 0; i < count; ++i) {
    const JsonIn fj = frames.At(i);
    core::SensorFrame f;
    f.intrinsics = K;
    // time runs forward from 0 without long gaps: the audio and the runtime's clock depend on it
    const JsonIn t = fj.At("timestamp");
    f.timestamp_s = t.Number(input::kMaxTimestampS);
    if (f.timestamp_s < 0) t.Fail("must be >= 0");
    if (!out.frames.empty() && !(f.timestamp_s > out.frames.back().timestamp_s))
      t.Fail("must be later than the frame before");
    if (!out.frames.empty() && f.timestamp_s - out.frames.back().timestamp_s > input::kMaxFrameGapS)
      t.Fail(input::ShortNumber(f.timestamp_s - out.frames.back().timestamp_s) +
             " s after the frame before; the limit is " + input::ShortNumber(input::kMaxFrameGapS) +
             " s");
    f.T_world_device = ParsePose(fj.At("pose"));
    f.gravity_camera = ParseGravity(fj.At("gravity"));
    f.display_rotation = ParseRotation(fj.At("display_rotation"));
    FrameFiles files{FrameFile(dir, fj.At("cloud")), std::nullopt};
    // ground truth is optional (a folder of real recordings has none), but all or nothing
    if (HasTruth(fj, i, frames.At(std::size_t{0}))) files.truth = FrameFile(dir, fj.At("truth"));
    out.frames.push_back(std::move(f));
    out.files.push_back(std::move(files));
  }
  return out;
}

core::SensorFrame LoadFrame(const FramesIndex& index, std::size_t i,
                            std::vector<renderer::PointTruth>* truth) {
  core::SensorFrame f = index.frames.at(i);
  const FrameFiles& files = index.files.at(i);
  f.points = ReadCloud(files.cloud);
  // the image the intrinsics ask for, bounded by the points that fill it
  const core::Intrinsics& K = f.intrinsics;
  if (const std::string why = input::ImageSizeProblem(K.width_px, K.height_px, f.points.size());
      !why.empty())
    Bad(files.cloud, "POINTS", why + " (frames.json sensor.intrinsics)");
  if (truth != nullptr && files.truth)
    *truth = ReadTruth(*files.truth, f.points.size(),
                       static_cast<std::size_t>(K.width_px) * K.height_px);
  return f;
}

FramesDir ReadFramesDir(const fs::path& dir) {
  const FramesIndex index = ReadFramesIndex(dir);
  FramesDir out;
  out.header = index.header;
  for (std::size_t i = 0; i < index.frames.size(); ++i) {
    std::vector<renderer::PointTruth> truth;
    out.frames.push_back(LoadFrame(index, i, &truth));
    if (index.files[i].truth) out.truth.push_back(std::move(truth));
  }
  return out;
}

}  // namespace vwc::sim
