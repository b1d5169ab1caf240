#include "eval/sensor_validation.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/least_squares_plane.h"
#include "core/units.h"
#include "eval/metrics.h"
#include "renderer/simulator.h"
#include "scenes/scene_file.h"

namespace vwc::eval {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using core::kRadToDeg;
// 1.4826 * MAD estimates sigma for normal data (tools/floor.py patch_noise)
constexpr double kMadToSigma = 1.4826;
// the robust clip never goes below 0.1 mm (tools/floor.py: max(mad, 1e-4))
constexpr double kMinClipScale_m = 1e-4;
// the kinect2_floor_0000 distances (shared README's floor-noise table)
constexpr double kKinectDistances_m[] = {1.0, 1.5, 2.0, 2.5, 3.0};
// the issue's "measured on main now" valid bins, on its own floor scene (issue 10)
constexpr double kIssueFloorDistances_m[] = {1.1, 1.6, 2.1, 2.6};
constexpr double kWallDistance_m = 0.5;  // the Tango frame's wall (shared README)
// pmd's datasheets for the REAL3 family: depth noise <= 1 % of distance (issue 10)
constexpr double kDatasheetNoiseFraction = 0.01;

bool IsValid(float z) { return std::isfinite(z) && z > 0; }

// The unit-z rays of every pixel (PixelRay), row-major.
std::vector<Eigen::Vector3d> PixelRays(const core::Intrinsics& K) {
  std::vector<Eigen::Vector3d> rays;
  rays.reserve(static_cast<std::size_t>(K.width_px) * K.height_px);
  for (int v = 0; v < K.height_px; ++v)
    for (int u = 0; u < K.width_px; ++u) rays.push_back(core::PixelRay(K, {u, v}));
  return rays;
}

// Least-squares plane through points (core::FitPlane), the normal from the camera towards it.
Plane FitPlane(const std::vector<Eigen::Vector3d>& points) {
  const core::PlaneFit fit = core::FitPlane(points);
  Plane plane;
  plane.normal = fit.normal;
  plane.offset_m = plane.normal.dot(fit.centroid);
  if (plane.offset_m < 0) {
    plane.normal = -plane.normal;
    plane.offset_m = -plane.offset_m;
  }
  return plane;
}

double Residual(const Plane& plane, const Eigen::Vector3d& p) {
  return plane.normal.dot(p) - plane.offset_m;
}

double Median(std::vector<double> values) {
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower =
      *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

// The std of a plane fit's residuals, unbiased for the fit's 3 parameters: sqrt(sum r^2 / (n - 3)).
// (The tools divide by n; on their 225-point windows the two differ by 0.7 %.)
double PlaneResidualStd(const std::vector<double>& residuals) {
  double sum = 0;
  for (double r : residuals) sum += r * r;
  return std::sqrt(sum / static_cast<double>(residuals.size() - 3));
}

// RANSAC on every stride-th candidate, then the least-squares refit to all inliers (tools).
Plane RansacPlane(const std::vector<Eigen::Vector3d>& points, const PlaneEstimatorOptions& o) {
  std::vector<Eigen::Vector3d> sample;
  for (std::size_t i = 0; i < points.size(); i += static_cast<std::size_t>(o.ransac_stride))
    sample.push_back(points[i]);
  std::mt19937_64 rng(o.ransac_seed);
  Plane best;
  std::size_t best_count = 0;
  for (int it = 0; it < o.ransac_iterations; ++it) {
    // three random points span a candidate plane
    const Eigen::Vector3d& a = sample[rng() % sample.size()];
    const Eigen::Vector3d& b = sample[rng() % sample.size()];
    const Eigen::Vector3d& c = sample[rng() % sample.size()];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() < 1e-9) continue;
    Plane candidate{n.normalized(), n.normalized().dot(a)};
    // count its inliers
    std::size_t count = 0;
    for (const auto& p : sample)
      if (std::abs(Residual(candidate, p)) < o.ransac_threshold_m) ++count;
    if (count > best_count) {
      best_count = count;
      best = candidate;
    }
  }
  // refit by least squares to the inliers among all points
  std::vector<Eigen::Vector3d> inliers;
  for (const auto& p : points)
    if (std::abs(Residual(best, p)) < o.ransac_threshold_m) inliers.push_back(p);
  return inliers.size() >= 3 ? FitPlane(inliers) : best;
}

// A square max (dilate) or min (erode) filter of radius r, separably; outside the image counts
// as `outside` (tools/floor.py binary_close: dilation pads false, erosion pads true).
std::vector<std::uint8_t> SquareFilter(const std::vector<std::uint8_t>& mask, int width, int height,
                                       int r, bool dilate) {
  const std::uint8_t outside = dilate ? 0 : 1;
  auto pick = [&](std::uint8_t acc, std::uint8_t x) -> std::uint8_t {
    return dilate ? (acc | x) : (acc & x);
  };
  std::vector<std::uint8_t> rows(mask.size()), out(mask.size());
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      std::uint8_t acc = dilate ? 0 : 1;
      for (int k = u - r; k <= u + r; ++k)
        acc = pick(acc,
                   k < 0 || k >= width ? outside : mask[static_cast<std::size_t>(v) * width + k]);
      rows[static_cast<std::size_t>(v) * width + u] = acc;
    }
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      std::uint8_t acc = dilate ? 0 : 1;
      for (int k = v - r; k <= v + r; ++k)
        acc = pick(acc,
                   k < 0 || k >= height ? outside : rows[static_cast<std::size_t>(k) * width + u]);
      out[static_cast<std::size_t>(v) * width + u] = acc;
    }
  return out;
}

