#include "renderer/simulator.h"

#include "renderer/gl_renderer.h"

namespace vwc::renderer {

namespace {

constexpr double kStandardGravity_m_s2 = 9.80665;

// Gravity in the depth-camera frame: the world's -z seen from the camera (§3.1, tilt from gravity).
Eigen::Vector3d GravityInCamera(const Eigen::Isometry3d& T_world_camera) {
  return T_world_camera.linear().transpose() * Eigen::Vector3d(0, 0, -kStandardGravity_m_s2);
}

}  // namespace

Simulator::Simulator(const scenes::Scene& scene, const SensorProfile& profile,
                     SimulatorOptions options)
    : Simulator(scene, profile, options, std::async(std::launch::async, [&scene, &profile] {
                  return std::make_unique<GlRenderer>(scene, profile);
                })) {}

Simulator::Simulator(const scenes::Scene& scene, const SensorProfile& profile,
                     SimulatorOptions options, std::future<std::unique_ptr<GlRenderer>> renderer)
    : scene_(scene),
      profile_(profile),
      options_(options),
      tof_(profile, SurfaceTable(scene)),
      renderer_(renderer.get()) {}

Simulator::~Simulator() = default;

int Simulator::FrameCount() const { return scene_.FrameCount(options_.period_s); }

SimFrame Simulator::Frame(int index) {
  SimFrame out;
  out.index = index;
  const double t_s = index * options_.period_s;
  // where the phone is, as motion tracking reports it
  out.pose = scene_.trajectory.At(t_s);
  // what the camera sees, then what the sensor makes of it
  DepthImage clean = renderer_->Render(out.pose.T_world_camera, t_s);
  const auto frame_index = static_cast<std::uint64_t>(index);
  if (options_.truth) {
    ToFOutput tof = tof_.Apply(std::move(clean), options_.noise, options_.seed, frame_index);
    out.frame.points = std::move(tof.points);
    out.truth = std::move(tof.truth);
  } else {
    out.frame.points = tof_.Points(clean, options_.noise, options_.seed, frame_index);
  }
  // the frame as the Tango service delivers it
  out.frame.timestamp_s = t_s;
  out.frame.T_world_device = out.pose.T_world_device.matrix();
  out.frame.gravity_camera = GravityInCamera(out.pose.T_world_camera);
  out.frame.intrinsics = profile_.intrinsics;
  out.frame.display_rotation = out.pose.display_rotation;
  return out;
}

}  // namespace vwc::renderer
