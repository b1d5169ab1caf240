#include "sim/io/frame_source.h"

#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <sstream>
#include <thread>

#include "core/input/input_checks.h"
#include "core/input/input_limits.h"
#include "eval/depth_png.h"
#include "renderer/sensor_profile.h"
#include "scenes/scene_file.h"
#include "sim/io/frame_io.h"
#include "sim/io/pcd_reader.h"

namespace vwc::sim {

namespace {

core::LineSearchParams ThesisWindow(const renderer::SensorProfile& profile) {
  core::LineSearchParams p;
  p.mode = core::WindowMode::kThesis;
  p.k = profile.hough_k;
  p.d_deg = profile.hough_d_deg;
  return p;
}

class SceneSource : public FrameSource {
 public:
  SceneSource(scenes::Scene scene, SceneSourceOptions options)
      : scene_(std::move(scene)),
        sim_(scene_, renderer::LoadSensorProfile(scene_, options.sensor),
             {options.seed, options.noise, 0.2, options.truth}),
        count_(options.max_frames > 0 ? std::min(options.max_frames, sim_.FrameCount())
                                      : sim_.FrameCount()) {}
  std::string Name() const override { return scene_.name; }
  int Count() const override { return count_; }
  const scenes::Scene* SourceScene() const override { return &scene_; }
  SourceFrame Frame(int index) override {
    renderer::SimFrame f = sim_.Frame(index);
    return {index, std::move(f.frame), std::move(f.truth.points)};
  }
  core::LineSearchParams LineSearch() const override { return ThesisWindow(sim_.Profile()); }
  core::PoseAt NewestPose() const override {
    // as Tango reports it: the profile's pose errors and latency (renderer::PoseNoiseParams)
    return [this](double t_s) { return sim_.ReportedDevicePose(t_s); };
  }

 private:
  scenes::Scene scene_;
  renderer::Simulator sim_;
  int count_;
};

// A folder's frames, each read when it is played (never the whole folder at once).
class DirSource : public FrameSource {
 public:
  explicit DirSource(FramesIndex index) : index_(std::move(index)) {}
  std::string Name() const override { return index_.header.scene; }
  int Count() const override { return static_cast<int>(index_.frames.size()); }
  SourceFrame Frame(int index) override {
    SourceFrame f{index, {}, {}};
    f.frame = LoadFrame(index_, static_cast<std::size_t>(index), &f.truth);
    return f;
  }
  core::LineSearchParams LineSearch() const override {
    // a folder from the simulated phab2pro uses its calibration; any other camera is geometric
    if (index_.header.profile.name == "phab2pro")
      return ThesisWindow(renderer::LoadSensorProfile("phab2pro"));
    core::LineSearchParams p;
    p.mode = core::WindowMode::kGeometric;
    return p;
  }

 private:
  FramesIndex index_;
};

class CloudSource : public FrameSource {
 public:
  CloudSource(std::string name, core::SensorFrame frame)
      : name_(std::move(name)), frame_(std::move(frame)) {}
  std::string Name() const override { return name_; }
  int Count() const override { return 1; }
  SourceFrame Frame(int) override { return {0, frame_, {}}; }
  core::LineSearchParams LineSearch() const override {
    core::LineSearchParams p;
    p.mode = core::WindowMode::kGeometric;  // no calibrated k, d for another camera
    return p;
  }