// One window's sigma: plane fit, 4-sigma robust clip, refit, std of the residuals (tools).
std::optional<PatchSigma> WindowSigma(const std::vector<Eigen::Vector3d>& points,
                                      double outlier_sigmas) {
  if (points.size() < 4) return std::nullopt;
  // the least-squares plane and its residuals
  const Plane first = FitPlane(points);
  std::vector<double> residuals;
  for (const auto& p : points) residuals.push_back(Residual(first, p));
  // drop residuals beyond outlier_sigmas robust sigma of the median
  const double median = Median(residuals);
  std::vector<double> deviations;
  for (double r : residuals) deviations.push_back(std::abs(r - median));
  const double scale = std::max(kMadToSigma * Median(deviations), kMinClipScale_m);
  std::vector<Eigen::Vector3d> kept;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (std::abs(residuals[i] - median) < outlier_sigmas * scale) kept.push_back(points[i]);
  if (kept.size() < 4) return std::nullopt;
  // refit and measure
  const Plane refit = FitPlane(kept);
  std::vector<double> final_residuals;
  double z_sum = 0;
  for (const auto& p : kept) {
    final_residuals.push_back(Residual(refit, p));
    z_sum += p.z();
  }
  return PatchSigma{z_sum / static_cast<double>(kept.size()), PlaneResidualStd(final_residuals)};
}

std::size_t BinOf(const std::vector<double>& edges, double z) {
  for (std::size_t b = 0; b + 1 < edges.size(); ++b)
    if (z >= edges[b] && z < edges[b + 1]) return b;
  return edges.size();
}

// The simulated frames of a scene given as YAML text, each as an organized depth image.
std::vector<DepthGrid> SimulatedGrids(const std::string& scene_yaml, const std::string& name,
                                      const renderer::SensorProfile& profile,
                                      const ValidationOptions& o) {
  const scenes::Scene scene = scenes::ParseScene(scene_yaml, name + ".yaml");
  renderer::SimulatorOptions sim_options;
  sim_options.seed = o.seed;
  renderer::Simulator sim(scene, profile, sim_options);
  std::vector<DepthGrid> grids;
  for (int f = 0; f < o.frames; ++f) {
    const renderer::SimFrame frame = sim.Frame(f);
    DepthGrid grid{profile.intrinsics, {}};
    grid.z_m.assign(
        static_cast<std::size_t>(profile.intrinsics.width_px) * profile.intrinsics.height_px,
        std::numeric_limits<float>::quiet_NaN());
    // each returned point back onto its pixel
    for (std::size_t i = 0; i < frame.frame.points.size(); ++i)
      grid.z_m[frame.truth.points[i].pixel] = frame.frame.points[i].z_m;
    grids.push_back(std::move(grid));
  }
  return grids;
}

