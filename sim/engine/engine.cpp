#include "sim/engine/engine.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <type_traits>

#include "core/input/input_limits.h"
#include "core/parameters.h"
#include "core/runtime.h"
#include "core/virtual_clock_runtime.h"
#include "core/warnings.h"
#include "eval/metrics.h"
#include "eval/runner.h"
#include "eval/true_polar_histogram.h"
#include "renderer/sensor_parameters.h"
#include "renderer/sensor_profile.h"
#include "renderer/simulator.h"
#include "scenes/scene_file.h"
#include "sim/audio/audio_sink.h"
#include "sim/io/atomic_output.h"
#include "sim/io/frame_source.h"
#include "sim/io/overlay.h"
#include "sim/io/png_io.h"

namespace vwc::sim::window {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr double kPeriodS = 0.2;            // 5 FPS (§3.1)
constexpr double kLiveDurationS = 3600;     // the live scene's duration: frames are made on demand
constexpr std::size_t kRecentFrames = 150;  // the timeline scrubs over the last 30 s of frames
constexpr std::size_t kMaxCloudPoints = 6000;      // the world view's cloud, a stride sample
constexpr std::size_t kMaxSceneTriangles = 40000;  // the world view's meshes
constexpr double kFrustumDepthM = 2.0;             // the view frustum drawn 2 m deep
constexpr double kObstacleColourRangeM = 3.0;      // red at the device, yellow from 3 m
constexpr double kFramesMarginM = 1.0;             // a frames folder's map: its path +- 1 m
constexpr const char* kNoWalkInFrames =
    "walk and record are off: a frames folder has no scene to walk through";

// --- the parameter table: the registry's window fields (core/parameters.h) ---------------------

// The names before issue 25 (the window's and scripts' "ground.line.canny_low") still work.
constexpr std::string_view kLegacyPrefix = "ground.";

// A registry parameter as the Controls panel lists it, with its values in `value` and `defaults`.
template <typename Root>
ParamValue ValueOf(const core::Param<Root>& p, const Root& value, const Root& defaults) {
  const core::ParamInfo& i = p.info;
  const std::string unit = i.unit.empty() ? "" : i.unit + ", ";
  return {i.name,
          p.get(value),
          p.get(defaults),
          i.min,
          i.max,
          i.type != core::ParamType::kReal,
          unit + i.comment + " (" + i.source + ")"};
}

template <typename Root>
std::vector<ParamValue> TableOf(const std::vector<core::Param<Root>>& table, const Root& value,
                                const Root& defaults) {
  std::vector<ParamValue> rows;
  for (const core::Param<Root>& p : table)
    if (p.info.window) rows.push_back(ValueOf(p, value, defaults));
  return rows;
}

// The window field `name` of a table (its legacy name too), or null.
template <typename Root>
const core::Param<Root>* WindowField(const std::vector<core::Param<Root>>& table,
                                     std::string_view name) {
  if (name.starts_with(kLegacyPrefix)) name.remove_prefix(kLegacyPrefix.size());
  const core::Param<Root>* p = core::FindParam(table, name);
  return p && p->info.window ? p : nullptr;
}

// Sets the window field `name` after core::ValueProblem: nullopt for an unknown name, else the
// refusal ("" when set).
template <typename Root>
std::optional<std::string> SetWindowField(const std::vector<core::Param<Root>>& table, Root& root,
                                          const std::string& name, double value) {
  const core::Param<Root>* p = WindowField(table, name);
  if (!p) return std::nullopt;
  return core::SetParam(table, root, p->info.name, value);
}

// `base` with the fields `names` taken from `overrides`.
renderer::SensorProfile WithFields(renderer::SensorProfile base,
                                   const renderer::SensorProfile& overrides,
                                   const std::vector<std::string>& names) {
  for (const std::string& name : names)
    if (const auto* p = core::FindParam(renderer::SensorParamTable(), name))
      p->set(base, p->get(overrides));
  return base;
}

// Why a profile cannot be rendered, or "": the checks of a profile file (renderer/
// sensor_profile.cpp) and of a camera on the command line (core::IntrinsicsProblem).
std::string SensorProblem(const renderer::SensorProfile& p) {
  if (const std::string why = core::IntrinsicsProblem(p.intrinsics); !why.empty())
    return "sensor.intrinsics: " + why + " (image " + std::to_string(p.intrinsics.width_px) + "x" +
           std::to_string(p.intrinsics.height_px) + ")";
  if (p.max_range_m <= p.min_range_m) return "sensor.max_range_m: must be larger than min_range_m";
  return "";
}

// --- pictures ---------------------------------------------------------------------------------

// The depth as grey: near bright, 5 m and beyond dark; no return black.
std::vector<std::uint8_t> DepthRgb(const core::OrganizedCloud& o) {
  std::vector<std::uint8_t> rgb(o.z_m.size() * 3, 0);
  for (std::size_t px = 0; px < o.z_m.size(); ++px) {
    const float z = o.z_m[px];
    if (!std::isfinite(z)) continue;
    const auto g = static_cast<std::uint8_t>(std::clamp(255.0 * (1.0 - z / 5.0), 30.0, 255.0));
    rgb[3 * px] = rgb[3 * px + 1] = rgb[3 * px + 2] = g;
  }
  return rgb;
}

// The true class of every returned pixel in the label palette (png_io's ClassPalette).
std::vector<std::uint8_t> TruthRgb(const core::OrganizedCloud& o,
                                   const std::vector<renderer::PointTruth>& truth) {
  std::vector<std::uint8_t> rgb(o.point.size() * 3, 0);
  const std::vector<Rgb>& palette = ClassPalette();
  for (std::size_t px = 0; px < o.point.size(); ++px) {
    const std::int32_t i = o.point[px];
    if (i < 0 || static_cast<std::size_t>(i) >= truth.size()) continue;
    const Rgb& c = palette[static_cast<std::size_t>(truth[i].semantic) % palette.size()];
    std::copy(c.begin(), c.end(), rgb.begin() + 3 * px);
  }
  return rgb;
}

Segment SegmentOf(const core::HoughLine& line, int rows) {
  return {static_cast<float>(line.XAtRow(0)), 0.0f, static_cast<float>(line.XAtRow(rows - 1)),
          static_cast<float>(rows - 1)};
}

// The labelled cloud in the world: floor green (§5.1), obstacles red, the more saturated the
// nearer (§4.3.1: "a hue of red, inversely depending on the distance"), here red to yellow.
std::vector<CloudPoint> CloudOf(const core::SensorFrame& frame,
                                const std::vector<core::PointLabel>& labels,
                                const Eigen::Isometry3d& T_world_camera) {
  std::vector<CloudPoint> cloud;
  const std::size_t n = frame.points.size();
  const std::size_t stride = std::max<std::size_t>(1, (n + kMaxCloudPoints - 1) / kMaxCloudPoints);
  const Eigen::Isometry3f T = T_world_camera.cast<float>();
  const Eigen::Vector3f origin = T.translation();
  for (std::size_t i = 0; i < n; i += stride) {
    const core::PointXYZC& p = frame.points[i];
    CloudPoint c;
    c.world_m = T * Eigen::Vector3f(p.x_m, p.y_m, p.z_m);
    if (labels[i] == core::PointLabel::kFloor) {
      c.colour = {40, 200, 40};
    } else {
      const double d = (c.world_m - origin).head<2>().norm();
      const double t = std::clamp(d / kObstacleColourRangeM, 0.0, 1.0);
      c.colour = {255, static_cast<std::uint8_t>(230 * t), 0};
    }
    cloud.push_back(c);
  }
  return cloud;
}

// The corners of the view 2 m ahead, in the world (pinhole, distortion left out).
std::array<Eigen::Vector3f, 4> FrustumOf(const core::Intrinsics& K,
                                         const Eigen::Isometry3d& T_world_camera) {
  const double us[4] = {0, static_cast<double>(K.width_px), static_cast<double>(K.width_px), 0};
  const double vs[4] = {0, 0, static_cast<double>(K.height_px), static_cast<double>(K.height_px)};
  std::array<Eigen::Vector3f, 4> corners;
  for (int j = 0; j < 4; ++j) {
    const Eigen::Vector3d ray((us[j] - K.cx_px) / K.fx_px, (vs[j] - K.cy_px) / K.fy_px, 1.0);
    corners[j] = (T_world_camera * (kFrustumDepthM * ray)).cast<float>();
  }
  return corners;
}

std::shared_ptr<const SceneGeometry> GeometryOf(const scenes::Scene& scene) {
  auto g = std::make_shared<SceneGeometry>();
  g->name = scene.name;
  g->source_file = scene.source_file;
  Eigen::Vector2f lo = Eigen::Vector2f::Constant(std::numeric_limits<float>::infinity());
  Eigen::Vector2f hi = -lo;
  for (const scenes::SceneObject& o : scene.objects) {
    if (!o.motion.IsStatic()) continue;  // drawn per frame (MovingTriangles)
    for (const Eigen::Vector3i& t : o.mesh.triangles) {
      if (g->triangles.size() >= kMaxSceneTriangles) break;
      SceneTriangle tri;
      for (int j = 0; j < 3; ++j) {
        tri.v[j] = o.mesh.vertices[t[j]];
        lo = lo.cwiseMin(tri.v[j].head<2>());
        hi = hi.cwiseMax(tri.v[j].head<2>());
      }
      tri.semantic = static_cast<std::uint8_t>(o.semantic);
      g->triangles.push_back(tri);
    }
  }
  if (g->triangles.empty()) lo = hi = Eigen::Vector2f::Zero();
  g->min_m = lo, g->max_m = hi;
  return g;
}

// The moving bodies at time t (their meshes are in the body frame).
std::vector<SceneTriangle> MovingTriangles(const scenes::Scene& scene, double t_s) {
  std::vector<SceneTriangle> out;
  for (const scenes::SceneObject& o : scene.objects) {
    if (o.motion.IsStatic()) continue;
    const Eigen::Isometry3f T = o.motion.PoseAt(t_s).cast<float>();
    for (const Eigen::Vector3i& t : o.mesh.triangles) {
      SceneTriangle tri;
      for (int j = 0; j < 3; ++j) tri.v[j] = T * o.mesh.vertices[t[j]];
      tri.semantic = static_cast<std::uint8_t>(o.semantic);
      out.push_back(tri);
    }
  }
  return out;
}

scenes::DeviceKeyframe KeyframeOf(const scenes::DevicePose& pose, double t_s) {
  scenes::DeviceKeyframe k;
  k.t_s = t_s;
  k.position_m = pose.position_world_m.head<2>();
  k.height_m = pose.position_world_m.z();
  k.yaw_deg = pose.yaw_deg, k.tilt_deg = pose.tilt_deg, k.roll_deg = pose.roll_deg;
  return k;
}

// A recorded frame as the simulator would have made it: its delivered pose taken as the true
// one (nothing else is known of it), its per-point truth when the folder has it.
renderer::SimFrame SimFrameOf(SourceFrame source, int index, double t_s) {
  renderer::SimFrame f;
  f.index = index;
  f.frame = std::move(source.frame);
  f.frame.timestamp_s = t_s;  // the folder loops: the device's clock keeps running
  f.truth.points = std::move(source.truth);
  const Eigen::Isometry3d T_world_device(f.frame.T_world_device);
  f.pose.T_world_device = T_world_device;
  f.pose.T_world_camera = T_world_device * Eigen::Isometry3d(core::RotationDeviceCamera());
  f.pose.position_world_m = T_world_device.translation();
  // how it is held: the optical axis's heading (yaw 0 looks along +y, §4.2.3) and its tilt
  const Eigen::Vector3d axis = f.pose.T_world_camera.linear().col(2);
  f.pose.yaw_deg = std::atan2(-axis.x(), axis.y()) * 180 / M_PI;
  f.pose.tilt_deg = std::asin(std::clamp(-axis.z(), -1.0, 1.0)) * 180 / M_PI;
  f.pose.display_rotation = f.frame.display_rotation;
  return f;
}

// A frames folder as a scene with nothing in it: its name, and a footprint around its path.
std::shared_ptr<const SceneGeometry> FramesGeometryOf(FrameSource& source) {
  auto g = std::make_shared<SceneGeometry>();
  g->name = source.Name() + " (frames)";
  Eigen::Vector2f lo = Eigen::Vector2f::Constant(std::numeric_limits<float>::infinity());
  Eigen::Vector2f hi = -lo;
  for (int i = 0; i < source.Count(); ++i) {
    const Eigen::Vector2f p = source.Frame(i).frame.T_world_device.block<2, 1>(0, 3).cast<float>();
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  if (source.Count() == 0) lo = hi = Eigen::Vector2f::Zero();
  g->min_m = lo - Eigen::Vector2f::Constant(kFramesMarginM);
  g->max_m = hi + Eigen::Vector2f::Constant(kFramesMarginM);
  return g;
}

// The walked pose `dt_s` later with the keys `in` held (panel 8).
scenes::DeviceKeyframe Walked(scenes::DeviceKeyframe k, const WalkInput& in, double dt_s) {
  const double yaw = k.yaw_deg * M_PI / 180;
  k.position_m += in.forward_m_s * dt_s * Eigen::Vector2d(-std::sin(yaw), std::cos(yaw));
  k.yaw_deg += in.turn_deg_s * dt_s;
  k.tilt_deg = std::clamp(k.tilt_deg + in.tilt_deg_s * dt_s, -89.0, 89.0);
  k.roll_deg = std::clamp(k.roll_deg + in.roll_deg_s * dt_s, -89.0, 89.0);
  k.t_s += dt_s;
  return k;
}

// The acoustic module's bursts of a frame, and live to the default output when there is one.
class BurstSink : public core::AudioSink {
 public:
  void Play(const core::SoundEvent& e, const core::DeviceState& d) override {
    events.push_back(e);
    if (live != nullptr && !muted) live->Play(e, d);
  }
  std::vector<core::SoundEvent> events;
  RadarSink* live = nullptr;  // the default output, or the test's loopback device
  bool muted = false;
};

std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

// --- what the panels show of a frame ----------------------------------------------------------

// Panel 1's pose: where the depth camera is, how it is held, and its view 2 m ahead.
void AddPose(FrameView& v, const scenes::DevicePose& pose, const core::Intrinsics& K) {
  v.position_m = pose.position_world_m;
  v.yaw_deg = pose.yaw_deg;
  v.tilt_deg = pose.tilt_deg;
  v.roll_deg = pose.roll_deg;
  v.frustum_m = FrustumOf(K, pose.T_world_camera);
}

// Panel 2: the image as the phone displays it, one picture per DeviceViewMode.
void AddImages(FrameView& v, const core::GroundDetectionResult& g,
               const std::vector<renderer::PointTruth>& point_truth,
               const eval::FrameTruth& truth) {
  const core::OrganizedCloud& o = g.organized;
  v.image_width_px = o.width_px;
  v.image_height_px = o.height_px;
  v.images[static_cast<int>(DeviceViewMode::kDepth)] = DepthRgb(o);
  v.images[static_cast<int>(DeviceViewMode::kLabels)] = OverlayRgb(g).rgb;
  v.images[static_cast<int>(DeviceViewMode::kTruth)] = TruthRgb(o, point_truth);
  std::vector<bool> floor_truth(truth.points.size());
  for (std::size_t k = 0; k < truth.points.size(); ++k)
    floor_truth[k] = truth.points[k].kind == eval::TruthKind::kFloor;
  v.images[static_cast<int>(DeviceViewMode::kError)] =
      ErrorOverlayRgb(o, g.labels, floor_truth).rgb;
}

// Panel 3: the v-disparity map, its Hough lines, the accepted and chosen ones, and the window.
void AddVDisparity(FrameView& v, const core::GroundDetectionResult& g) {
  const core::VDisparityMap& m = g.vdisparity;
  v.vd_rows = m.rows;
  v.vd_bins = m.bins;
  v.vd_rgb = VDisparityGreyRgb(m).rgb;
  if (m.rows <= 0) return;
  for (const core::HoughLine& l : g.line.lines) v.hough_lines.push_back(SegmentOf(l, m.rows));
  for (const core::HoughLine& l : g.line.accepted) v.accepted_lines.push_back(SegmentOf(l, m.rows));
  if (g.line.chosen) v.chosen_line = SegmentOf(*g.line.chosen, m.rows);
  const core::LineWindow& w = g.line.window;
  const auto bottom = static_cast<float>(m.rows - 1);
  v.window_min = {static_cast<float>(w.top_min), 0, static_cast<float>(w.bottom_min), bottom};
  v.window_max = {static_cast<float>(w.top_max), 0, static_cast<float>(w.bottom_max), bottom};
}

}  // namespace

// --- the parameter table, public ---------------------------------------------------------------

std::vector<ParamValue> ParamTable(const core::PipelineParams& params,
                                   const core::PipelineParams& defaults) {
  return TableOf(core::PipelineParamTable(), params, defaults);
}

std::optional<std::string> SetParamField(core::PipelineParams& params, const std::string& name,
                                         double value) {
  return SetWindowField(core::PipelineParamTable(), params, name, value);
}

std::vector<ParamValue> SensorParamTable(const renderer::SensorProfile& profile,
                                         const renderer::SensorProfile& defaults) {
  return TableOf(renderer::SensorParamTable(), profile, defaults);
}

std::optional<std::string> SetSensorField(renderer::SensorProfile& profile, const std::string& name,
                                          double value) {
  return SetWindowField(renderer::SensorParamTable(), profile, name, value);
}

const core::ParamInfo* FindWindowParam(const std::string& name) {
  if (const auto* p = WindowField(core::PipelineParamTable(), name)) return &p->info;
  if (const auto* p = WindowField(renderer::SensorParamTable(), name)) return &p->info;
  return nullptr;
}

std::uint64_t FrameHash(const core::SensorFrame& frame) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64-bit offset basis
  const auto add = [&h](const void* data, std::size_t bytes) {
    for (std::size_t i = 0; i < bytes; ++i)
      h = (h ^ static_cast<const unsigned char*>(data)[i]) * 1099511628211ull;  // FNV prime
  };
  add(frame.points.data(), frame.points.size() * sizeof(core::PointXYZC));
  add(frame.T_world_device.data(), sizeof(double) * 16);
  add(frame.gravity_camera.data(), sizeof(double) * 3);
  const core::Intrinsics& K = frame.intrinsics;
  for (double v : {double(K.width_px), double(K.height_px), K.fx_px, K.fy_px, K.cx_px, K.cy_px,
                   K.k1, K.k2, K.k3, K.p1, K.p2})
    add(&v, sizeof v);
  return h;
}