 private:
  std::string name_;
  core::SensorFrame frame_;
};

// The camera with its image size known: every value checked (core::IntrinsicsProblem).
core::Intrinsics Checked(const core::Intrinsics& K, const std::string& field) {
  if (const std::string why = core::IntrinsicsProblem(K); !why.empty())
    throw InputError(field + ": " + why + " (image " + std::to_string(K.width_px) + "x" +
                     std::to_string(K.height_px) + ")");
  return K;
}

}  // namespace

void ForEachFrame(FrameSource& source, const std::function<void(SourceFrame&)>& use, int ahead) {
  const int n = source.Count();
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<SourceFrame> ready;
  std::exception_ptr failure;
  bool stop = false, done = false;
  // the producer: renders frames in order, never more than `ahead` waiting
  std::thread producer([&] {
    try {
      for (int i = 0; i < n; ++i) {
        SourceFrame f = source.Frame(i);
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return stop || static_cast<int>(ready.size()) < ahead; });
        if (stop) return;
        ready.push_back(std::move(f));
        changed.notify_all();
      }
    } catch (...) {
      std::lock_guard lock(mutex);
      failure = std::current_exception();
    }
    std::lock_guard lock(mutex);
    done = true;
    changed.notify_all();
  });
  // the consumer: every frame in order, then the producer is joined whatever happens
  auto finish = [&] {
    {
      std::lock_guard lock(mutex);
      stop = true;
    }
    changed.notify_all();
    producer.join();
  };
  try {
    for (int i = 0; i < n; ++i) {
      std::unique_lock lock(mutex);
      changed.wait(lock, [&] { return !ready.empty() || done; });
      if (ready.empty()) break;  // the producer failed
      SourceFrame f = std::move(ready.front());
      ready.pop_front();
      changed.notify_all();
      lock.unlock();
      use(f);
    }
  } catch (...) {
    finish();
    throw;
  }
  finish();
  if (failure) std::rethrow_exception(failure);
}

std::unique_ptr<FrameSource> OpenScene(const std::string& name_or_path,
                                       SceneSourceOptions options) {
  return std::make_unique<SceneSource>(scenes::LoadScene(name_or_path), options);
}

std::unique_ptr<FrameSource> OpenFramesDir(const std::filesystem::path& dir, int max_frames) {
  // only the frames asked for, each read when it is played
  return std::make_unique<DirSource>(
      ReadFramesIndex(dir, max_frames > 0 ? static_cast<std::size_t>(max_frames) : 0));
}

std::unique_ptr<FrameSource> OpenSceneOrFrames(const std::string& source,
                                               SceneSourceOptions options) {
  if (std::filesystem::is_directory(source)) return OpenFramesDir(source, options.max_frames);
  return OpenScene(source, options);
}

core::PipelineParams PipelineParamsFor(const std::string& method, const FrameSource& source,
                                       const std::string& window) {
  const std::optional<core::Method> m = core::MethodFromName(method);
  if (!m) throw InputError("--method: unknown method " + method);
  core::PipelineParams p;
  p.ground.method = *m;
  // the line search the source's camera calls for, unless the window is chosen
  p.ground.line = source.LineSearch();
  if (window == "geometric") p.ground.line.mode = core::WindowMode::kGeometric;
  if (window == "thesis") p.ground.line.mode = core::WindowMode::kThesis;
  return p;
}

core::Intrinsics ParseIntrinsicsOption(const std::string& text) {
  const std::vector<double> v = input::ParseDoubleList(text, "--intrinsics", {4, 9});
  if (!(v[0] > 0) || !(v[1] > 0)) throw InputError("--intrinsics: focal lengths must be positive");
  if (!(v[2] > 0) || !(v[3] > 0))
    throw InputError("--intrinsics: the principal point must lie inside the image");
  core::Intrinsics K;
  K.fx_px = v[0], K.fy_px = v[1], K.cx_px = v[2], K.cy_px = v[3];
  K.k1 = K.k2 = K.p1 = K.p2 = K.k3 = 0;
  if (v.size() == 9) K.k1 = v[4], K.k2 = v[5], K.p1 = v[6], K.p2 = v[7], K.k3 = v[8];
  // the rest once the image size is known (OpenCloud, OpenDepthPng); the size is a stand-in
  K.width_px = K.height_px = input::kMaxImageSidePx;
  Checked(K, "--intrinsics");
  return K;
}

Eigen::Vector3d ParseGravityOption(const std::string& text) {
  const std::vector<double> v = input::ParseDoubleList(text, "--gravity", {3});
  const Eigen::Vector3d g(v[0], v[1], v[2]);
  if (const std::string why = core::GravityProblem(g); !why.empty())
    throw InputError("--gravity: " + why);
  return g;
}

