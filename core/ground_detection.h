// Ground plane detection (§3.2, §4.3.3, §4.4.1, Fig. 3.1): organize -> v-disparity -> Canny +
// Hough -> disparity mask -> RANSAC -> classify. PIPELINE.md steps 1-8.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/adaptive_ground.h"
#include "core/method.h"
#include "core/sensor_frame.h"

namespace vwc::core {

// --- step 1: organize ----------------------------------------------------------------------

// The cloud reprojected into the image (Eq. 4.1-4.3), turned to the display orientation.
struct OrganizedCloud {
  int width_px = 0;                 // display orientation (172 in portrait)
  int height_px = 0;                // display orientation (224 in portrait)
  std::vector<float> z_m;           // depth per pixel, NaN where no point landed
  std::vector<std::int32_t> point;  // index of the point in the input cloud, -1 where none
};
OrganizedCloud Organize(const std::vector<PointXYZC>& points, const Intrinsics& intrinsics,
                        DisplayRotation rotation);
// A frame's image: its own grid when it has one, else the reprojection above.
OrganizedCloud OrganizeFrame(const SensorFrame& frame);

// --- step 2: v-disparity ----------------------------------------------------------------------

struct VDisparityParams {
  double focal_baseline_m = 0.2;  // f * B = 0.2: d = 1 at z = 0.2 m (Eq. 4.4, §4.4.1)
  double min_depth_m = 0.2;       // closer readings are skipped (§4.4.1 saturation)
  int bins = 256;                 // the disparity is discretised into 256 values (§4.4.1)
};

// Listing 4.2: index = floor(clamp(0.2 / z, 0, 1) * 255); -1 for z < 0.2 m or NaN.
inline int DisparityIndex(float z_m, const VDisparityParams& params) {
  if (!(z_m >= params.min_depth_m)) return -1;  // NaN and z < 0.2 m are skipped (Listing 4.2)
  // in float, as the OpenCL kernel computes it (0.2f / 0.2f is exactly 1)
  const float d = std::min(static_cast<float>(params.focal_baseline_m) / z_m, 1.0f);
  return static_cast<int>(d * static_cast<float>(params.bins - 1));  // floor: d >= 0
}

struct VDisparityMap {
  int rows = 0;
  int bins = 256;
  std::vector<std::uint8_t> counts;  // rows x bins, saturating at 255 (the listing would wrap)
  std::vector<std::int16_t> index;   // per organized pixel its disparity index, -1 where none
  std::uint8_t At(int row, int bin) const {
    return counts[static_cast<std::size_t>(row) * bins + bin];
  }
};
VDisparityMap ComputeVDisparity(const OrganizedCloud& organized, const VDisparityParams& params);

// --- step 3: the floor line ------------------------------------------------------------------

enum class WindowMode {
  kThesis,     // theta = k * tilt + d within +-1 deg (§3.1, Eq. 3.1)
  kGeometric,  // window and border crossings from intrinsics, tilt and the 0.8-1.3 m range
};

// How v-disparity counts become the 8-bit image that Canny sees: the thesis does not say
// (PIPELINE.md step 3). A far or sparse floor leaves counts of 1-10 per cell, a near one 100+.
enum class CountScaling {
  kRaw,  // the counts themselves, saturating at 255 (what a uchar map holds, Listing 4.2)
  kLog,  // 255 ln(1 + c) / ln(1 + c_max): every occupied cell visible, the image's maximum 255
};
std::string_view CountScalingName(CountScaling s);
std::optional<CountScaling> CountScalingFromName(std::string_view name);

struct LineSearchParams {
  WindowMode mode = WindowMode::kThesis;
  CountScaling scaling = CountScaling::kLog;  // vwc tune (docs/methods-and-tuning.md, "The
                                              //   thesis method's open choices"): raw finds no
                                              //   line on sparse floors
  double k = 0.1478;                          // Eq. 3.1 slope, fitted on the Phab 2 Pro (§3.1)
  double d_deg = 163.223;                     // Eq. 3.1 offset (§3.1)
  double window_deg = 1.0;                    // accepted deviation from Eq. 3.1 (§3.1)
  double min_height_m = 0.8;                  // floor at least 0.8 m below the device (§3.1)
  double max_height_m = 1.3;                  // and at most 1.3 m (§3.1)
  double border_tolerance_bins = 6.0;         // slack on the border crossings (noise, rounding)
  double geometric_margin_deg = 0.5;          // slack on the geometric window
  double canny_low = 10;   // Canny hysteresis thresholds on the scaled v-disparity image (not
  double canny_high = 29;  //   given in the thesis; vwc tune trial 11 of 16, search seed 1)
  double hough_votes_per_row = 0.2092;  // minimum Hough votes as a fraction of the image rows
                                        //   (47 of the Phab 2 Pro's 224; not given in the
                                        //   thesis; vwc tune trial 11: 0.20917)
  double hough_rho_px = 1.0;            // accumulator resolution in rho
  double hough_theta_deg = 0.25;        // accumulator resolution in theta
};

// A line in OpenCV's (rho, theta) convention over the v-disparity image (x = disparity index,
// y = row): x cos(theta) + y sin(theta) = rho. Theta in degrees.
struct HoughLine {
  double rho_px = 0;
  double theta_deg = 0;
  int votes = 0;
  double XAtRow(double row) const;  // disparity index where the line crosses a row
};

struct LineWindow {
  double theta_min_deg = 0, theta_max_deg = 180;
  // where an accepted line must cross the top and bottom rows (disparity index ranges)
  double top_min = 0, top_max = 255, bottom_min = 0, bottom_max = 255;
};

struct LineSearchResult {
  std::vector<std::uint8_t> edges;  // Canny output, rows x bins
  std::vector<HoughLine> lines;     // every Hough line, strongest first
  LineWindow window;                // what was accepted
  std::vector<HoughLine> accepted;  // lines inside the window, strongest first
  std::optional<HoughLine> chosen;  // the floor line: the strongest accepted one
};

LineWindow ComputeLineWindow(double tilt_deg, const Intrinsics& intrinsics,
                             DisplayRotation rotation, int rows, const LineSearchParams& params,
                             const VDisparityParams& vd);
// The v-disparity image Canny sees (rows x bins, 8 bits), the counts scaled as `scaling` says.
std::vector<std::uint8_t> ScaledCounts(const VDisparityMap& map, CountScaling scaling);
LineSearchResult FindFloorLine(const VDisparityMap& map, double tilt_deg,
                               const Intrinsics& intrinsics, DisplayRotation rotation,
                               const LineSearchParams& params, const VDisparityParams& vd);
// Whether a line lies inside the window: its angle, and where it crosses the top and the bottom
// of a map of `rows` rows (§3.1).
bool InsideWindow(const HoughLine& line, const LineWindow& window, int rows);

// --- steps 5-7: mask, RANSAC, classify -------------------------------------------------------

struct MaskParams {
  int half_width_bins = 2;         // a point is a candidate within +-2 disparity bins of the line
  bool all_accepted_lines = true;  // the mask draws every accepted line (PIPELINE.md step 5,
                                   //   "accepted line(s)"); false: the strongest one only
};

// PIPELINE.md step 5 (Listing 4.3): the points whose (row, disparity index) lies within
// +-half_width_bins of any of `lines`, in the input's order.
std::vector<std::int32_t> MaskCandidates(const OrganizedCloud& organized, const VDisparityMap& map,
                                         std::size_t point_count,
                                         const std::vector<HoughLine>& lines,
                                         const MaskParams& mask);

struct RansacParams {
  double distance_threshold_m = 0.03;  // RANSAC inlier distance (PCL SACSegmentation)
  int max_iterations = 200;
  int max_points = 3000;  // a deterministic stride sample of the input caps the cost of RANSAC
                          // (not in the thesis; the 30 % rule applies to the sample)
  double min_inlier_fraction = 0.3;  // the plane must hold >= 30 % of its input (§3.2.2)
  double min_height_m = 0.8;         // plane 0.8-1.3 m below the device (§3.1)
  double max_height_m = 1.3;
  double height_tolerance_m = 0.001;  // float rounding at the 0.8 and 1.3 m bounds
  double y_filter_m = -0.5;  // Y filter: candidates higher than this (device frame, y up) are
                             // dropped before RANSAC, e.g. table tops (§4.3.3)
};

struct ClassifyParams {
  double floor_band_m = 0.07;  // points within 7 cm of the plane are floor (§3.2.2)
};

enum class PlaneVerdict {
  kAccepted,
  kNoLine,         // the v-disparity found no floor line: everything is an obstacle (Fig. 3.1)
  kTooFewPoints,   // nothing (or fewer than 3 points) to fit
  kNotDominantY,   // the normal is not mostly vertical (a wall)
  kOutsideHeight,  // not 0.8-1.3 m below the device
  kTooFewInliers,  // under 30 % of the input
};
std::string_view VerdictName(PlaneVerdict v);

struct PlaneResult {
  PlaneVerdict verdict = PlaneVerdict::kNoLine;
  // n.p + d = 0 in the gravity frame, |n| = 1, n_y > 0; none when no plane was fitted (the
  // v-disparity method accepts its mask without one)
  std::optional<Eigen::Vector4f> coefficients;
  int input_points = 0;
  int inliers = 0;
  double height_m = 0;  // distance of the device above the plane
};

enum class PointLabel : std::uint8_t { kNoReturn = 0, kFloor = 1, kObstacle = 2 };

struct GroundDetectionParams {
  Method method;  // the registered method that runs (core/method_registry.h); first: combined
  VDisparityParams vdisparity;
  LineSearchParams line;
  MaskParams mask;
  RansacParams ransac;
  ClassifyParams classify;
  AdaptiveParams adaptive;  // only the adaptive method reads it
};

// Per stage wall-clock times of one frame, the rows of Tables 5.1 (milliseconds).
struct StageTimes {
  double organize_ms = 0, vdisparity_ms = 0, hough_ms = 0, filter_ms = 0;
  double ransac_ms = 0, transform_ms = 0, classify_ms = 0, total_ms = 0;
  // which rows of Table 5.1 this frame's times fill (a stage the method did not run has none)
  bool vdisparity_row = false, filter_row = false, ransac_row = false;
};

struct GroundDetectionResult {
  Method method;
  double tilt_deg = 0;
  OrganizedCloud organized;
  VDisparityMap vdisparity;
  LineSearchResult line;
  std::vector<std::int32_t> candidates;  // indices into the input cloud
  PlaneResult plane;
  std::vector<PointLabel> labels;             // per input point
  std::vector<Eigen::Vector3f> obstacles_gl;  // obstacle points, translated OpenGL world frame
  Eigen::Matrix3d R_gl_camera = Eigen::Matrix3d::Identity();
  StageTimes times;
};

// PCL's RANSAC plane segmentation as on the device (§4.3.3): the steps of SACSegmentation with
// SACMODEL_PLANE and SAC_RANSAC (optimised coefficients, then the refined plane's inliers) over
// x y z points; deterministic (PCL's fixed default seed). The coefficients are PCL's (a, b, c, d),
// empty when no plane was found.
struct PclPlane {
  std::vector<float> coefficients;
  int inliers = 0;
};
PclPlane SegmentPlanePcl(const std::vector<Eigen::Vector3f>& points, double distance_threshold_m,
                         int max_iterations);

// SegmentPlanePcl's plane as the methods judge it: a unit normal pointing up (n_y > 0), and its
// inliers; none for fewer than 3 points or no plane found.
struct UpPlane {
  Eigen::Vector4f coefficients = Eigen::Vector4f::Zero();
  int inliers = 0;
};
std::optional<UpPlane> FitUpPlane(const std::vector<Eigen::Vector3f>& cloud,
                                  double distance_threshold_m, int max_iterations);

// The checks of §4.3.3 in their order, each method with its own tests: level (the thesis: the
// normal's dominant axis is y), at the height, enough inliers. The first that fails names the
// verdict.
PlaneVerdict VerdictOf(bool level, bool at_height, bool enough_inliers);

// The gravity-aligned frame with OpenGL axes (y up) for a camera: from the device pose when it is
// known (keeps the world heading), else from gravity alone (heading of the camera's own axis).
Eigen::Matrix3d RotationGlCamera(const SensorFrame& frame);
// The same from a device pose alone: G <- W <- D <- C (core/frames.h).
Eigen::Matrix3d RotationGlCamera(const Eigen::Matrix4d& T_world_device);

// The start every method shares: method, tilt, R_gl_camera, every valid point an obstacle, and
// the organized image (step 1) with its time.
GroundDetectionResult BeginDetection(const SensorFrame& frame, Method method);

// Steps 2-5 of the thesis's pipeline over `r` (after BeginDetection): the v-disparity map, the
// floor line inside the window, and the mask's candidates. False when there is no floor line:
// then no floor (verdict kNoLine, Fig. 3.1).
bool FindLineCandidates(const SensorFrame& frame, const GroundDetectionParams& params,
                        GroundDetectionResult& r);
// Steps 6-7: RANSAC over r.candidates in the gravity frame with the plane's checks (§4.3.3), and
// the whole cloud classified by an accepted plane.
void FitAndClassify(const SensorFrame& frame, const GroundDetectionParams& params,
                    GroundDetectionResult& r);

// The stages the adaptive method shares (step 7, the labels and the obstacle cloud; step 5 is
// MaskCandidates above).
void ClassifyByPlane(const std::vector<PointXYZC>& points, const Eigen::Matrix3f& R,
                     const Eigen::Vector4f& plane, const ClassifyParams& params,
                     std::vector<PointLabel>& labels);
std::vector<PointLabel> InitialLabels(const std::vector<PointXYZC>& points);
std::vector<std::int32_t> AllValid(const std::vector<PointLabel>& labels);
// The points `indices` in the gravity frame (y up, device at the origin): a deterministic stride
// sample of at most max_points (all when max_points <= 0), and, with a Y filter, only those
// lower than y_filter_m (§4.3.3).
std::vector<Eigen::Vector3f> GravityFrameSample(const std::vector<PointXYZC>& points,
                                                const std::vector<std::int32_t>& indices,
                                                const Eigen::Matrix3f& R, int max_points,
                                                std::optional<double> y_filter_m = std::nullopt);
std::vector<Eigen::Vector3f> ObstaclesGl(const std::vector<PointXYZC>& points,
                                         const std::vector<PointLabel>& labels,
                                         const Eigen::Matrix3f& R);

// One frame by the method `params.method`, dispatched through the registry
// (core/method_registry.h), then its obstacle cloud (step 8) and total time. `state` carries
// what the method keeps between the frames of a sequence (adaptive's floor); null: the frame
// alone. The thesis's methods keep nothing.
GroundDetectionResult DetectGround(const SensorFrame& frame,
                                   const GroundDetectionParams& params = {},
                                   MethodState* state = nullptr);

}  // namespace vwc::core
