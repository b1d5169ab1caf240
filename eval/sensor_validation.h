// The simulated ToF sensor against real frames (issue 10 §0): one estimator, run the same way on
// a real depth frame and on simulated frames of a scene built to match it.
//
// The estimator ports the method of the shared real-frame collection (its tools/floor.py and
// tools/reproduce_stats.py; eval/data/tof/README.md):
//   plane     RANSAC for the dominant plane (the floor, or the wall), refitted by least squares
//             to its inliers (kRansacThreshold)
//   region    the pixels of the plane: by default every pixel whose ray meets the plane, less
//             the pixels of things in the way (PlaneRegion); the tools' region, the on-plane
//             pixels closed by a square of radius close_radius_px, is an option
//   valid(r)  valid pixels / region pixels, binned by the plane-predicted depth of the pixel
//   sigma(r)  15 x 15-pixel windows, step 8, lying wholly inside the region (a window that
//             straddles the plane's edge is skipped) with at least min_patch_valid_fraction
//             valid: the least-squares plane of their 3D points, outliers beyond 4 robust sigma
//             (1.4826 MAD) dropped and the plane refitted, and the std of the perpendicular
//             residuals (divided by n - 3, the fit's degrees of freedom); median over the
//             windows whose mean depth falls in the bin
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/intrinsics.h"
#include "eval/depth_png.h"
#include "renderer/sensor_profile.h"
#include "scenes/scene.h"

namespace vwc::eval {

// The real frames' cameras, from the YAML files beside the frames (eval/data/tof/README.md).
core::Intrinsics TangoZenfoneArIntrinsics();  // d_fx, d_cx, d_cy, d_distortion
core::Intrinsics Kinect2NativeIntrinsics();   // calib_ir.yaml
// The folder with the real frames (set at build time, overridable with $VWC_TOF_DATA_DIR).
std::filesystem::path RealFramesDir();

// A plane n . p = d in the camera frame, |n| = 1, d >= 0: n points from the camera towards it.
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset_m = 0;  // d: the camera's distance to the plane
};

// Which pixels belong to the plane.
enum class PlaneRegion {
  // The tools' region: the on-plane pixels, hole-closed. It needs dense returns: where few pixels
  // return, it shrinks to the pixels around them and valid(r) reads too high.
  kClosedOnPlane,
  // The pixels whose ray meets the plane within support_radius_px of an on-plane return, less
  // the hole-closed mask of the valid pixels farther than obstacle_threshold_m off it (things in
  // the way, and the dark holes they enclose). It holds its extent down to about 1 % returns, and
  // keeps large holes out (ours).
  kPlaneLessObstacles,
};

struct PlaneEstimatorOptions {
  double max_depth_m = 6.0;          // RANSAC ignores points beyond (tools: mirror points past 5 m)
  int ransac_iterations = 800;       // tools/reproduce_stats.py floor_report
  double ransac_threshold_m = 0.02;  // inlier distance for RANSAC and the refit (tools)
  int ransac_stride = 3;             // RANSAC samples every 3rd valid point (tools)
  std::uint64_t ransac_seed = 0;     // the sample order; the same seed gives the same plane
  double on_plane_threshold_m = 0.03;  // a pixel is on the plane within this (tools)
  double obstacle_threshold_m = 0.10;  // a valid pixel farther off the plane is in the way (ours)
  PlaneRegion region = PlaneRegion::kPlaneLessObstacles;
  int close_radius_px = 4;    // hole closing of the on-plane mask (tools: binary_close 4)
  int support_radius_px = 8;  // kPlaneLessObstacles: an on-plane return within this (ours; 1 %
                              // returns leave a 17 x 17 square empty with probability 6 %)
  int patch_size_px = 15;     // window side (tools: noise_vs_distance_windows)
  int patch_step_px = 8;      // window step (tools)
  // windows with fewer valid pixels are skipped: 30 of 225 (tools/floor.py patch_noise)
  double min_patch_valid_fraction = 30.0 / 225.0;
  double outlier_sigmas = 4.0;  // robust clip of a window's residuals (tools patch_noise)
};

// One window's figure.
struct PatchSigma {
  double z_m = 0;      // mean depth of the window's points
  double sigma_m = 0;  // std of the perpendicular residuals to its plane, after the clip
};

// What the estimator measured on one frame; Pool adds frames together.
struct PlaneMeasurement {
  bool found = false;  // false: fewer than 3 valid points, no plane
  Plane plane;
  std::vector<PatchSigma> patches;
  std::vector<double> valid_bin_edges_m;    // valid(r) bins: [edge_i, edge_i+1)
  std::vector<std::int64_t> region_pixels;  // per bin
  std::vector<std::int64_t> valid_pixels;   // per bin
  std::int64_t frame_valid_pixels = 0;      // over the whole frame
  std::int64_t frame_pixels = 0;
};

