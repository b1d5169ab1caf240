// The ground-truth polar histogram (issue 4 §1): from the clean geometry of a frame, the nearest
// true obstacle in every 5 degree sector around the device, binned as the Conservative Polar
// Histogram bins (§3.3.1: translated OpenGL frame, beta = atan2(z, x), k = floor(beta / 5)).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/intrinsics.h"
#include "core/polar_histogram.h"
#include "core/warnings.h"
#include "renderer/depth_image.h"

namespace vwc::eval {

// The unit-z ray (X/Z, Y/Z, 1) of every native pixel (core::PixelRay), computed once per camera:
// a pixel with clean depth z sees the point z * ray in the depth-camera frame.
struct RayTable {
  int width_px = 0;
  int height_px = 0;
  std::vector<Eigen::Vector3f> rays;  // row-major, v * width + u
};
RayTable MakeRayTable(const core::Intrinsics& intrinsics);

// The floor the user stands on (issue 24's truth audit), in the translated OpenGL frame of a
// frame: the plane y = -height_m. A hit within band_m of it on an object that rises no higher
// in view is floor whatever its class (a flush kerb or pit edge is walked on; the foot of a wall
// is not), and only what rises above it by more than band_m is a tactile obstacle: the faces of
// a drop below the floor are a hazard (eval/hazard_truth.h), not something to bump into.
struct UserFloor {
  double height_m = std::numeric_limits<double>::quiet_NaN();  // the device above it; NaN:
                                                               // unknown, every hit counts
  double band_m = 0.07;  // the floor band of the classification (§3.2.2)
};

// What the clean geometry says around the device in one frame.
struct TruePolarHistogram {
  std::vector<double> nearest_m;          // per sector, ground distance of the nearest true
                                          // obstacle, +inf where there is none
  std::vector<float> ground_range_m;      // per native pixel, ground distance |(x, z)| of its clean
                                          // hit in the translated OpenGL frame, NaN without a hit
  std::vector<double> drop_nearest_m;     // per sector, ground distance of the nearest hit of
                                          // any class more than the band below the user's
                                          // floor (a drop: not a tactile obstacle, but a frame
                                          // with one is not clear either), +inf where none
  std::vector<std::uint8_t> floor_level;  // per native pixel, 1: its hit lies within the
                                          // UserFloor's band on an object whose hits in view
                                          // all lie at most band_m above the floor
};

// Every pixel whose clean ray hits a non-walkable surface (scenes::IsWalkable false, class not
// kNone) at depth z <= max_range_m, placed at z * ray, turned into the translated OpenGL frame
// by R_gl_camera, higher than the user's floor by more than its band (all of them when its
// height is unknown), projected to the ground; per sector the smallest ground distance.
TruePolarHistogram ComputeTruePolarHistogram(const renderer::DepthImage& clean,
                                             const std::vector<std::uint8_t>& semantic,
                                             const RayTable& rays,
                                             const Eigen::Matrix3d& R_gl_camera, double max_range_m,
                                             const core::PolarHistogramParams& params,
                                             const UserFloor& floor = {});

// Sector k = floor(beta / (360 / bins)) of a translated OpenGL point, beta = atan2(z, x) wrapped
// to [0, 360) (Listing 4.4), in double precision.
int TrueSectorOf(double x_gl, double z_gl, int angle_bins);

// A true histogram's nearest distances per sector (TruePolarHistogram's nearest_m or
// drop_nearest_m) as centroids (X, 1, Z, k) at each occupied sector's centre (Eq. 3.4, 3.6) and
// its true nearest distance, so that the tactile rule of core::TactileTriggered applies to the
// truth unchanged.
std::vector<Eigen::Vector4f> TrueCentroids(const std::vector<double>& nearest_m,
                                           const core::PolarHistogramParams& params);

}  // namespace vwc::eval