// --- the recorded walk ---------------------------------------------------------------------------

std::string WalkSceneYaml(const scenes::Scene& scene,
                          const std::vector<scenes::DeviceKeyframe>& keyframes, double period_s) {
  if (scene.source_file.empty())
    throw std::runtime_error("scene " + scene.name + " was not read from a file: nothing to copy");
  if (keyframes.empty()) throw std::runtime_error("no frames yet: nothing to record");
  YAML::Node root = YAML::LoadFile(scene.source_file);
  // the meshes stay where they are: their paths made absolute
  const fs::path dir = fs::absolute(fs::path(scene.source_file)).parent_path();
  for (YAML::Node object : root["objects"])
    if (object["mesh"] && object["mesh"]["file"])
      object["mesh"]["file"] = (dir / object["mesh"]["file"].as<std::string>()).string();
  root["name"] = scene.name + "_walk";
  root["description"] = "A walk recorded in `vwc sim` through " + scene.name + " (" +
                        std::to_string(keyframes.size()) + " frames at 5 FPS)";
  root["duration_s"] = YAML::Load(Number(keyframes.size() * period_s));
  // one keyframe per frame, at its capture time: the replay passes through every pose exactly
  YAML::Node trajectory;
  trajectory["orientation"] =
      scene.trajectory.orientation == scenes::HoldOrientation::kPortrait ? "portrait" : "landscape";
  for (const scenes::DeviceKeyframe& k : keyframes) {
    YAML::Node key(YAML::NodeType::Map);
    key.SetStyle(YAML::EmitterStyle::Flow);
    key["t_s"] = YAML::Load(Number(k.t_s));
    YAML::Node position(YAML::NodeType::Sequence);
    position.SetStyle(YAML::EmitterStyle::Flow);
    position.push_back(YAML::Load(Number(k.position_m.x())));
    position.push_back(YAML::Load(Number(k.position_m.y())));
    key["position_m"] = position;
    key["height_m"] = YAML::Load(Number(k.height_m));
    key["yaw_deg"] = YAML::Load(Number(k.yaw_deg));
    key["tilt_deg"] = YAML::Load(Number(k.tilt_deg));
    key["roll_deg"] = YAML::Load(Number(k.roll_deg));
    trajectory["keyframes"].push_back(key);
  }
  root["trajectory"] = trajectory;
  YAML::Emitter out;
  out << root;
  return std::string("# recorded by vwc sim; replay: vwc eval THIS_FILE\n") + out.c_str() + "\n";
}