PlaneMeasurement MeasurePooled(const std::vector<DepthGrid>& grids,
                               const std::vector<double>& edges,
                               const PlaneEstimatorOptions& options) {
  PlaneMeasurement pooled = MeasurePlane(grids.at(0), edges, options);
  for (std::size_t i = 1; i < grids.size(); ++i)
    Pool(pooled, MeasurePlane(grids[i], edges, options));
  return pooled;
}

// A static camera at the origin of an empty world, looking along +y.
std::string StaticTrajectory(double height_m, double tilt_deg) {
  char text[256];
  std::snprintf(text, sizeof text,
                "trajectory:\n  orientation: portrait\n  keyframes:\n    - {t_s: 0, position_m: "
                "[0, 0], height_m: %.4f, yaw_deg: 0, tilt_deg: %.4f}\n",
                height_m, tilt_deg);
  return text;
}

std::string Duration(const ValidationOptions& o) {
  return "duration_s: " + std::to_string(0.2 * (o.frames + 1)) + "\n";
}

// A white wall across the view, its face at distance_m, seen head on (the Tango frame).
std::string WallSceneYaml(double distance_m, const ValidationOptions& o) {
  const double thickness_m = 0.1;  // the wall's line is its centre (scenes/FORMAT.md)
  char objects[256];
  std::snprintf(objects, sizeof objects,
                "objects:\n  - wall: {from_m: [-4, %.4f], to_m: [4, %.4f], thickness_m: %.2f, "
                "height_m: 3, material: white_wall}\n",
                distance_m + thickness_m / 2, distance_m + thickness_m / 2, thickness_m);
  return "name: validate_wall\ndescription: white wall head on (vwc validate-sensor)\n" +
         Duration(o) + objects + StaticTrajectory(1.2, 0.0);
}

// A grey carpet floor to the horizon of the 4 m range, nothing else.
std::string FloorSceneYaml(double height_m, double tilt_deg, const ValidationOptions& o) {
  return "name: validate_floor\ndescription: grey carpet floor (vwc validate-sensor)\n" +
         Duration(o) +
         "objects:\n  - floor: {rects_m: [[-10, -1, 10, 20]], material: grey_carpet}\n" +
         StaticTrajectory(height_m, tilt_deg);
}

// valid(r) bins centred on each distance, and the bins for the light-scaled lower bound
std::vector<double> BinEdges(double from_m, double to_m, double step_m) {
  std::vector<double> edges;
  for (double e = from_m; e <= to_m + 1e-9; e += step_m) edges.push_back(e);
  return edges;
}

ValidationCase Compare(const std::string& name, double distance_m, double half_width_m,
                       const PlaneMeasurement* real, const PlaneMeasurement& sim) {
  ValidationCase c;
  c.name = name;
  c.distance_m = distance_m;
  const DistanceFigures s = FiguresAt(sim, distance_m, half_width_m);
  c.sim_sigma_mm = s.sigma_mm;
  c.sim_patches = s.patches;
  c.sim_valid = s.valid;
  if (real != nullptr) {
    const DistanceFigures r = FiguresAt(*real, distance_m, half_width_m);
    c.real_sigma_mm = r.sigma_mm;
    c.real_patches = r.patches;
    c.real_valid = r.valid;
  }
  // the datasheet's bound
  c.datasheet_sigma_mm = kDatasheetNoiseFraction * distance_m * 1000.0;
  if (c.sim_sigma_mm) c.sim_within_datasheet = *c.sim_sigma_mm <= c.datasheet_sigma_mm;
  return c;
}

