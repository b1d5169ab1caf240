// The simulated phone end to end: a library scene through the OSMesa renderer and the ToF model.
#include "renderer/simulator.h"

#include <gtest/gtest.h>

#include <cstring>

#include "core/intrinsics.h"
#include "scenes/scene_file.h"

namespace vwc::renderer {
namespace {

double ValidFraction(const SimFrame& f) {
  const core::Intrinsics& K = f.frame.intrinsics;
  return static_cast<double>(f.frame.points.size()) / (K.width_px * K.height_px);
}

// Issue 2 §3: in office_clutter and corridor the sensor returns 30-45 % of its 38,528 pixels per
// frame on average (Table 5.1: 11.9k-13.6k points; Table 5.2: up to 16.4k).
TEST(Simulator, ValidFractionMatchesTheThesisInTheOffice) {
  for (const char* name : {"office_clutter", "corridor"}) {
    const scenes::Scene scene = scenes::LoadScene(name);
    Simulator sim(scene, LoadSensorProfile(scene.sensor), {});
    double sum = 0;
    const int frames = 25;  // every fourth frame over the scene
    for (int i = 0; i < frames; ++i) sum += ValidFraction(sim.Frame(i * sim.FrameCount() / frames));
    const double mean = sum / frames;
    EXPECT_GE(mean, 0.30) << name;  // Table 5.1's lower end, 11.9k / 38,528 = 0.31
    EXPECT_LE(mean, 0.45) << name;  // Table 5.2's crowded scene, 16.4k / 38,528 = 0.43
  }
}

TEST(Simulator, FramesCarryTheInputContract) {
  const scenes::Scene scene = scenes::LoadScene("tilt_sweep");
  Simulator sim(scene, LoadSensorProfile(scene.sensor), {});
  const SimFrame f = sim.Frame(10);
  EXPECT_DOUBLE_EQ(f.frame.timestamp_s, 2.0);                          // frame 10 at 5 FPS (§3.1)
  EXPECT_EQ(f.frame.display_rotation, core::DisplayRotation::kRot90);  // held in portrait
  EXPECT_NEAR(f.frame.gravity_camera.norm(), 9.80665, 1e-9);  // standard gravity, any length ok
  EXPECT_NEAR(core::TiltDeg(f.frame.gravity_camera), f.pose.tilt_deg, 1e-9);  // tilt from gravity
  ASSERT_EQ(f.truth.points.size(), f.frame.points.size());  // truth parallel to the points
  for (std::size_t k = 0; k < f.frame.points.size(); k += 101) {
    const core::PointXYZC& p = f.frame.points[k];
    EXPECT_TRUE(std::isfinite(p.z_m) && p.z_m >= 0.2f);  // a hole is a missing point (§4.4.1)
    const auto px = core::Project(f.frame.intrinsics, Eigen::Vector3d(p.x_m, p.y_m, p.z_m));
    ASSERT_TRUE(px.has_value());
    const int u = static_cast<int>(f.truth.points[k].pixel % 224);
    const int v = static_cast<int>(f.truth.points[k].pixel / 224);
    EXPECT_NEAR(px->x(), u, 0.01);  // Eq. 4.1-4.3 land on the pixel it came from
    EXPECT_NEAR(px->y(), v, 0.01);
  }
}

TEST(Simulator, SameSeedSameFrameOtherSeedOtherNoise) {
  const scenes::Scene scene = scenes::LoadScene("empty_room");
  Simulator a(scene, LoadSensorProfile(scene.sensor), {7, true, 0.2});
  Simulator b(scene, LoadSensorProfile(scene.sensor), {7, true, 0.2});
  Simulator c(scene, LoadSensorProfile(scene.sensor), {8, true, 0.2});
  const SimFrame fa = a.Frame(3), fb = b.Frame(3), fc = c.Frame(3);
  ASSERT_EQ(fa.frame.points.size(), fb.frame.points.size());
  EXPECT_EQ(std::memcmp(fa.frame.points.data(), fb.frame.points.data(),
                        fa.frame.points.size() * sizeof(core::PointXYZC)),
            0);  // identical bytes
  const bool same_size = fa.frame.points.size() == fc.frame.points.size();
  EXPECT_FALSE(same_size && std::memcmp(fa.frame.points.data(), fc.frame.points.data(),
                                        fa.frame.points.size() * sizeof(core::PointXYZC)) == 0);
}

// Issue 10 §1: pose and gravity as Tango delivers them. The delivered rotation differs from the
// true one by the profile's bias and noise: over a scene, the yaw error's spread matches
// sqrt(bias^2 + noise^2) (a Gauss-Markov bias started stationary; within 50 %, the bias's
// 30 s correlation over a 20 s scene leaves few independent samples), and gravity stays the
// delivered pose's.
TEST(Simulator, PoseErrorsHaveTheProfilesSpread) {
  const scenes::Scene scene = scenes::LoadScene("corridor");
  SensorProfile profile = LoadSensorProfile(scene.sensor);
  profile.pose.enabled = true;
  profile.pose.heading_bias_time_s = 1.0;  // short, so that one scene holds many bias samples
  std::vector<double> yaw_error_deg;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    Simulator sim(scene, profile, {seed, true, 0.2, false});
    for (int i = 0; i < sim.FrameCount(); i += 2) {
      const SimFrame f = sim.Frame(i);
      const Eigen::Matrix3d R_true = f.pose.T_world_device.linear();
      const Eigen::Matrix3d R_err =
          f.frame.T_world_device.topLeftCorner<3, 3>() * R_true.transpose();
      yaw_error_deg.push_back(std::atan2(R_err(1, 0), R_err(0, 0)) * 180 / M_PI);
      // gravity from the delivered pose: the tilt the device believes
      const Eigen::Matrix3d R_device_camera =
          f.pose.T_world_device.linear().transpose() * f.pose.T_world_camera.linear();
      const Eigen::Vector3d g =
          (f.frame.T_world_device.topLeftCorner<3, 3>() * R_device_camera).transpose() *
          Eigen::Vector3d(0, 0, -9.80665);
      EXPECT_NEAR((g - f.frame.gravity_camera).norm(), 0, 1e-9);
    }
  }
  double sum2 = 0;
  for (double e : yaw_error_deg) sum2 += e * e;
  const double rms_deg = std::sqrt(sum2 / yaw_error_deg.size());
  const double expected_deg =
      std::hypot(profile.pose.heading_bias_deg, profile.pose.heading_noise_deg);
  EXPECT_NEAR(rms_deg, expected_deg, 0.5 * expected_deg);
}

// The pose latency: the reported pose is the trajectory's latency_s earlier (errors zero).
TEST(Simulator, ReportedPoseLagsByTheLatency) {
  const scenes::Scene scene = scenes::LoadScene("corridor");
  SensorProfile profile = LoadSensorProfile(scene.sensor);
  profile.pose = PoseNoiseParams{true, 0, 0, 1, 0, 0, 1, 0.1};  // latency 0.1 s, no errors
  Simulator sim(scene, profile, {1, true, 0.2, false});
  for (double t_s : {3.0, 5.05, 7.3}) {
    const Eigen::Matrix4d expected = scene.trajectory.At(t_s - 0.1).T_world_device.matrix();
    EXPECT_TRUE(sim.ReportedDevicePose(t_s).isApprox(expected, 1e-12)) << t_s;
  }
  // off: the pose of the frame's time, exactly
  profile.pose.enabled = false;
  Simulator exact(scene, profile, {1, true, 0.2, false});
  EXPECT_EQ(exact.ReportedDevicePose(4.0), scene.trajectory.At(4.0).T_world_device.matrix());
}

}  // namespace
}  // namespace vwc::renderer