// --- the device ---------------------------------------------------------------------------------

struct Engine::Device {
  std::shared_ptr<const scenes::Scene> scene;  // as loaded
  scenes::Scene live;  // the same, its trajectory one keyframe: the pose of the frame at hand
  renderer::SensorProfile base_profile;  // the scene's
  renderer::SensorProfile profile;       // with the fields set by hand
  int sensor_serial = -1;
  std::unique_ptr<renderer::Simulator> sim;
  eval::RayTable rays;
  std::shared_ptr<const SceneGeometry> geometry;
  core::PipelineParams defaults, params;
  core::MethodState method_state;  // what the method carries between frames (adaptive)
  std::unique_ptr<core::TactileWarning> tactile;
  BurstSink sink;
  std::unique_ptr<core::AcousticWarning> acoustic;
  std::unique_ptr<core::VirtualClockRuntime> runtime;
  std::unique_ptr<LiveSink> audio;
  std::string audio_line;
  bool audio_wanted = false;      // the last frame played sound live
  bool audio_failed = false;      // no output device: not tried again
  bool buzzing = false;           // the buzz follows the vibrator
  std::size_t changes_heard = 0;  // the tactile module's changes passed to the buzz
  // what the device was built with
  std::string scene_name, method, window_mode, timing;
  bool frames = false;  // playing the frames folder
  std::uint64_t seed = 0;
  bool noise = true;
  double volume = -1;
  // the run so far
  int next_index = 0;
  std::optional<scenes::DeviceKeyframe> walk;  // the walked pose, while walking
  WalkInput walk_input;                        // the keys of the previous frame
  std::vector<std::shared_ptr<const FrameView>> recent;
  std::vector<TimelineSample> timeline;
  std::vector<Eigen::Vector2f> path, warnings;
  bool was_vibrating = false;
  double work_s = 0;
};