void Judge(ValidationCase& c) {
  if (c.sigma_band && c.sim_sigma_mm)
    c.sigma_inside = *c.sim_sigma_mm >= c.sigma_band->low && *c.sim_sigma_mm <= c.sigma_band->high;
  if (c.valid_band && c.sim_valid)
    c.valid_inside = *c.sim_valid >= c.valid_band->low && *c.sim_valid <= c.valid_band->high;
}

double ValidFraction(const DepthGrid& grid) {
  std::size_t valid = 0;
  for (float z : grid.z_m) valid += IsValid(z) ? 1 : 0;
  return static_cast<double>(valid) / static_cast<double>(grid.z_m.size());
}

std::string Verdict(const std::optional<bool>& b) { return !b ? "-" : (*b ? "yes" : "NO"); }

}  // namespace

core::Intrinsics TangoZenfoneArIntrinsics() {
  // 20171122163055.165-94478.413933571.yaml: d_fx, d_fy, d_cx, d_cy, d_distortion (k1 k2 p1 p2 k3)
  core::Intrinsics K;
  K.width_px = 224;
  K.height_px = 172;
  K.fx_px = 212.983;
  K.fy_px = 212.983;
  K.cx_px = 112.211;
  K.cy_px = 84.7216;
  K.k1 = -0.149772;
  K.k2 = -1.22478;
  K.p1 = 0.000850621;
  K.p2 = -0.00134066;
  K.k3 = 2.57497;
  return K;
}

core::Intrinsics Kinect2NativeIntrinsics() {
  // calib_ir.yaml: cameraMatrix and distortionCoefficients (k1 k2 p1 p2 k3)
  core::Intrinsics K;
  K.width_px = 512;
  K.height_px = 424;
  K.fx_px = 378.41655563165887;
  K.fy_px = 383.19185607185238;
  K.cx_px = 253.66891565288495;
  K.cy_px = 190.05466139352319;
  K.k1 = 0.10208314569573707;
  K.k2 = -0.20310303005835004;
  K.p1 = -0.01125172661217327;
  K.p2 = 0.0036372169693193522;
  K.k3 = -0.11137810763396604;
  return K;
}

std::filesystem::path RealFramesDir() {
  if (const char* dir = std::getenv("VWC_TOF_DATA_DIR"); dir != nullptr && *dir != '\0') return dir;
  return VWC_TOF_DATA_DIR;
}

