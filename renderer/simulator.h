// The simulated phone: a scene played at 5 FPS through the renderer and the ToF model.
#pragma once

#include <cstdint>
#include <future>
#include <memory>

#include "core/sensor_frame.h"
#include "renderer/sensor_profile.h"
#include "renderer/tof_model.h"
#include "scenes/scene.h"

namespace vwc::renderer {

struct SimulatorOptions {
  std::uint64_t seed = 1;  // all noise comes from this seed
  bool noise = true;       // off: clean depth (range limits and specular holes still apply)
  double period_s = 0.2;   // 5 FPS (§3.1)
  bool truth = true;       // off: SimFrame::truth stays empty (nothing to score, e.g. vwc audio)
};

struct SimFrame {
  int index = 0;
  core::SensorFrame frame;  // the pipeline's input contract
  GroundTruth truth;
  scenes::DevicePose pose;
};

class GlRenderer;

class Simulator {
 public:
  // The GL renderer starts on a second thread while the sensor model builds its tables.
  Simulator(const scenes::Scene& scene, const SensorProfile& profile, SimulatorOptions options);
  ~Simulator();

  int FrameCount() const;
  SimFrame Frame(int index);
  // The device pose (T_world_device) as Tango reports it at time t: the trajectory's pose
  // latency_s old, with the pose errors of the profile (PoseNoiseParams) when they are on. The
  // warning worker's "newest pose" (§4.3.5).
  Eigen::Matrix4d ReportedDevicePose(double t_s) const;
  const SensorProfile& Profile() const { return profile_; }
  const scenes::Scene& Scene() const { return scene_; }

 private:
  const scenes::Scene& scene_;
  SensorProfile profile_;
  SimulatorOptions options_;
  ToFModel tof_;
  std::unique_ptr<GlRenderer> renderer_;
  // per frame, the pose error of the delivered pose: tilt about world x, y and yaw about z, rad
  std::vector<Eigen::Vector3d> pose_error_rad_;

  Eigen::Vector3d PoseErrorAt(double t_s) const;

  Simulator(const scenes::Scene& scene, const SensorProfile& profile, SimulatorOptions options,
            std::future<std::unique_ptr<GlRenderer>> renderer);
};

}  // namespace vwc::renderer