Engine::Engine(EngineOptions options) : options_(std::move(options)) {
  if (options_.manual) options_.audio = false;
  controls_.scene = options_.scene;
  controls_.method = options_.method;
  controls_.window_mode = options_.window_mode;
  controls_.timing = options_.timing;
  controls_.seed = options_.seed;
  controls_.noise = options_.noise;
  // the scene or the folder is read here, so that a bad file fails the command before a window
  // opens
  if (!options_.frames_dir.empty()) {
    frames_ = OpenFramesDir(options_.frames_dir);
    if (frames_->Count() == 0)
      throw input::InputError(options_.frames_dir + "/frames.json: frames: no frames to play");
    frames_geometry_ = FramesGeometryOf(*frames_);
    scenes::Scene empty;
    empty.name = frames_geometry_->name;
    scene_ = frames_scene_ = std::make_shared<const scenes::Scene>(empty);
    controls_.frames = true;
  } else {
    scene_ = std::make_shared<const scenes::Scene>(scenes::LoadScene(options_.scene));
    base_profile_ = renderer::LoadSensorProfile(scene_->sensor);
  }
  if (!core::MethodFromName(options_.method))
    throw std::runtime_error("--method: unknown method " + options_.method);
  if (!core::TimingProfileByName(options_.timing))
    throw std::runtime_error("--timing: unknown profile " + options_.timing);
  auto empty = std::make_shared<Snapshot>();
  empty->scene = frames_geometry_ ? frames_geometry_ : GeometryOf(*scene_);
  empty->status.manual = options_.manual;
  latest_ = empty;
  thread_ = std::thread([this] { Run(); });
}

