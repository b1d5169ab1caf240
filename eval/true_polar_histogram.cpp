#include "eval/true_polar_histogram.h"

#include <cmath>
#include <limits>
#include <unordered_map>

#include "core/units.h"
#include "scenes/scene.h"

namespace vwc::eval {

namespace {

using core::kRadToDeg;

bool IsTrueObstacle(std::uint8_t semantic) {
  const auto c = static_cast<scenes::SemanticClass>(semantic);
  return c != scenes::SemanticClass::kNone && !scenes::IsWalkable(c);
}

}  // namespace

RayTable MakeRayTable(const core::Intrinsics& K) {
  RayTable table;
  table.width_px = K.width_px;
  table.height_px = K.height_px;
  table.rays.reserve(static_cast<std::size_t>(K.width_px) * K.height_px);
  for (int v = 0; v < K.height_px; ++v)
    for (int u = 0; u < K.width_px; ++u)
      table.rays.push_back(core::PixelRay(K, Eigen::Vector2d(u, v)).cast<float>());
  return table;
}

int TrueSectorOf(double x_gl, double z_gl, int angle_bins) {
  // beta = atan2(z, x) in [0, 360) (Listing 4.4); the origin has direction 0
  double beta = std::atan2(z_gl, x_gl) * kRadToDeg;
  if (beta < 0) beta += 360.0;
  const int k = static_cast<int>(std::floor(beta / (360.0 / angle_bins)));
  return k >= angle_bins ? 0 : k;
}

TruePolarHistogram ComputeTruePolarHistogram(const renderer::DepthImage& clean,
                                             const std::vector<std::uint8_t>& semantic,
                                             const RayTable& rays,
                                             const Eigen::Matrix3d& R_gl_camera, double max_range_m,
                                             const core::PolarHistogramParams& params,
                                             const UserFloor& floor) {
  TruePolarHistogram truth;
  truth.nearest_m.assign(params.angle_bins, std::numeric_limits<double>::infinity());
  truth.ground_range_m.assign(clean.PixelCount(), std::numeric_limits<float>::quiet_NaN());
  truth.drop_nearest_m.assign(params.angle_bins, std::numeric_limits<double>::infinity());
  truth.floor_level.assign(clean.PixelCount(), 0);
  const Eigen::Matrix3f R = R_gl_camera.cast<float>();
  const std::size_t n = std::min({clean.PixelCount(), semantic.size(), rays.rays.size()});
  const double floor_y_m = -floor.height_m;  // NaN when unknown: every comparison fails
  // per pixel its hit's height above the floor, per object the highest of its hits in view
  std::vector<float> above_floor_m(n, std::numeric_limits<float>::quiet_NaN());
  std::unordered_map<std::uint16_t, float> top_m;
  for (std::size_t px = 0; px < n; ++px) {
    const float z_m = clean.z_m[px];
    if (!std::isfinite(z_m)) continue;
    // the clean hit in the translated OpenGL frame, projected to the ground (§3.3.1)
    const Eigen::Vector3f p_gl = R * (z_m * rays.rays[px]);
    const double r_m = std::hypot(static_cast<double>(p_gl.x()), static_cast<double>(p_gl.z()));
    truth.ground_range_m[px] = static_cast<float>(r_m);
    above_floor_m[px] = static_cast<float>(p_gl.y() - floor_y_m);
    auto [top, first] = top_m.try_emplace(clean.object_id[px], above_floor_m[px]);
    if (!first) top->second = std::max(top->second, above_floor_m[px]);
    if (z_m > max_range_m) continue;  // only what the sensor could see
    // below the floor: a drop, whatever its class
    const int sector = TrueSectorOf(p_gl.x(), p_gl.z(), params.angle_bins);
    if (above_floor_m[px] < -floor.band_m)
      truth.drop_nearest_m[sector] = std::min(truth.drop_nearest_m[sector], r_m);
    // obstacles: non-walkable, above the floor
    if (!IsTrueObstacle(semantic[px])) continue;
    if (!std::isnan(floor.height_m) && !(above_floor_m[px] > floor.band_m)) continue;
    // the nearest per sector
    truth.nearest_m[sector] = std::min(truth.nearest_m[sector], r_m);
  }
  // floor level: a hit within the band of the floor on an object that rises no higher (a flush
  // kerb or pit edge, a rug), not the foot of a wall or a box
  for (std::size_t px = 0; px < n; ++px)
    truth.floor_level[px] =
        std::abs(above_floor_m[px]) <= floor.band_m && top_m[clean.object_id[px]] <= floor.band_m;
  return truth;
}

std::vector<Eigen::Vector4f> TrueCentroids(const std::vector<double>& nearest_m,
                                           const core::PolarHistogramParams& params) {
  std::vector<Eigen::Vector4f> centroids;
  const double sector_deg = 360.0 / params.angle_bins;
  for (int k = 0; k < static_cast<int>(nearest_m.size()); ++k) {
    const double r = nearest_m[k];
    if (!std::isfinite(r)) continue;
    // Eq. 3.4-3.6 at the sector's centre, with the true distance
    const double theta = (k * sector_deg + sector_deg / 2) / kRadToDeg;
    centroids.emplace_back(static_cast<float>(r * std::cos(theta)), params.obstacle_height,
                           static_cast<float>(r * std::sin(theta)), static_cast<float>(k));
  }
  return centroids;
}

}  // namespace vwc::eval