namespace {

// The plane's region (PlaneEstimatorOptions::region) and every pixel's depth on the plane along
// its ray (NaN where the ray does not meet it); a pixel whose ray misses the plane is outside.
struct PlaneRegionPixels {
  std::vector<std::uint8_t> region;
  std::vector<double> predicted_z_m;
};

PlaneRegionPixels RegionOf(const DepthGrid& grid, const std::vector<Eigen::Vector3d>& rays,
                           const Plane& plane, const PlaneEstimatorOptions& o) {
  const int W = grid.intrinsics.width_px, H = grid.intrinsics.height_px;
  PlaneRegionPixels out;
  // each pixel on the plane, off it (an obstacle), and its predicted depth
  out.predicted_z_m.assign(grid.z_m.size(), kNaN);
  std::vector<std::uint8_t> on_plane(grid.z_m.size(), 0), off_plane(grid.z_m.size(), 0);
  for (std::size_t i = 0; i < grid.z_m.size(); ++i) {
    const double along = plane.normal.dot(rays[i]);
    if (along > 0) out.predicted_z_m[i] = plane.offset_m / along;
    if (!IsValid(grid.z_m[i])) continue;
    const double residual = std::abs(Residual(plane, rays[i] * grid.z_m[i]));
    on_plane[i] = residual < o.on_plane_threshold_m ? 1 : 0;
    off_plane[i] = residual > o.obstacle_threshold_m ? 1 : 0;
  }
  const int r = o.close_radius_px;
  std::vector<std::uint8_t>& region = out.region;
  if (o.region == PlaneRegion::kClosedOnPlane) {
    // the on-plane pixels, hole-closed
    region = SquareFilter(SquareFilter(on_plane, W, H, r, true), W, H, r, false);
  } else {
    // the pixels near an on-plane return, less the hole-closed pixels off the plane
    const std::vector<std::uint8_t> near_plane =
        SquareFilter(on_plane, W, H, o.support_radius_px, true);
    const std::vector<std::uint8_t> blocked =
        SquareFilter(SquareFilter(off_plane, W, H, r, true), W, H, r, false);
    region.assign(grid.z_m.size(), 0);
    for (std::size_t i = 0; i < region.size(); ++i) region[i] = near_plane[i] && !blocked[i];
  }
  for (std::size_t i = 0; i < region.size(); ++i)
    if (!std::isfinite(out.predicted_z_m[i])) region[i] = 0;
  return out;
}

// valid(r): the valid pixels over the region's pixels, binned by the plane-predicted depth.
void CountValid(const DepthGrid& grid, const PlaneRegionPixels& p, PlaneMeasurement& m) {
  const std::size_t bins = m.region_pixels.size();
  for (std::size_t i = 0; i < p.region.size(); ++i) {
    if (!p.region[i]) continue;
    const std::size_t b = BinOf(m.valid_bin_edges_m, p.predicted_z_m[i]);
    if (b >= bins) continue;
    ++m.region_pixels[b];
    if (IsValid(grid.z_m[i])) ++m.valid_pixels[b];
  }
}

// sigma: the windows wholly inside the region with enough valid pixels, each one's sigma.
std::vector<PatchSigma> RegionPatches(const DepthGrid& grid,
                                      const std::vector<Eigen::Vector3d>& rays,
                                      const std::vector<std::uint8_t>& region,
                                      const PlaneEstimatorOptions& o) {
  const int W = grid.intrinsics.width_px, H = grid.intrinsics.height_px;
  const int n = o.patch_size_px;
  const auto min_valid = static_cast<std::size_t>(std::ceil(o.min_patch_valid_fraction * n * n));
  std::vector<PatchSigma> patches;
  for (int r0 = 0; r0 + n < H; r0 += o.patch_step_px)
    for (int c0 = 0; c0 + n < W; c0 += o.patch_step_px) {
      std::vector<Eigen::Vector3d> points;
      bool inside = true;
      for (int v = r0; v < r0 + n && inside; ++v)
        for (int u = c0; u < c0 + n; ++u) {
          const std::size_t i = static_cast<std::size_t>(v) * W + u;
          if (!region[i]) {
            inside = false;
            break;
          }
          if (IsValid(grid.z_m[i])) points.push_back(rays[i] * grid.z_m[i]);
        }
      if (!inside || points.size() < min_valid) continue;
      if (const auto patch = WindowSigma(points, o.outlier_sigmas)) patches.push_back(*patch);
    }
  return patches;
}

}  // namespace

PlaneMeasurement MeasurePlane(const DepthGrid& grid, const std::vector<double>& valid_edges_m,
                              const PlaneEstimatorOptions& o) {
  const core::Intrinsics& K = grid.intrinsics;
  if (grid.z_m.size() != static_cast<std::size_t>(K.width_px) * K.height_px)
    throw std::invalid_argument("MeasurePlane: depth image size does not match the intrinsics");
  PlaneMeasurement m;
  m.valid_bin_edges_m = valid_edges_m;
  const std::size_t bins = valid_edges_m.size() > 1 ? valid_edges_m.size() - 1 : 0;
  m.region_pixels.assign(bins, 0);
  m.valid_pixels.assign(bins, 0);
  m.frame_pixels = static_cast<std::int64_t>(grid.z_m.size());
  // back-project every valid pixel along its ray
  const std::vector<Eigen::Vector3d> rays = PixelRays(K);
  std::vector<Eigen::Vector3d> candidates;
  for (std::size_t i = 0; i < grid.z_m.size(); ++i) {
    if (!IsValid(grid.z_m[i])) continue;
    ++m.frame_valid_pixels;
    if (grid.z_m[i] < o.max_depth_m) candidates.push_back(rays[i] * grid.z_m[i]);
  }
  if (candidates.size() < 3) return m;
  // the dominant plane, its region, valid(r) over it and sigma in its windows
  m.found = true;
  m.plane = RansacPlane(candidates, o);
  const PlaneRegionPixels region = RegionOf(grid, rays, m.plane, o);
  CountValid(grid, region, m);
  m.patches = RegionPatches(grid, rays, region.region, o);
  return m;
}