Engine::~Engine() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_cv_.notify_all();
  thread_.join();
}

std::shared_ptr<const Snapshot> Engine::Latest() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

// The device thread's pace: frame time t is due at wall_origin + (t - sim_origin) / speed.
struct Engine::Pace {
  Clock::time_point wall_origin = Clock::now();
  double sim_origin_s = 0;
  bool reset = true;  // take the pace from the next frame
  bool was_playing = false;
  double last_speed = -1;
};

void Engine::Run() {
  Pace pace;
  while (true) {
    Controls c;
    {
      std::unique_lock lock(mutex_);
      if (!WaitForFrame(lock, pace)) return;
      // the controls of this frame; a restart takes the pace from here
      c = controls_;
      controls_.restart = false;
      if (controls_.steps > 0) --controls_.steps;
      if (c.restart) pace.reset = true;
    }
    ProcessFrame(c);
    {
      std::lock_guard lock(mutex_);
      if (options_.manual && pending_ > 0) --pending_;
    }
    done_cv_.notify_all();
  }
}

bool Engine::WaitForFrame(std::unique_lock<std::mutex>& lock, Pace& pace) {
  for (;;) {
    if (stop_) return false;
    if (options_.manual) {
      // headless: a frame per frame asked for, unless paused (then only the steps)
      if (pending_ > 0 && (controls_.playing || controls_.steps > 0)) return true;
      if (pending_ > 0) {
        pending_ = 0;
        done_cv_.notify_all();
      }
      wake_cv_.wait(lock);
      continue;
    }
    if (controls_.restart) return true;
    if (controls_.steps > 0) return true;
    if (controls_.playing != pace.was_playing || controls_.speed != pace.last_speed)
      pace.reset = true;
    pace.was_playing = controls_.playing;
    pace.last_speed = controls_.speed;
    if (!controls_.playing) {
      wake_cv_.wait(lock);
      continue;
    }
    const double next_s = (device_ ? device_->next_index : 0) * kPeriodS;
    if (pace.reset) {
      pace.wall_origin = Clock::now();
      pace.sim_origin_s = next_s;
      pace.reset = false;
    }
    if (controls_.speed <= 0) return true;  // as fast as possible
    const auto due = pace.wall_origin +
                     std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                         (next_s - pace.sim_origin_s) / controls_.speed));
    const auto now = Clock::now();
    // more than half a second behind: the device cannot keep up, take the pace from here
    if (now - due > std::chrono::milliseconds(500)) pace.reset = true;
    if (now >= due) return true;
    wake_cv_.wait_until(lock, due);
  }
}

// One device frame, in the order of the thesis's runtime: the device as the controls ask, then
// the frame itself; an error is shown until the next scene opens.
void Engine::ProcessFrame(const Controls& c) {
  const Clock::time_point start = Clock::now();
  std::string message = c.message;
  try {
    // the device: its scene, sensor, warning modules, the method's parameters and the audio
    const bool restart = RebuildDevice(c);
    ConfigureSensor(c, restart);
    ConfigureWarnings(c, restart);
    ConfigureParams(c, restart);
    ConfigureAudio(c);
    // the frame: pose, sensor, pipeline, warnings, what the panels show, the run's history
    RunFrame(c);
  } catch (const std::exception& e) {
    // shown until the next scene opens
    message = e.what();
    std::lock_guard lock(mutex_);
    controls_.message = message;
  }
  if (device_) device_->work_s += std::chrono::duration<double>(Clock::now() - start).count();
  Controls shown = c;
  shown.message = message;
  Publish(shown);
}

bool Engine::RebuildDevice(const Controls& c) {
  // (re)build the device: the scene, its sensor, the renderer (its GL context on this thread)
  const bool restart =
      c.restart || !device_ || c.scene != device_->scene_name || c.frames != device_->frames;
  if (!restart) return false;
  auto d = std::make_unique<Device>();
  d->frames = c.frames;
  if (c.frames)
    d->scene = frames_scene_;
  else
    d->scene = c.scene == options_.scene && !device_
                   ? scene_
                   : std::make_shared<const scenes::Scene>(scenes::LoadScene(c.scene));
  d->scene_name = c.scene;
  d->live = *d->scene;
  d->live.duration_s = kLiveDurationS;
  // a frames folder: the camera its frames were taken with
  d->base_profile =
      c.frames ? renderer::Phab2ProProfile() : renderer::LoadSensorProfile(d->scene->sensor);
  if (c.frames) d->base_profile.intrinsics = frames_->Frame(0).frame.intrinsics;
  d->profile = d->base_profile;
  d->rays = eval::MakeRayTable(d->profile.intrinsics);
  d->geometry = c.frames ? frames_geometry_ : GeometryOf(*d->scene);
  // keep the audio device over a restart
  if (device_) {
    d->audio = std::move(device_->audio);
    d->audio_line = device_->audio_line;
    d->audio_failed = device_->audio_failed;
  }
  device_ = std::move(d);
  std::lock_guard lock(mutex_);
  scene_ = device_->scene;
  base_profile_ = device_->base_profile;
  history_.clear();
  return true;
}

void Engine::ConfigureSensor(const Controls& c, bool restart) {
  Device& d = *device_;
  if (d.frames ||
      !(restart || c.seed != d.seed || c.noise != d.noise || c.sensor_serial != d.sensor_serial))
    return;
  // the scene's profile with the fields set by hand (checked when set), and what depends on
  // its camera: the truth's ray table (the simulator is made anew below)
  d.profile = WithFields(d.base_profile, c.sensor_overrides, c.sensor_set_fields);
  d.rays = eval::MakeRayTable(d.profile.intrinsics);
  d.sensor_serial = c.sensor_serial;
  d.sim.reset();
  d.sim = std::make_unique<renderer::Simulator>(d.live, d.profile,
                                                renderer::SimulatorOptions{c.seed, c.noise});
  d.seed = c.seed;
  d.noise = c.noise;
}

