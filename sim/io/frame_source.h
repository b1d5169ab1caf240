// Where frames come from: a scene played through the simulated sensor, a folder written by
// `vwc render`, or a single PCD of another depth camera.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/ground_detection.h"
#include "core/pipeline.h"
#include "core/sensor_frame.h"
#include "core/virtual_clock_runtime.h"
#include "eval/real_recordings.h"
#include "renderer/simulator.h"
#include "renderer/tof_model.h"
#include "scenes/scene.h"

namespace vwc::sim {

struct SourceFrame {
  int index = 0;
  core::SensorFrame frame;
  std::vector<renderer::PointTruth> truth;  // empty where no ground truth is known
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual std::string Name() const = 0;
  virtual int Count() const = 0;
  virtual SourceFrame Frame(int index) = 0;
  // The line search this source's camera calls for: the profile's k, d (thesis mode) or the
  // geometric window for a camera without a calibration.
  virtual core::LineSearchParams LineSearch() const = 0;
  // The device's newest pose at any time (§4.3.5), for the virtual-clock runtime: a scene's
  // trajectory; empty for recorded frames (the runtime then keeps each frame's capture pose).
  virtual core::PoseAt NewestPose() const { return {}; }
  // The scene the frames are rendered from; null for recorded frames.
  virtual const scenes::Scene* SourceScene() const { return nullptr; }
};

struct SceneSourceOptions {
  std::uint64_t seed = 1;
  bool noise = true;
  int max_frames = 0;  // 0: the whole scene
  bool truth = true;   // off: frames come without ground truth (nothing to score)
  std::string sensor;  // a sensor profile instead of the scene's (`--sensor`); empty: the scene's
};

// Calls `use` on every frame of the source in order, while one producer thread renders the next
// frames (up to `ahead`): the simulated sensor and the pipeline overlap on two cores. The source
// is only touched by the producer thread (its GL context is made current there).
void ForEachFrame(FrameSource& source, const std::function<void(SourceFrame&)>& use, int ahead = 2);

// A library name or scene file played through the simulated sensor.
std::unique_ptr<FrameSource> OpenScene(const std::string& name_or_path, SceneSourceOptions options);

// A folder written by `vwc render`.
std::unique_ptr<FrameSource> OpenFramesDir(const std::filesystem::path& dir, int max_frames = 0);

// `source` as `vwc run` and `vwc audio` take it: a folder written by `vwc render`, else a library
// name or scene file (options.max_frames caps either).
std::unique_ptr<FrameSource> OpenSceneOrFrames(const std::string& source,
                                               SceneSourceOptions options);

// The pipeline parameters for `method` (combined, vdisparity or ransac) on this source's camera:
// its line search, the mode replaced by `window` (thesis | geometric) unless that is empty.
// Throws InputError naming an unknown method.
core::PipelineParams PipelineParamsFor(const std::string& method, const FrameSource& source,
                                       const std::string& window = "");

// "fx,fy,cx,cy[,k1,k2,p1,p2,k3]" -> intrinsics. Throws InputError naming the option.
core::Intrinsics ParseIntrinsicsOption(const std::string& text);
// "gx,gy,gz" -> gravity in the camera frame (pointing down, any non-zero length).
Eigen::Vector3d ParseGravityOption(const std::string& text);

// A PCD from any depth camera: organized clouds keep their grid, unorganized ones are organized
// by the intrinsics (image size from `size` "WxH", else about twice the principal point).
std::unique_ptr<FrameSource> OpenCloud(const std::filesystem::path& pcd,
                                       core::Intrinsics intrinsics,
                                       const Eigen::Vector3d& gravity_camera,
                                       const std::string& size = "");

// A 16-bit grey depth PNG from any depth camera (metres = value / depth_scale, 0 = no reading;
// TUM RGB-D: 5000), back-projected through the intrinsics (image size: the PNG's) into an
// organized frame. Throws InputError naming the file or option.
std::unique_ptr<FrameSource> OpenDepthPng(const std::filesystem::path& png, double depth_scale,
                                          core::Intrinsics intrinsics,
                                          const Eigen::Vector3d& gravity_camera);

// The frame of a manifest's recording (eval/real_recordings.h): its PCD or depth PNG with the
// manifest's intrinsics and gravity. Throws InputError naming the file and the recording when the
// image is not the manifest's width x height.
core::SensorFrame RecordingFrame(const eval::RealRecording& recording);

}  // namespace vwc::sim