void Pool(PlaneMeasurement& a, const PlaneMeasurement& b) {
  if (a.valid_bin_edges_m != b.valid_bin_edges_m)
    throw std::invalid_argument("Pool: the measurements have different valid(r) bins");
  a.patches.insert(a.patches.end(), b.patches.begin(), b.patches.end());
  for (std::size_t i = 0; i < a.region_pixels.size(); ++i) {
    a.region_pixels[i] += b.region_pixels[i];
    a.valid_pixels[i] += b.valid_pixels[i];
  }
  a.frame_valid_pixels += b.frame_valid_pixels;
  a.frame_pixels += b.frame_pixels;
  a.found = a.found || b.found;
}

DistanceFigures FiguresAt(const PlaneMeasurement& m, double distance_m, double half_width_m) {
  DistanceFigures f;
  // the median window sigma among the windows at this distance
  std::vector<double> sigmas;
  for (const PatchSigma& p : m.patches)
    if (std::abs(p.z_m - distance_m) < half_width_m) sigmas.push_back(p.sigma_m * 1000.0);
  f.patches = static_cast<int>(sigmas.size());
  if (!sigmas.empty()) f.sigma_mm = Median(sigmas);
  // valid(r) over the bins inside [distance - half width, distance + half width)
  std::int64_t region = 0, valid = 0;
  for (std::size_t b = 0; b < m.region_pixels.size(); ++b) {
    const double lo = m.valid_bin_edges_m[b], hi = m.valid_bin_edges_m[b + 1];
    if (lo >= distance_m - half_width_m - 1e-9 && hi <= distance_m + half_width_m + 1e-9) {
      region += m.region_pixels[b];
      valid += m.valid_pixels[b];
    }
  }
  f.region_pixels = region;
  if (region > 0) f.valid = static_cast<double>(valid) / static_cast<double>(region);
  return f;
}

double CameraHeightM(const Plane& floor) { return floor.offset_m; }

double CameraTiltDeg(const Plane& floor) {
  // the optical axis (0, 0, 1) against the plane: asin of its component along the normal
  return std::asin(std::clamp(floor.normal.z(), -1.0, 1.0)) * kRadToDeg;
}

