#include "core/pipeline.h"

#include "core/runtime.h"

namespace vwc::core {

DeviceState DeviceStateOf(const SensorFrame& frame, const Eigen::Matrix3d& R_gl_camera) {
  return DeviceStateOf(frame.timestamp_s, R_gl_camera);
}

DeviceState DeviceStateOf(double time_s, const Eigen::Matrix3d& R_gl_camera) {
  DeviceState state;
  state.time_s = time_s;
  // the optical axis in the OpenGL world gives the heading of the tactile sector (§3.3.2)
  state.heading_deg = HeadingDeg(R_gl_camera * Eigen::Vector3d::UnitZ());
  // the device's rotation in the OpenGL world, translation removed (§3.3.2)
  state.T_gl_device.topLeftCorner<3, 3>() = R_gl_camera * RotationDeviceCamera().transpose();
  return state;
}

FrameResult RunPipeline(const SensorFrame& frame, const PipelineParams& params,
                        MethodState* state) {
  // the lockstep driver without warning modules: the same stage code as the runtime (§3.4)
  MethodState fresh;
  LockstepDriver driver({}, DetectGroundStage(params.ground, state ? state : &fresh, params.hazard),
                        params.cph);
  return driver.Step(frame);
}

}  // namespace vwc::core
