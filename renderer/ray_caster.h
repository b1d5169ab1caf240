// The CPU reference: casts every pixel's distorted ray against the scene's triangles.
// Slow and simple on purpose; the GL renderer is tested against it.
#pragma once

#include <Eigen/Geometry>

#include "renderer/depth_image.h"
#include "renderer/sensor_profile.h"
#include "scenes/scene.h"

namespace vwc::renderer {

DepthImage RayCast(const scenes::Scene& scene, const core::Intrinsics& intrinsics,
                   const Eigen::Isometry3d& T_world_camera, double t_s);

}  // namespace vwc::renderer
