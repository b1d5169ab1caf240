// The OSMesa renderer: linear float depth, incidence and object id from an off-screen core
// profile context, with the lens distortion rendered exactly by resampling an undistorted render
// along every distorted pixel's ray.
#pragma once

#include <Eigen/Geometry>
#include <memory>

#include "renderer/depth_image.h"
#include "renderer/sensor_profile.h"
#include "scenes/scene.h"

namespace vwc::renderer {

class GlRenderer {
 public:
  // Uploads the scene's static geometry once. Throws std::runtime_error if no context opens.
  GlRenderer(const scenes::Scene& scene, const SensorProfile& profile);
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  // Renders the scene at time t (moving bodies placed at t) from the camera pose.
  DepthImage Render(const Eigen::Isometry3d& T_world_camera, double t_s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vwc::renderer