// The estimator on one organized depth image; valid(r) is counted in the bins given by `edges`.
PlaneMeasurement MeasurePlane(const DepthGrid& grid, const std::vector<double>& valid_edges_m,
                              const PlaneEstimatorOptions& options);
// Adds b's windows and counts to a (same bins); the plane stays a's.
void Pool(PlaneMeasurement& a, const PlaneMeasurement& b);

// The figures at one distance: windows whose mean depth is within half_width_m of distance_m,
// and valid(r) in the bin [distance_m - half_width_m, distance_m + half_width_m).
struct DistanceFigures {
  std::optional<double> sigma_mm;  // median window sigma; empty with no window
  int patches = 0;
  std::optional<double> valid;  // empty with no region pixel in the bin
  std::int64_t region_pixels = 0;
};
DistanceFigures FiguresAt(const PlaneMeasurement& m, double distance_m, double half_width_m);

// The camera's pose over a floor plane: height above it and tilt of the optical axis below the
// horizontal (the plane's normal points down, away from the camera).
double CameraHeightM(const Plane& floor);
double CameraTiltDeg(const Plane& floor);

// A band [low, high] a simulated figure should lie in, and whether it does.
struct Band {
  double low = 0;
  double high = 0;
};

struct ValidationCase {
  std::string name;  // "tango_wall_0.5m", "kinect2_floor_0000", ...
  double distance_m = 0;
  std::optional<double> real_sigma_mm, sim_sigma_mm;  // empty: not measurable
  std::optional<double> real_valid, sim_valid;
  int real_patches = 0, sim_patches = 0;  // windows behind the sigma figures
  double datasheet_sigma_mm = 0;          // pmd: depth noise <= 1 % of distance
  std::optional<bool> sim_within_datasheet;
  std::optional<Band> sigma_band, valid_band;  // empty: no band for this figure
  std::optional<bool> sigma_inside, valid_inside;
};

struct ValidationOptions {
  std::uint64_t seed = 1;  // the simulated frames' noise
  int frames = 4;          // simulated frames pooled per case
  // sigma on the Tango wall within this factor of the Tango frame's (issue 10 §0)
  double wall_sigma_scale = 2.0;
  // A phone's illumination, relative to the reference camera: the phone has L times less signal
  // at the same range and albedo. Shot noise gives sigma ~ 1/sqrt(signal), so the phone's sigma
  // is sqrt(L) times the reference's; the signal falls with 1/r^2, so at range r the phone has the
  // signal the reference has at sqrt(L) * r. L = 4 is the factor 2 on the wall, read
  // this way (ours, not sourced).
  double phone_light_ratio = 4.0;
  double bin_half_width_m = 0.25;      // floor figures: distance_m +- this
  double wall_bin_half_width_m = 0.1;  // wall figure: 0.5 m +- this
  std::filesystem::path data_dir;      // empty: RealFramesDir()
  PlaneEstimatorOptions estimator;
};

struct SensorValidation {
  std::string sensor;  // profile name
  std::uint64_t seed = 0;
  int frames = 0;
  double kinect_height_m = 0;  // the Kinect v2 frame's camera over its fitted floor
  double kinect_tilt_deg = 0;
  double real_tango_valid = 0;   // valid fraction of the whole Tango frame
  double real_kinect_valid = 0;  // valid fraction of the whole Kinect v2 frame
  std::vector<ValidationCase> cases;
};

// Every case, real against simulated with the same estimator. Throws std::runtime_error when a
// real frame cannot be read.
SensorValidation ValidateSensor(const renderer::SensorProfile& profile,
                                const ValidationOptions& options);

// The table `vwc validate-sensor` prints.
std::string ValidationTable(const SensorValidation& v);
// {"sensor", "seed", "frames", ..., "cases": [{"name", "distance_m", "real_sigma_mm",
// "sim_sigma_mm", "real_valid", "sim_valid", ...}]}, null where not measurable.
nlohmann::json ValidationJson(const SensorValidation& v);

// The report's "sensor_validation": ValidationJson of ValidateSensor for each sensor profile the
// scenes are rendered with (`sensor_override`, `--sensor`, when given, else each scene's own), in
// profile-name order, with `frames` simulated frames per case. Costs about 1 s per profile
// (reading and fitting the real frames is most of it).
nlohmann::json ValidateSensorsOf(const std::vector<scenes::Scene>& scenes,
                                 const std::string& sensor_override, std::uint64_t seed,
                                 int frames);

}  // namespace vwc::eval