std::unique_ptr<FrameSource> OpenCloud(const std::filesystem::path& pcd, core::Intrinsics K,
                                       const Eigen::Vector3d& gravity_camera,
                                       const std::string& size) {
  const PcdData data = ReadPcd(pcd);
  for (const char* f : {"x", "y", "z"})
    if (!data.Has(f)) throw InputError(pcd.string() + ": field " + f + " missing");
  core::SensorFrame frame;
  frame.has_pose = false;
  frame.gravity_camera = gravity_camera;
  frame.display_rotation = core::DisplayRotation::kRot0;  // a recording is upright as stored
  // the image: an organized cloud's own grid wins, else the requested or implied size
  if (data.Organized()) {
    K.width_px = static_cast<int>(data.width), K.height_px = static_cast<int>(data.height);
    frame.grid_width_px = K.width_px, frame.grid_height_px = K.height_px;
  } else if (!size.empty()) {
    const input::ImageSize wh = input::ParseImageSize(size, "--size");
    K.width_px = wh.width_px, K.height_px = wh.height_px;
  } else {
    K.width_px = static_cast<int>(std::ceil(2 * K.cx_px));
    K.height_px = static_cast<int>(std::ceil(2 * K.cy_px));
  }
  frame.intrinsics = Checked(K, "--intrinsics");
  // an unorganized cloud fills at most a bounded image (an organized one is its own grid)
  const std::optional<std::size_t> points =
      data.Organized() ? std::nullopt : std::optional<std::size_t>(data.points);
  if (const std::string why = input::ImageSizeProblem(K.width_px, K.height_px, points);
      !why.empty())
    throw InputError((data.Organized() ? input::Printable(pcd.string(), 256) + ": WIDTH x HEIGHT: "
                      : size.empty()   ? std::string("--intrinsics: ")
                                       : std::string("--size: ")) +
                     why);
  frame.points.resize(data.points);
  const auto& x = data.columns.at("x");
  const auto& y = data.columns.at("y");
  const auto& z = data.columns.at("z");
  for (std::size_t i = 0; i < data.points; ++i) frame.points[i] = {x[i], y[i], z[i], 1.0f};
  return std::make_unique<CloudSource>(pcd.stem().string(), std::move(frame));
}

std::unique_ptr<FrameSource> OpenDepthPng(const std::filesystem::path& png, double depth_scale,
                                          core::Intrinsics K,
                                          const Eigen::Vector3d& gravity_camera) {
  if (!std::isfinite(depth_scale) || !(depth_scale > 0))
    throw InputError("--depth-scale: must be a positive number of stored units per metre");
  // the stored image sets the size; 0 is no reading
  eval::Gray16Image image;
  try {
    image = eval::ReadGray16Png(png);
  } catch (const std::runtime_error& e) {
    throw InputError(e.what());
  }
  K.width_px = image.width_px, K.height_px = image.height_px;
  Checked(K, "--intrinsics");
  const eval::DepthGrid grid = eval::DepthGridOf(image, K, 1.0 / depth_scale);
  return std::make_unique<CloudSource>(png.stem().string(),
                                       eval::FrameOfDepthGrid(grid, gravity_camera));
}

core::SensorFrame RecordingFrame(const eval::RealRecording& r) {
  const std::string where = r.file.string() + " (recording " + r.name + "): ";
  const int w = r.intrinsics.width_px, h = r.intrinsics.height_px;
  const std::string size = std::to_string(w) + "x" + std::to_string(h);
  core::SensorFrame frame =
      r.IsPng() ? OpenDepthPng(r.file, r.depth_scale, r.intrinsics, r.gravity_down)->Frame(0).frame
                : OpenCloud(r.file, r.intrinsics, r.gravity_down, size)->Frame(0).frame;
  // the image must be the manifest's: an organized PCD or a PNG brings its own size
  const int fw = frame.grid_width_px > 0 ? frame.grid_width_px : frame.intrinsics.width_px;
  const int fh = frame.grid_height_px > 0 ? frame.grid_height_px : frame.intrinsics.height_px;
  if (fw != w || fh != h)
    throw InputError(where + "the image is " + std::to_string(fw) + "x" + std::to_string(fh) +
                     ", the manifest's width x height " + size);
  return frame;
}

}  // namespace vwc::sim