SensorValidation ValidateSensor(const renderer::SensorProfile& profile,
                                const ValidationOptions& o) {
  if (o.frames < 1) throw std::invalid_argument("ValidateSensor: frames must be at least 1");
  const std::filesystem::path dir = o.data_dir.empty() ? RealFramesDir() : o.data_dir;
  SensorValidation out;
  out.sensor = profile.name;
  out.seed = o.seed;
  out.frames = o.frames;
  const double light_range_factor = std::sqrt(o.phone_light_ratio);

  // tango_wall_0.5m: the Tango frame's wall against a white wall at 0.5 m
  {
    const DepthGrid real = ReadDepthPng(dir / "tango_zenfone_ar_224x172/regridded_depth_0.1mm.png",
                                        TangoZenfoneArIntrinsics(), 1e-4);
    out.real_tango_valid = ValidFraction(real);
    const double w = o.wall_bin_half_width_m;
    const std::vector<double> edges = {kWallDistance_m - w, kWallDistance_m + w};
    const PlaneMeasurement real_m = MeasurePlane(real, edges, o.estimator);
    const PlaneMeasurement sim_m = MeasurePooled(
        SimulatedGrids(WallSceneYaml(kWallDistance_m, o), "validate_wall", profile, o), edges,
        o.estimator);
    ValidationCase c = Compare("tango_wall_0.5m", kWallDistance_m, w, &real_m, sim_m);
    // sigma within wall_sigma_scale of the Tango frame's (issue 10 §0)
    if (c.real_sigma_mm)
      c.sigma_band = Band{*c.real_sigma_mm, *c.real_sigma_mm * o.wall_sigma_scale};
    Judge(c);
    out.cases.push_back(c);
  }

  // kinect2_floor_0000: the Kinect v2 carpet against a grey carpet from the same height and tilt
  {
    const DepthGrid real = ReadDepthPng(dir / "kinect2_native_512x424/0000_depth.png",
                                        Kinect2NativeIntrinsics(), 1e-3);
    out.real_kinect_valid = ValidFraction(real);
    const double w = o.bin_half_width_m;
    const std::vector<double> edges = BinEdges(0.0, 8.0, w);
    const PlaneMeasurement real_m = MeasurePlane(real, edges, o.estimator);
    out.kinect_height_m = CameraHeightM(real_m.plane);
    out.kinect_tilt_deg = CameraTiltDeg(real_m.plane);
    const PlaneMeasurement sim_m =
        MeasurePooled(SimulatedGrids(FloorSceneYaml(out.kinect_height_m, out.kinect_tilt_deg, o),
                                     "validate_floor", profile, o),
                      edges, o.estimator);
    for (double r : kKinectDistances_m) {
      ValidationCase c = Compare("kinect2_floor_0000", r, w, &real_m, sim_m);
      // sigma: from the reference camera's up to sqrt(L) times it (ValidationOptions)
      if (c.real_sigma_mm)
        c.sigma_band = Band{*c.real_sigma_mm, *c.real_sigma_mm * light_range_factor};
      // valid: from the reference's at sqrt(L) * r (the phone's signal there) up to its own at r;
      // no lower bound where the frame has no floor at sqrt(L) * r
      if (c.real_valid) {
        const DistanceFigures far = FiguresAt(real_m, r * light_range_factor, w);
        c.valid_band = Band{std::min(far.valid.value_or(0.0), *c.real_valid), *c.real_valid};
      }
      Judge(c);
      out.cases.push_back(c);
    }
  }

  // sim_floor_1.1m_35deg: the issue's own measurement scene, simulated only (no real frame)
  {
    const double w = o.bin_half_width_m;
    const std::vector<double> edges = BinEdges(0.0, 8.0, 0.05);
    const PlaneMeasurement sim_m =
        MeasurePooled(SimulatedGrids(FloorSceneYaml(1.1, 35.0, o), "validate_floor_35", profile, o),
                      edges, o.estimator);
    for (double r : kIssueFloorDistances_m)
      out.cases.push_back(Compare("sim_floor_1.1m_35deg", r, w, nullptr, sim_m));
  }
  return out;
}