void Engine::ConfigureWarnings(const Controls& c, bool restart) {
  Device& d = *device_;
  if (!restart && c.timing == d.timing) return;
  // the warning modules on the device's runtime with the timing profile (§3.4)
  d.tactile = std::make_unique<core::TactileWarning>();
  d.changes_heard = 0;
  d.acoustic = std::make_unique<core::AcousticWarning>(&d.sink);
  d.runtime = std::make_unique<core::VirtualClockRuntime>(
      std::vector<core::WarningModule*>{d.tactile.get(), d.acoustic.get()},
      *core::TimingProfileByName(c.timing), d.params.cph,
      d.frames ? core::PoseAt{}  // recorded frames: each keeps its capture pose
               : core::PoseAt([&d](double t_s) { return d.sim->ReportedDevicePose(t_s); }));
  d.timing = c.timing;
}

void Engine::ConfigureParams(const Controls& c, bool restart) {
  Device& d = *device_;
  // the method's parameters for this camera, then the fields set by hand
  if (restart || c.method != d.method || c.window_mode != d.window_mode) d.method_state.Reset();
  if (d.frames) {
    d.defaults = PipelineParamsFor(c.method, *frames_, c.window_mode);  // as `vwc run DIR`
  } else {
    d.defaults = {};
    d.defaults.ground.method = *core::MethodFromName(c.method);
    d.defaults.ground.line = eval::LineSearchFor(d.profile, d.defaults.ground.line);
    if (c.window_mode == "geometric") d.defaults.ground.line.mode = core::WindowMode::kGeometric;
    if (c.window_mode == "thesis") d.defaults.ground.line.mode = core::WindowMode::kThesis;
  }
  d.params = d.defaults;
  for (const std::string& name : c.set_fields)
    if (const auto* p = core::FindParam(core::PipelineParamTable(), name))
      p->set(d.params, p->get(c.overrides));
  d.method = c.method;
  d.window_mode = c.window_mode;
}

void Engine::ConfigureAudio(const Controls& c) {
  Device& d = *device_;
  // the live radar at real time only (the live sink maps simulated to wall time), opened again
  // when the clock resumes at 1x or the volume changes; tried once without a device
  const bool want_audio = options_.audio && c.playing && c.speed == 1;
  const bool resumed = want_audio && !d.audio_wanted;
  d.audio_wanted = want_audio;
  if (want_audio && (resumed || c.volume != d.volume) && !d.audio_failed) {
    try {
      d.audio.reset();
      AudioSinkParams ap;
      ap.sound.burst.peak *= c.volume;
      d.audio = std::make_unique<LiveSink>(ap);
      d.audio_line = "audio: HRTF radar on the default output (" +
                     std::to_string(d.audio->Info().rate_hz) + " Hz" +
                     (d.audio->Info().hrtf ? ", HRTF " + d.audio->Info().hrtf_name : "") + ")";
    } catch (const std::exception& e) {
      d.audio_line = std::string("no audio device: ") + e.what();
      d.audio_failed = true;
    }
    d.volume = c.volume;
  }
  if (!options_.audio) d.audio_line = "audio: off (headless)";
  d.sink.live = options_.sound != nullptr ? options_.sound : want_audio ? d.audio.get() : nullptr;
  if (options_.sound != nullptr) d.audio_line = "audio: to the loopback device (a test)";
  d.sink.muted = c.muted;
}

// What one device frame made: the sensor's frame and truth, the pipeline's result, its score.
struct Engine::DeviceFrame {
  int index = 0;
  double t_s = 0;
  renderer::SimFrame sim;
  eval::FrameTruth truth;
  core::FrameResult result;
  eval::FrameScore score;
  eval::ProtocolParams protocol;
};

void Engine::RunFrame(const Controls& c) {
  Device& d = *device_;
  DeviceFrame f;
  f.index = d.next_index;
  f.t_s = f.index * kPeriodS;
  // 1. where the phone is: the scene's trajectory, or the walk (the previous keys, one period)
  scenes::DeviceKeyframe pose = NextPose(c, f.t_s);
  // 2. what the phone delivers, and its truth (a frames folder: the next frame, round again
  // at its end; its points' truth when it has it, no true polar histogram: no clean depth)
  f.sim = d.frames ? SimFrameOf(frames_->Frame(f.index % frames_->Count()), f.index, f.t_s)
                   : d.sim->Frame(f.index);
  if (d.frames) pose = KeyframeOf(f.sim.pose, f.t_s);
  f.truth = eval::MakeFrameTruth(d.frames ? f.sim.frame : eval::TruePoseOf(f.sim), f.sim.truth,
                                 d.rays, d.profile.max_range_m, d.params.cph, f.protocol);
  // 3. the pipeline (§3.2, §3.3), scored
  f.result = core::RunPipeline(f.sim.frame, d.params, &d.method_state);
  f.score = eval::ScoreFrame(f.result, f.truth, d.params.cph, f.protocol);
  // 4. the device's runtime: the warnings given until the next frame comes (§3.4)
  RunWarnings(c, f);
  // 5. what the panels show of it, 6. the run's history
  Remember(ViewOf(f), f, pose);
}

scenes::DeviceKeyframe Engine::NextPose(const Controls& c, double t_s) {
  Device& d = *device_;
  const scenes::DeviceKeyframe scripted = KeyframeOf(d.scene->trajectory.At(t_s), t_s);
  if (!c.walking || d.frames) {
    // the scene's own trajectory, as renderer::Simulator plays the scene
    d.walk.reset();
    d.live.trajectory = d.scene->trajectory;
    return scripted;
  }
  // the previous frame's pose (this thread alone writes the history; the lock is for readers)
  std::optional<scenes::DeviceKeyframe> last;
  {
    std::lock_guard lock(mutex_);
    if (!history_.empty()) last = history_.back();
  }
  // the walk: from the last frame's pose (or the scene's at the start), then one period of the
  // previous frame's keys
  d.walk = d.walk ? Walked(*d.walk, d.walk_input, kPeriodS) : last.value_or(scripted);
  if (c.walk_height_m > 0) d.walk->height_m = std::clamp(c.walk_height_m, 0.3, 2.5);
  d.walk->t_s = t_s;
  const scenes::DeviceKeyframe pose = *d.walk;
  d.walk_input = c.walk;
  // the walk as the previous frame's pose, this one and the one the keys lead to, so that
  // the profile's pose latency and motion over the exposure see the phone move
  d.live.trajectory.keyframes.clear();
  if (last && last->t_s < t_s) d.live.trajectory.keyframes.push_back(*last);
  d.live.trajectory.keyframes.push_back(pose);
  d.live.trajectory.keyframes.push_back(Walked(pose, c.walk, kPeriodS));
  d.live.trajectory.walking = {};
  return pose;
}

