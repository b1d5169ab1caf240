#include "sim/frame_io.h"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "eval/params_json.h"
#include "sim/atomic_output.h"
#include "sim/pcd_reader.h"
#include "sim/pcd_writer.h"
#include "sim/png_io.h"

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

[[noreturn]] void Bad(const fs::path& file, const std::string& field, const std::string& what) {
  throw InputError(file.string() + ": " + field + ": " + what);
}

const json& Field(const json& j, const char* key, const fs::path& file, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) Bad(file, where + key, "missing");
  return j.at(key);
}

double Number(const json& j, const char* key, const fs::path& file, const std::string& where) {
  const json& v = Field(j, key, file, where);
  if (!v.is_number()) Bad(file, where + key, "expected a number");
  return v.get<double>();
}

core::Intrinsics ParseIntrinsics(const json& j, const fs::path& file) {
  const std::string w = "sensor.intrinsics.";
  core::Intrinsics K;
  K.width_px = static_cast<int>(Number(j, "width_px", file, w));
  K.height_px = static_cast<int>(Number(j, "height_px", file, w));
  K.fx_px = Number(j, "fx_px", file, w);
  K.fy_px = Number(j, "fy_px", file, w);
  K.cx_px = Number(j, "cx_px", file, w);
  K.cy_px = Number(j, "cy_px", file, w);
  K.k1 = Number(j, "k1", file, w);
  K.k2 = Number(j, "k2", file, w);
  K.p1 = Number(j, "p1", file, w);
  K.p2 = Number(j, "p2", file, w);
  K.k3 = Number(j, "k3", file, w);
  if (K.width_px <= 0 || K.height_px <= 0 || !(K.fx_px > 0) || !(K.fy_px > 0))
    Bad(file, "sensor.intrinsics", "image size and focal lengths must be positive");
  return K;
}

Eigen::Matrix4d ParsePose(const json& j, const fs::path& file, const std::string& where) {
  if (!j.is_array() || j.size() != 4) Bad(file, where, "expected a 4 x 4 matrix");
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r) {
    if (!j[r].is_array() || j[r].size() != 4) Bad(file, where, "expected a 4 x 4 matrix");
    for (int c = 0; c < 4; ++c) {
      if (!j[r][c].is_number()) Bad(file, where, "expected numbers");
      T(r, c) = j[r][c].get<double>();
    }
  }
  return T;
}

core::DisplayRotation ParseRotation(const json& j, const fs::path& file, const std::string& where) {
  if (!j.is_number_integer()) Bad(file, where, "expected 0, 90, 180 or 270");
  const int deg = j.get<int>();
  if (deg != 0 && deg != 90 && deg != 180 && deg != 270)
    Bad(file, where, "expected 0, 90, 180 or 270, got " + std::to_string(deg));
  return static_cast<core::DisplayRotation>(deg);
}

std::vector<core::PointXYZC> ReadCloud(const fs::path& path) {
  const PcdData pcd = ReadPcd(path);
  for (const char* f : {"x", "y", "z"})
    if (!pcd.Has(f)) throw InputError(path.string() + ": field " + f + " missing");
  std::vector<core::PointXYZC> points(pcd.points);
  const bool has_c = pcd.Has("confidence");
  for (std::size_t i = 0; i < pcd.points; ++i)
    points[i] = {pcd.columns.at("x")[i], pcd.columns.at("y")[i], pcd.columns.at("z")[i],
                 has_c ? pcd.columns.at("confidence")[i] : 1.0f};
  return points;
}

std::vector<renderer::PointTruth> ReadTruth(const fs::path& path, std::size_t expected) {
  const PcdData pcd = ReadPcd(path);
  for (const char* f : {"pixel", "object", "class", "walkable", "flying"})
    if (!pcd.Has(f)) throw InputError(path.string() + ": field " + f + " missing");
  if (pcd.points != expected)
    throw InputError(path.string() + ": " + std::to_string(pcd.points) + " points, its cloud has " +
                     std::to_string(expected));
  std::vector<renderer::PointTruth> truth(pcd.points);
  for (std::size_t i = 0; i < pcd.points; ++i) {
    truth[i].pixel = static_cast<std::uint32_t>(pcd.columns.at("pixel")[i]);
    truth[i].object_id = static_cast<std::uint16_t>(pcd.columns.at("object")[i]);
    truth[i].semantic = static_cast<scenes::SemanticClass>(pcd.columns.at("class")[i]);
    truth[i].walkable = pcd.columns.at("walkable")[i] != 0;
    truth[i].flying = pcd.columns.at("flying")[i] != 0;
  }
  return truth;
}

}  // namespace

FramesDir ReadFramesDir(const fs::path& dir) {
  const fs::path file = dir / "frames.json";
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": no such file (not a folder written by vwc render)");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(file.string() + ": not valid JSON: " + e.what());
  }
  FramesDir out;
  const json& scene = Field(j, "scene", file, "");
  if (!scene.is_string()) Bad(file, "scene", "expected a string");
  out.header.scene = scene.get<std::string>();
  out.header.seed = static_cast<std::uint64_t>(Number(j, "seed", file, ""));
  const json& sensor = Field(j, "sensor", file, "");
  out.header.profile.intrinsics =
      ParseIntrinsics(Field(sensor, "intrinsics", file, "sensor."), file);
  const json& frames = Field(j, "frames", file, "");
  if (!frames.is_array()) Bad(file, "frames", "expected a list");
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const json& fj = frames[i];
    const std::string where = "frames[" + std::to_string(i) + "].";
    core::SensorFrame f;
    f.intrinsics = out.header.profile.intrinsics;
    f.timestamp_s = Number(fj, "timestamp", file, where);
    f.T_world_device = ParsePose(Field(fj, "pose", file, where), file, where + "pose");
    const json& g = Field(fj, "gravity", file, where);
    if (!g.is_array() || g.size() != 3 || !g[0].is_number() || !g[1].is_number() ||
        !g[2].is_number())
      Bad(file, where + "gravity", "expected [gx, gy, gz]");
    f.gravity_camera = {g[0].get<double>(), g[1].get<double>(), g[2].get<double>()};
    f.display_rotation =
        ParseRotation(Field(fj, "display_rotation", file, where), file, where + "display_rotation");
    const json& cloud = Field(fj, "cloud", file, where);
    if (!cloud.is_string()) Bad(file, where + "cloud", "expected a file name");
    f.points = ReadCloud(dir / cloud.get<std::string>());
    // ground truth is optional: a folder of real recordings has none
    if (fj.contains("truth") && fj["truth"].is_string())
      out.truth.push_back(ReadTruth(dir / fj["truth"].get<std::string>(), f.points.size()));
    out.frames.push_back(std::move(f));
  }
  return out;
}

}  // namespace vwc::sim