std::string ValidationTable(const SensorValidation& v) {
  std::ostringstream s;
  char line[320];
  std::snprintf(line, sizeof line,
                "sensor %s, seed %llu, %d simulated frames per case\n"
                "real frames: Tango Zenfone AR valid %.3f; Kinect v2 0000 valid %.3f, floor "
                "fitted at height %.3f m, tilt %.1f deg (the simulated floor's pose)\n",
                v.sensor.c_str(), static_cast<unsigned long long>(v.seed), v.frames,
                v.real_tango_valid, v.real_kinect_valid, v.kinect_height_m, v.kinect_tilt_deg);
  s << line;
  std::snprintf(line, sizeof line,
                "%-21s %5s | %8s %8s %6s %6s %-13s %3s %4s | %6s %6s %-11s %3s\n", "case", "r_m",
                "real_sig", "sim_sig", "n_real", "n_sim", "sigma band mm", "in", "<=1%", "real_v",
                "sim_v", "valid band", "in");
  s << line;
  for (const ValidationCase& c : v.cases) {
    const std::string sigma_band = c.sigma_band ? FigureText(c.sigma_band->low, "%.2f") + "-" +
                                                      FigureText(c.sigma_band->high, "%.2f")
                                                : "-";
    const std::string valid_band = c.valid_band ? FigureText(c.valid_band->low, "%.2f") + "-" +
                                                      FigureText(c.valid_band->high, "%.2f")
                                                : "-";
    std::snprintf(line, sizeof line,
                  "%-21s %5.2f | %8s %8s %6d %6d %-13s %3s %4s | %6s %6s %-11s %3s\n",
                  c.name.c_str(), c.distance_m, FigureText(c.real_sigma_mm, "%.2f").c_str(),
                  FigureText(c.sim_sigma_mm, "%.2f").c_str(), c.real_patches, c.sim_patches,
                  sigma_band.c_str(), Verdict(c.sigma_inside).c_str(),
                  Verdict(c.sim_within_datasheet).c_str(), FigureText(c.real_valid, "%.3f").c_str(),
                  FigureText(c.sim_valid, "%.3f").c_str(), valid_band.c_str(),
                  Verdict(c.valid_inside).c_str());
    s << line;
  }
  return s.str();
}

nlohmann::json ValidationJson(const SensorValidation& v) {
  auto value = [](const auto& x) -> nlohmann::json {
    if (!x) return nullptr;
    return *x;
  };
  auto band = [](const std::optional<Band>& b) -> nlohmann::json {
    if (!b) return nullptr;
    return nlohmann::json::array({b->low, b->high});
  };
  nlohmann::json cases = nlohmann::json::array();
  for (const ValidationCase& c : v.cases)
    cases.push_back({{"name", c.name},
                     {"distance_m", c.distance_m},
                     {"real_sigma_mm", value(c.real_sigma_mm)},
                     {"sim_sigma_mm", value(c.sim_sigma_mm)},
                     {"real_valid", value(c.real_valid)},
                     {"sim_valid", value(c.sim_valid)},
                     {"real_patches", c.real_patches},
                     {"sim_patches", c.sim_patches},
                     {"datasheet_sigma_mm", c.datasheet_sigma_mm},
                     {"sim_within_datasheet", value(c.sim_within_datasheet)},
                     {"sigma_band_mm", band(c.sigma_band)},
                     {"sigma_inside", value(c.sigma_inside)},
                     {"valid_band", band(c.valid_band)},
                     {"valid_inside", value(c.valid_inside)}});
  return {{"sensor", v.sensor},
          {"seed", v.seed},
          {"frames", v.frames},
          {"kinect_height_m", v.kinect_height_m},
          {"kinect_tilt_deg", v.kinect_tilt_deg},
          {"real_tango_valid", v.real_tango_valid},
          {"real_kinect_valid", v.real_kinect_valid},
          {"cases", cases}};
}

nlohmann::json ValidateSensorsOf(const std::vector<scenes::Scene>& scenes,
                                 const std::string& sensor_override, std::uint64_t seed,
                                 int frames) {
  // each profile the scenes are rendered with once, by name
  std::map<std::string, renderer::SensorProfile> profiles;
  for (const scenes::Scene& s : scenes) {
    renderer::SensorProfile profile = renderer::LoadSensorProfile(s, sensor_override);
    profiles.emplace(profile.name, std::move(profile));
  }
  nlohmann::json out = nlohmann::json::array();
  ValidationOptions options;
  options.seed = seed;
  options.frames = frames;
  for (const auto& [name, profile] : profiles)
    out.push_back(ValidationJson(ValidateSensor(profile, options)));
  return out;
}

}  // namespace vwc::eval