void Engine::RunWarnings(const Controls& c, const DeviceFrame& f) {
  Device& d = *device_;
  d.sink.events.clear();
  d.runtime->Publish(f.t_s, f.sim.frame.points.size(), core::WarningInputOf(f.result),
                     f.sim.frame.has_pose);
  d.runtime->AdvanceTo(f.t_s + kPeriodS * 0.999);
  if (d.sink.live != nullptr) d.sink.live->MoveListener(f.result.device);
  // the vibrator heard, when asked for: the buzz follows the tactile module's changes
  const bool buzz = c.buzz && !c.muted && d.sink.live != nullptr;
  const std::vector<core::VibrationChange> changes = d.tactile->Changes();
  const bool was_on = d.changes_heard > 0 && changes[d.changes_heard - 1].on;
  if (buzz != d.buzzing && d.sink.live != nullptr) {
    d.sink.live->SetBuzz(f.t_s, buzz && was_on);
    d.buzzing = buzz;
  }
  if (buzz)
    for (std::size_t k = d.changes_heard; k < changes.size(); ++k)
      d.sink.live->SetBuzz(changes[k].time_s, changes[k].on);
  d.changes_heard = changes.size();
}

std::shared_ptr<const FrameView> Engine::ViewOf(const DeviceFrame& f) const {
  const Device& d = *device_;
  const core::FrameResult& r = f.result;
  auto v = std::make_shared<FrameView>();
  v->index = f.index;
  v->time_s = f.t_s;
  // panel 1: the pose, the view, the labelled cloud, the floor and the moving bodies
  AddPose(*v, f.sim.pose, d.profile.intrinsics);
  v->cloud = CloudOf(f.sim.frame, r.ground.labels, f.sim.pose.T_world_camera);
  if (!d.frames) v->moving = MovingTriangles(*d.scene, f.t_s);
  if (r.ground.plane.verdict == core::PlaneVerdict::kAccepted)
    v->floor_plane_z_m = f.sim.pose.position_world_m.z() - r.ground.plane.height_m;
  // panels 2 and 3: the device's images and the v-disparity map with its lines
  AddImages(*v, r.ground, f.sim.truth.points, f.truth);
  AddVDisparity(*v, r.ground);
  // panel 4: the polar histograms, the tactile sector and the radar's bursts
  v->cph_m = f.score.cph_m;
  v->true_m = f.truth.cph.nearest_m;
  v->heading_deg = r.device.heading_deg;
  v->tactile_half_width_deg = f.protocol.tactile.sector_half_width_deg;
  v->tactile_distance_m = f.protocol.tactile.distance_m;
  v->vibration = d.tactile->IsOn();
  for (const core::SoundEvent& e : d.sink.events)
    v->bursts.push_back({e.bin, e.start_s, e.duration_s, e.distance_m});
  // the frame's figures
  if (!f.sim.truth.points.empty()) v->floor_iou = eval::MetricsOf(f.score.counts).floor_iou;
  const double pixels =
      static_cast<double>(d.profile.intrinsics.width_px) * d.profile.intrinsics.height_px;
  v->valid_fraction = f.sim.frame.points.size() / pixels;
  v->times = r.ground.times;
  v->verdict = core::VerdictName(r.ground.plane.verdict);
  for (core::PointLabel l : r.ground.labels) {
    v->floor_points += l == core::PointLabel::kFloor;
    v->obstacle_points += l == core::PointLabel::kObstacle;
  }
  return v;
}

void Engine::Remember(std::shared_ptr<const FrameView> v, const DeviceFrame& f,
                      const scenes::DeviceKeyframe& pose) {
  Device& d = *device_;
  d.recent.push_back(v);
  if (d.recent.size() > kRecentFrames) d.recent.erase(d.recent.begin());
  d.timeline.push_back({f.t_s, v->floor_iou ? static_cast<float>(*v->floor_iou) : -1.0f,
                        static_cast<float>(v->valid_fraction),
                        static_cast<float>(v->times.total_ms), v->vibration,
                        static_cast<int>(v->bursts.size()), v->floor_points, v->obstacle_points,
                        FrameHash(f.sim.frame)});
  d.path.push_back(f.sim.pose.position_world_m.head<2>().cast<float>());
  if (v->vibration && !d.was_vibrating) d.warnings.push_back(d.path.back());
  d.was_vibrating = v->vibration;
  d.next_index = f.index + 1;
  std::lock_guard lock(mutex_);
  history_.push_back(pose);
}

void Engine::Publish(const Controls& c) {
  auto s = std::make_shared<Snapshot>();
  if (!device_) {
    // the device could not be built: the last snapshot with the message
    std::lock_guard lock(mutex_);
    *s = *latest_;
    s->status.message = c.message;
    latest_ = std::move(s);
    return;
  }
  const Device& d = *device_;
  s->scene = d.geometry;
  s->recent = d.recent;
  s->timeline = d.timeline;
  s->path_m = d.path;
  s->warnings_m = d.warnings;
  s->params = ParamTable(d.params, d.defaults);
  if (!d.frames)  // the sensor's fields change nothing in frames already taken
    for (ParamValue& p : SensorParamTable(d.profile, d.base_profile)) s->params.push_back(p);
  s->status = StatusOf(c);
  std::lock_guard lock(mutex_);
  latest_ = std::move(s);
}

EngineStatus Engine::StatusOf(const Controls& c) const {
  const Device& d = *device_;
  EngineStatus st;
  st.playing = c.playing;
  st.speed = c.speed;
  st.walking = c.walking;
  st.manual = options_.manual;
  st.frames = d.next_index;
  st.realtime_factor = d.work_s > 0 ? d.next_index * kPeriodS / d.work_s : 0;
  st.method = c.method;
  st.methods = core::MethodNames();
  st.window_mode = c.window_mode;
  st.timing = c.timing;
  st.seed = c.seed;
  st.noise = c.noise;
  st.audio = d.audio_line;
  st.muted = c.muted;
  st.volume = c.volume;
  st.buzz = c.buzz;
  st.walk_height_m =
      d.walk ? d.walk->height_m : (d.recent.empty() ? 0 : d.recent.back()->position_m.z());
  if (d.frames) st.no_walk = kNoWalkInFrames;
  st.message = c.message;
  return st;
}

