#include "core/pipeline.h"

#include <chrono>

namespace vwc::core {

DeviceState DeviceStateOf(const SensorFrame& frame, const Eigen::Matrix3d& R_gl_camera) {
  DeviceState state;
  state.time_s = frame.timestamp_s;
  // the optical axis in the OpenGL world gives the heading of the tactile sector (§3.3.2)
  state.heading_deg = HeadingDeg(R_gl_camera * Eigen::Vector3d::UnitZ());
  // the device's rotation in the OpenGL world, translation removed (§3.3.2)
  state.T_gl_device.topLeftCorner<3, 3>() = R_gl_camera * RotationDeviceCamera().transpose();
  return state;
}

FrameResult RunPipeline(const SensorFrame& frame, const PipelineParams& params) {
  FrameResult result;
  // Ground Detection worker: floor and obstacles (§3.2)
  result.ground = DetectGround(frame, params.ground);
  // Warning worker: the Conservative Polar Histogram of the obstacles (§3.3.1)
  const auto start = std::chrono::steady_clock::now();
  result.cph = ComputePolarHistogram(result.ground.obstacles_gl, params.cph);
  result.cph_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  result.device = DeviceStateOf(frame, result.ground.R_gl_camera);
  return result;
}

}  // namespace vwc::core
