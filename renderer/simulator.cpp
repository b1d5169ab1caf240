#include "renderer/simulator.h"

#include "renderer/gl_renderer.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <optional>

#include "renderer/random.h"

namespace vwc::renderer {

namespace {

constexpr double kStandardGravity_m_s2 = 9.80665;

// Gravity in the depth-camera frame: the world's -z seen from the camera (§3.1, tilt from gravity).
Eigen::Vector3d GravityInCamera(const Eigen::Matrix3d& R_world_camera) {
  return R_world_camera.transpose() * Eigen::Vector3d(0, 0, -kStandardGravity_m_s2);
}

// The random streams of the pose errors: keyed past every pixel of the ToF model's streams.
constexpr std::uint64_t kPoseStreamKey = std::uint64_t{1} << 40;

// A standard normal deviate from 64 random bits (Box-Muller).
double StandardNormal(std::uint64_t bits) {
  const double u1 = (static_cast<double>(High32(bits)) + 0.5) * 0x1p-32;
  const double u2 = (static_cast<double>(Low32(bits)) + 0.5) * 0x1p-32;
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

// Per frame, the error of the delivered pose on each axis (tilt x, tilt y, yaw): a first-order
// Gauss-Markov bias, stationary from the first frame, plus white noise.
std::vector<Eigen::Vector3d> PoseErrors(const PoseNoiseParams& p, std::uint64_t seed, int frames,
                                        double period_s) {
  std::vector<Eigen::Vector3d> errors(frames + 2, Eigen::Vector3d::Zero());
  if (!p.enabled) return errors;
  const double deg = M_PI / 180;
  const Eigen::Vector3d bias_sigma(p.gravity_bias_deg, p.gravity_bias_deg, p.heading_bias_deg);
  const Eigen::Vector3d noise_sigma(p.gravity_noise_deg, p.gravity_noise_deg, p.heading_noise_deg);
  const Eigen::Vector3d tau_s(p.gravity_bias_time_s, p.gravity_bias_time_s, p.heading_bias_time_s);
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  for (int k = 0; k < frames + 2; ++k) {
    const CounterRng rng(seed, static_cast<std::uint64_t>(k));
    for (int axis = 0; axis < 3; ++axis) {
      // b_k = phi b_(k-1) + sigma_b sqrt(1 - phi^2) N, phi = exp(-dt / tau); b_0 ~ N(0, sigma_b)
      const double phi = k == 0 ? 0.0 : std::exp(-period_s / tau_s[axis]);
      const double n_bias = StandardNormal(rng.Bits(kPoseStreamKey + axis, 0));
      bias[axis] = phi * bias[axis] + bias_sigma[axis] * std::sqrt(1 - phi * phi) * n_bias;
      const double n_white = StandardNormal(rng.Bits(kPoseStreamKey + axis, 1));
      errors[k][axis] = (bias[axis] + noise_sigma[axis] * n_white) * deg;
    }
  }
  return errors;
}

// The rotation error in the world frame: tilt about x and y, then yaw about the vertical.
Eigen::Matrix3d ErrorRotation(const Eigen::Vector3d& error_rad) {
  return (Eigen::AngleAxisd(error_rad.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(error_rad.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(error_rad.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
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
      renderer_(renderer.get()),
      pose_error_rad_(PoseErrors(profile.pose, options.seed, FrameCount(), options.period_s)) {}

Simulator::~Simulator() = default;

int Simulator::FrameCount() const { return scene_.FrameCount(options_.period_s); }

Eigen::Vector3d Simulator::PoseErrorAt(double t_s) const {
  // the error of the frame at or before t (white noise and bias are per delivered frame)
  const int k = std::clamp(static_cast<int>(std::floor(t_s / options_.period_s + 1e-9)), 0,
                           static_cast<int>(pose_error_rad_.size()) - 1);
  return pose_error_rad_[k];
}

Eigen::Matrix4d Simulator::ReportedDevicePose(double t_s) const {
  // the pose latency_s old, its rotation off by the error (position unchanged)
  const PoseNoiseParams& p = profile_.pose;
  if (!p.enabled) return scene_.trajectory.At(t_s).T_world_device.matrix();
  Eigen::Matrix4d T =
      scene_.trajectory.At(std::max(0.0, t_s - p.latency_s)).T_world_device.matrix();
  T.topLeftCorner<3, 3>() = ErrorRotation(PoseErrorAt(t_s)) * T.topLeftCorner<3, 3>();
  return T;
}

SimFrame Simulator::Frame(int index) {
  SimFrame out;
  out.index = index;
  const double t_s = index * options_.period_s;
  // where the phone is
  out.pose = scene_.trajectory.At(t_s);
  // what the camera sees at the start of the exposure
  DepthImage clean = renderer_->Render(out.pose.T_world_camera, t_s);
  // its multipath (which needs only the start) on a second core while the end is rendered
  Exposure exposure;
  if (options_.noise && tof_.HasMultipath())
    exposure.multipath_shift_m = std::async(std::launch::async, [this, start = clean] {
                                   return tof_.MultipathShiftM(start);
                                 }).share();  // its own copy: `clean` moves on into Apply
  // what it sees at the end of the exposure (motion)
  std::optional<DepthImage> late;
  if (options_.noise && tof_.WantsLateImage()) {
    const double end_s = t_s + profile_.motion.exposure_s;
    late = renderer_->Render(scene_.trajectory.At(end_s).T_world_camera, end_s);
    exposure.late = &*late;
  }
  // then what the sensor makes of it
  const auto frame_index = static_cast<std::uint64_t>(index);
  if (options_.truth) {
    ToFOutput tof =
        tof_.Apply(std::move(clean), options_.noise, options_.seed, frame_index, exposure);
    out.frame.points = std::move(tof.points);
    out.truth = std::move(tof.truth);
  } else {
    out.frame.points = tof_.Points(clean, options_.noise, options_.seed, frame_index, exposure);
  }
  // the frame as the Tango service delivers it: its pose as motion tracking reports it, and
  // gravity in the depth camera from that pose
  out.frame.timestamp_s = t_s;
  if (profile_.pose.enabled) {
    out.frame.T_world_device = ReportedDevicePose(t_s);
    const Eigen::Matrix3d R_device_camera =
        out.pose.T_world_device.linear().transpose() * out.pose.T_world_camera.linear();
    out.frame.gravity_camera =
        GravityInCamera(out.frame.T_world_device.topLeftCorner<3, 3>() * R_device_camera);
  } else {
    out.frame.T_world_device = out.pose.T_world_device.matrix();
    out.frame.gravity_camera = GravityInCamera(out.pose.T_world_camera.linear());
  }
  out.frame.intrinsics = profile_.intrinsics;
  out.frame.display_rotation = out.pose.display_rotation;
  return out;
}

}  // namespace vwc::renderer