// --- controls (UI thread: set under the lock, applied at the next frame) ------------------------

void Engine::SetPlaying(bool playing) {
  {
    std::lock_guard lock(mutex_);
    controls_.playing = playing;
  }
  wake_cv_.notify_all();
}

void Engine::SetSpeed(double speed) {
  {
    std::lock_guard lock(mutex_);
    controls_.speed = speed <= 0 ? 0 : std::clamp(speed, 0.1, 10.0);
  }
  wake_cv_.notify_all();
}

void Engine::StepFrame() {
  {
    std::lock_guard lock(mutex_);
    ++controls_.steps;
  }
  wake_cv_.notify_all();
}

void Engine::Restart() {
  {
    std::lock_guard lock(mutex_);
    controls_.restart = true;
  }
  wake_cv_.notify_all();
}

void Engine::AdvanceFrames(int frames) {
  std::unique_lock lock(mutex_);
  pending_ += frames;
  wake_cv_.notify_all();
  done_cv_.wait(lock, [this] { return pending_ <= 0 || stop_; });
}

std::vector<std::string> Engine::LibraryScenes() const {
  std::vector<std::string> names;
  for (const scenes::LibraryEntry& e : scenes::ListLibrary()) names.push_back(e.name);
  return names;
}

void Engine::OpenScene(const std::string& name_or_path) {
  // read here first: a bad file leaves the running scene as it is, with the message shown
  try {
    scenes::LoadScene(name_or_path);
  } catch (const std::exception& e) {
    std::lock_guard lock(mutex_);
    controls_.message = e.what();
    return;
  }
  {
    std::lock_guard lock(mutex_);
    controls_.scene = name_or_path;
    controls_.frames = false;
    controls_.restart = true;
    controls_.message.clear();
  }
  wake_cv_.notify_all();
}

#define VWC_CONTROL(member, value) \
  {                                \
    std::lock_guard lock(mutex_);  \
    controls_.member = value;      \
  }                                \
  wake_cv_.notify_all()

void Engine::SetMethod(const std::string& name) {
  if (!core::MethodFromName(name)) return;
  VWC_CONTROL(method, name);
}

void Engine::SetWindowMode(const std::string& name) { VWC_CONTROL(window_mode, name); }

void Engine::SetTiming(const std::string& name) {
  if (!core::TimingProfileByName(name)) return;
  VWC_CONTROL(timing, name);
}

void Engine::SetSeed(std::uint64_t seed) { VWC_CONTROL(seed, seed); }
void Engine::SetNoise(bool on) { VWC_CONTROL(noise, on); }
void Engine::SetBuzz(bool on) { VWC_CONTROL(buzz, on); }
void Engine::SetWalking(bool on) {
  {
    std::lock_guard lock(mutex_);
    if (on && controls_.frames) {
      controls_.message = kNoWalkInFrames;
      return;
    }
  }
  VWC_CONTROL(walking, on);
}
void Engine::SetWalkInput(const WalkInput& input) { VWC_CONTROL(walk, input); }
void Engine::SetWalkHeight(double height_m) { VWC_CONTROL(walk_height_m, height_m); }

#undef VWC_CONTROL

bool Engine::SetParam(const std::string& name, double value) {
  std::lock_guard lock(mutex_);
  const core::ParamInfo* info = FindWindowParam(name);
  if (!info) return false;
  auto remember = [info](std::vector<std::string>& fields) {
    if (std::find(fields.begin(), fields.end(), info->name) == fields.end())
      fields.push_back(info->name);
  };
  // a pipeline field: checked as a params file would check it, refused with one line on screen
  if (const auto why = SetParamField(controls_.overrides, name, value)) {
    if (why->empty())
      remember(controls_.set_fields);
    else
      controls_.message = *why;
    return true;
  }
  // a sensor field: checked as a profile file would be, and the simulator built again at the
  // next frame
  if (controls_.frames) {
    controls_.message = name + ": the sensor's fields change nothing in frames already taken";
    return true;
  }
  renderer::SensorProfile overrides = controls_.sensor_overrides;
  if (const std::string why = *SetSensorField(overrides, name, value); !why.empty()) {
    controls_.message = why;
    return true;
  }
  std::vector<std::string> fields = controls_.sensor_set_fields;
  remember(fields);
  if (const std::string why = SensorProblem(WithFields(base_profile_, overrides, fields));
      !why.empty()) {
    controls_.message = info->name + " " + Number(value) + " refused: " + why;
    return true;
  }
  controls_.sensor_overrides = overrides;
  controls_.sensor_set_fields = fields;
  ++controls_.sensor_serial;
  return true;
}

void Engine::ResetParams() {
  std::lock_guard lock(mutex_);
  controls_.set_fields.clear();
  controls_.overrides = {};
  controls_.sensor_set_fields.clear();
  controls_.sensor_overrides = {};
  ++controls_.sensor_serial;
}

void Engine::SetAudio(bool muted, double volume) {
  std::lock_guard lock(mutex_);
  controls_.muted = muted;
  controls_.volume = std::clamp(volume, 0.0, 2.0);
}

std::string Engine::RecordWalk(const std::string& path) {
  std::vector<scenes::DeviceKeyframe> keyframes;
  std::shared_ptr<const scenes::Scene> scene;
  {
    std::lock_guard lock(mutex_);
    if (controls_.frames) return kNoWalkInFrames;
    keyframes = history_;
    scene = scene_;
  }
  try {
    WriteFileAtomic(path, WalkSceneYaml(*scene, keyframes, kPeriodS));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string Engine::WritePng(const std::string& path, int width_px, int height_px,
                             const std::vector<std::uint8_t>& rgb) {
  try {
    WriteFileAtomic(path, EncodePngRgb(width_px, height_px, rgb));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string Engine::WriteText(const std::string& path, const std::string& text) {
  try {
    WriteFileAtomic(path, text);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace vwc::sim::window
