#include "core/adaptive_ground.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/frames.h"
#include "core/ground_detection.h"
#include "core/method_registry.h"
#include "core/stage_timer.h"
#include "core/units.h"

namespace vwc::core {

namespace {

using Clock = StageClock;
constexpr double kMinRollDeg = 1.0;  // below 1 deg of roll the image is used as it is: the floor
                                     //   line bends by under one disparity bin across the image

// A level plane of the height histogram: its height below the device and its support.
struct Level {
  double height_m = 0;
  int support = 0;
};

// Points of the sample within `band_m` of a plane.
int Support(const std::vector<Eigen::Vector3f>& sample, const Eigen::Vector4f& plane,
            double band_m) {
  int n = 0;
  for (const Eigen::Vector3f& q : sample)
    n += std::abs(plane.head<3>().dot(q) + plane.w()) < band_m;
  return n;
}

// The level (gravity-normal) planes of the sample: local maxima of the support within
// +-peak_window_m in a height histogram, holding >= large_fraction of the sample; the lowest in
// the world (furthest below the device) first.
std::vector<Level> LevelPlanes(const std::vector<Eigen::Vector3f>& sample,
                               const AdaptiveParams& p) {
  const int bins = static_cast<int>(std::ceil((p.max_height_m - p.min_height_m) / p.bin_m));
  std::vector<int> counts(bins, 0);
  // 1. the histogram of heights below the device
  for (const Eigen::Vector3f& q : sample) {
    const int b = static_cast<int>(std::floor((-q.y() - p.min_height_m) / p.bin_m));
    if (b >= 0 && b < bins) ++counts[b];
  }
  // 2. each bin's support: the points within the peak window
  const int half = std::max(0, static_cast<int>(std::lround(p.peak_window_m / p.bin_m)) - 1);
  std::vector<int> support(bins, 0);
  for (int b = 0; b < bins; ++b)
    for (int k = std::max(0, b - half); k <= std::min(bins - 1, b + half); ++k)
      support[b] += counts[k];
  // 3. the large local maxima, from the lowest (a plateau counts once, at its lowest bin)
  const double large = p.large_fraction * static_cast<double>(sample.size());
  std::vector<Level> levels;
  for (int b = bins - 1; b >= 0; --b) {
    const bool below = b == bins - 1 || support[b] > support[b + 1];
    const bool above = b == 0 || support[b] >= support[b - 1];
    if (below && above && support[b] >= large && support[b] > 0)
      levels.push_back({p.min_height_m + (b + 0.5) * p.bin_m, support[b]});
  }
  return levels;
}

// Angle of a unit normal from the gravity frame's up axis, degrees.
double TiltFromUpDeg(const Eigen::Vector4f& plane) {
  return std::acos(std::clamp(static_cast<double>(plane.y()), -1.0, 1.0)) / kDegToRad;
}

// The floor a candidate expects: its height below the device, and the normal a fit may turn
// from by at most max_tilt_deg (gravity's up, or the tracked plane's normal).
struct Expected {
  double height_m = 0;
  Eigen::Vector3f normal = Eigen::Vector3f::UnitY();
  double max_tilt_deg = 0;
};

// Angle between a plane's unit normal and an expected unit normal, degrees.
double TiltFromDeg(const Eigen::Vector4f& plane, const Eigen::Vector3f& normal) {
  const double c = plane.head<3>().dot(normal);
  return std::acos(std::clamp(c, -1.0, 1.0)) / kDegToRad;
}

// A RANSAC plane of `cloud` (§4.3.3 PCL), if it is as level as expected and near the expected
// height.
std::optional<Eigen::Vector4f> LevelFit(const std::vector<Eigen::Vector3f>& cloud,
                                        const Expected& expected, double gate_m, double min_inliers,
                                        const GroundDetectionParams& g, PlaneResult& plane) {
  plane.input_points = static_cast<int>(cloud.size());
  plane.verdict = PlaneVerdict::kTooFewPoints;
  const std::optional<UpPlane> fit =
      FitUpPlane(cloud, g.ransac.distance_threshold_m, g.ransac.max_iterations);
  if (!fit) return std::nullopt;
  const Eigen::Vector4f c = fit->coefficients;
  plane.coefficients = c;
  plane.inliers = fit->inliers;
  plane.height_m = c.w();
  // level within max_tilt_deg, at the expected height, with enough inliers
  plane.verdict =
      VerdictOf(!(TiltFromDeg(c, expected.normal) > expected.max_tilt_deg),
                !(std::abs(c.w() - expected.height_m) > gate_m), !(fit->inliers < min_inliers));
  return plane.verdict == PlaneVerdict::kAccepted ? std::optional(c) : std::nullopt;
}

// Gravity in the display image (x right, y down): the display's axes in the camera frame follow
// ToDisplay's turn of the native image (core/ground_detection.cpp).
Eigen::Vector2d GravityInDisplay(const Eigen::Vector3d& g, DisplayRotation r) {
  switch (r) {
    case DisplayRotation::kRot90:
      return {-g.y(), g.x()};
    case DisplayRotation::kRot180:
      return {-g.x(), -g.y()};
    case DisplayRotation::kRot270:
      return {g.y(), -g.x()};
    default:
      return {g.x(), g.y()};
  }
}

// The principal point in the display image.
Eigen::Vector2d DisplayCentre(const Intrinsics& K, DisplayRotation r) {
  switch (r) {
    case DisplayRotation::kRot90:
      return {K.height_px - 1 - K.cy_px, K.cx_px};
    case DisplayRotation::kRot180:
      return {K.width_px - 1 - K.cx_px, K.height_px - 1 - K.cy_px};
    case DisplayRotation::kRot270:
      return {K.cy_px, K.width_px - 1 - K.cx_px};
    default:
      return {K.cx_px, K.cy_px};
  }
}

// Roll compensation: the organized image turned about the principal point so that gravity
// points straight down its rows (nearest pixel); a rolled floor's v-disparity line is straight
// again. Depth is unchanged by a turn about the optical axis.
OrganizedCloud Deroll(const OrganizedCloud& in, double roll_rad, const Eigen::Vector2d& centre) {
  OrganizedCloud out;
  out.width_px = in.width_px, out.height_px = in.height_px;
  out.z_m.assign(in.z_m.size(), std::numeric_limits<float>::quiet_NaN());
  out.point.assign(in.point.size(), -1);
  const double c = std::cos(roll_rad), s = std::sin(roll_rad);
  for (int row = 0; row < out.height_px; ++row)
    for (int col = 0; col < out.width_px; ++col) {
      // the source pixel: the output offset turned by the roll
      const double dx = col - centre.x(), dy = row - centre.y();
      const long u = std::lround(centre.x() + c * dx + s * dy);
      const long v = std::lround(centre.y() - s * dx + c * dy);
      if (u < 0 || v < 0 || u >= in.width_px || v >= in.height_px) continue;
      const std::size_t src = static_cast<std::size_t>(v) * in.width_px + u;
      const std::size_t dst = static_cast<std::size_t>(row) * out.width_px + col;
      out.z_m[dst] = in.z_m[src];
      out.point[dst] = in.point[src];
    }
  return out;
}

// The points of the sample within band_m of the level plane at height_m.
std::vector<Eigen::Vector3f> Band(const std::vector<Eigen::Vector3f>& sample, double height_m,
                                  double band_m) {
  std::vector<Eigen::Vector3f> out;
  for (const Eigen::Vector3f& q : sample)
    if (std::abs(q.y() + height_m) < band_m) out.push_back(q);
  return out;
}

// Roll compensation and the v-disparity line search, once per frame: the image turned so that
// gravity points down its rows, its v-disparity map, and the Hough lines of any floor from
// min_height_m to max_height_m (the geometric window, §3.1's border crossings).
OrganizedCloud SearchLines(const SensorFrame& frame, const GroundDetectionParams& g,
                           GroundDetectionResult& r) {
  const AdaptiveParams& a = g.adaptive;
  // roll compensation: turn the image so that gravity points down its rows
  auto t = Clock::now();
  const Eigen::Vector2d down = GravityInDisplay(frame.gravity_camera, frame.display_rotation);
  const double roll_rad = std::atan2(down.x(), down.y());
  OrganizedCloud derolled =
      std::abs(roll_rad) > kMinRollDeg * kDegToRad
          ? Deroll(r.organized, roll_rad, DisplayCentre(frame.intrinsics, frame.display_rotation))
          : r.organized;
  r.vdisparity = ComputeVDisparity(derolled, g.vdisparity);
  r.times.vdisparity_ms = MsSince(t);
  // Canny + Hough for every holding height the method allows, not 0.8-1.3 m
  t = Clock::now();
  LineSearchParams line = g.line;
  line.mode = WindowMode::kGeometric;
  line.min_height_m = a.min_height_m;
  line.max_height_m = a.max_height_m;
  r.line = FindFloorLine(r.vdisparity, r.tilt_deg, frame.intrinsics, frame.display_rotation, line,
                         g.vdisparity);
  r.times.hough_ms = MsSince(t);
  return derolled;
}

// The strongest found line where a floor height_m below (within window_height_ratio) would be.
std::optional<HoughLine> LineFor(const SensorFrame& frame, double height_m,
                                 const GroundDetectionParams& g, const GroundDetectionResult& r) {
  LineSearchParams line = g.line;
  line.mode = WindowMode::kGeometric;
  line.min_height_m = height_m / g.adaptive.window_height_ratio;
  line.max_height_m = height_m * g.adaptive.window_height_ratio;
  const LineWindow w = ComputeLineWindow(r.tilt_deg, frame.intrinsics, frame.display_rotation,
                                         r.vdisparity.rows, line, g.vdisparity);
  for (const HoughLine& l : r.line.accepted)
    if (InsideWindow(l, w, r.vdisparity.rows)) return l;
  return std::nullopt;
}

// Steps 5-6 for one height: the disparity mask of its line (Listing 4.3) and a level RANSAC
// plane of the candidates near that height.
std::optional<Eigen::Vector4f> LinePlane(const SensorFrame& frame, const OrganizedCloud& derolled,
                                         const HoughLine& line, const Expected& expected,
                                         const GroundDetectionParams& g, const Eigen::Matrix3f& R,
                                         GroundDetectionResult& r) {
  auto t = Clock::now();
  r.candidates = MaskCandidates(derolled, r.vdisparity, frame.points.size(), {line}, g.mask);
  r.times.filter_ms += MsSince(t);
  t = Clock::now();
  // the candidates as gravity-frame points (no Y filter: the window follows the estimated height)
  const std::vector<Eigen::Vector3f> cloud =
      GravityFrameSample(frame.points, r.candidates, R, g.adaptive.max_points);
  r.times.transform_ms += MsSince(t);
  t = Clock::now();
  const std::optional<Eigen::Vector4f> plane =
      LevelFit(cloud, expected, g.adaptive.height_gate_m,
               g.ransac.min_inlier_fraction * static_cast<double>(cloud.size()),  // §3.2.2: 30 %
               g, r.plane);
  r.times.ransac_ms += MsSince(t);
  return plane;
}

// The plane constrained to gravity: normal up, offset the mean height of the points within
// peak_window_m of height_m, accepted if they are an area and not a line: a wall's base or a
// stair riser cut at one height is a line in the ground plane (its smallest horizontal spread is
// the noise), a floor is not.
std::optional<Eigen::Vector4f> LevelPlaneAt(const std::vector<Eigen::Vector3f>& band,
                                            double height_m, double min_inliers,
                                            double min_spread_m, const GroundDetectionParams& g,
                                            PlaneResult& plane) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  Eigen::Matrix2d outer = Eigen::Matrix2d::Zero();
  double height_sum = 0;
  int n = 0;
  for (const Eigen::Vector3f& q : band) {
    if (std::abs(q.y() + height_m) >= g.adaptive.peak_window_m) continue;
    const Eigen::Vector2d xz(q.x(), q.z());
    sum += xz, outer += xz * xz.transpose(), height_sum += -q.y(), ++n;
  }
  if (n < std::max(3.0, min_inliers)) return std::nullopt;
  // the smallest horizontal spread of the points
  const Eigen::Vector2d mean = sum / n;
  const Eigen::Matrix2d covariance = outer / n - mean * mean.transpose();
  const double spread_m = std::sqrt(std::max(0.0, covariance.eigenvalues().real().minCoeff()));
  if (spread_m < min_spread_m) return std::nullopt;
  const Eigen::Vector4f level(0, 1, 0, static_cast<float>(height_sum / n));
  plane.verdict = PlaneVerdict::kAccepted;
  plane.coefficients = level, plane.height_m = level.w(), plane.inliers = n;
  return level;
}

// The gravity-constrained fit: RANSAC on the points near the estimated height, accepted only if
// level within max_fit_tilt_deg (no v-disparity line confirms it). The base of a wall or a stair
// riser is near the floor's height too, but vertical: when RANSAC takes such a plane, its points
// are set aside and RANSAC runs once more on the rest. A plane between the two (a floor strip
// joined to a riser's foot) is neither. Without a level RANSAC plane, the level plane itself
// (LevelPlaneAt).
std::optional<Eigen::Vector4f> GravityConstrainedPlane(
    const std::vector<Eigen::Vector3f>& level_band, const Expected& expected, double min_inliers,
    double min_spread_m, const GroundDetectionParams& g, GroundDetectionResult& r) {
  const auto t = Clock::now();
  std::optional<Eigen::Vector4f> fit;
  std::vector<Eigen::Vector3f> band = level_band;
  for (int attempt = 0; attempt < 2 && !fit; ++attempt) {
    // the band also holds risers and wall bases: the floor needs the support of a tracked plane,
    // not 30 % of the band
    fit = LevelFit(band, expected, g.adaptive.height_gate_m, min_inliers, g, r.plane);
    const bool vertical = r.plane.verdict == PlaneVerdict::kNotDominantY &&
                          TiltFromUpDeg(*r.plane.coefficients) > g.adaptive.max_normal_deg;
    if (fit || !vertical) break;
    // without the vertical plane's points
    const Eigen::Vector4f wall = *r.plane.coefficients;
    std::erase_if(band, [&](const Eigen::Vector3f& q) {
      return std::abs(wall.head<3>().dot(q) + wall.w()) < g.ransac.distance_threshold_m;
    });
  }
  // the level plane of the whole band: a vertical plane's cut removes floor points near it too
  if (!fit)
    fit = LevelPlaneAt(level_band, expected.height_m, min_inliers, min_spread_m, g, r.plane);
  r.times.ransac_ms += MsSince(t);
  return fit;
}

// The heights to try, in order, and whether the first is the tracked plane's.
struct Candidates {
  std::vector<double> heights_m;
  bool tracked = false;
};

// The tracked plane's height as this frame measures it: the level plane within height_gate_m of
// the prediction, else the prediction (the offset of a slightly tilted fit drifts from the
// floor's height under the device, and the pose's own drift adds to it).
double MeasuredTrackedHeight(const std::vector<Level>& levels, double predicted_m,
                             const AdaptiveParams& a) {
  double best_m = predicted_m, best_error_m = a.height_gate_m;
  for (const Level& l : levels)
    if (std::abs(l.height_m - predicted_m) < best_error_m)
      best_m = l.height_m, best_error_m = std::abs(l.height_m - predicted_m);
  return best_m;
}

// The heights to try, in order: the tracked plane's while it has support (unless a larger level
// plane lies well below it: then it was a desk or a seat), then the large level planes from the
// lowest (a desk or a seat is higher than the floor). While the tracked floor is seen, a level
// plane above it is the top of something on it (a step, a platform), not the floor.
Candidates CandidateHeights(const std::vector<Eigen::Vector3f>& sample,
                            const std::optional<Eigen::Vector4f>& prior, const AdaptiveParams& a) {
  const std::vector<Level> levels = LevelPlanes(sample, a);
  Candidates out;
  std::vector<double>& heights = out.heights_m;
  if (prior) {
    const double tracked_m = MeasuredTrackedHeight(levels, prior->w(), a);
    // support at the tracked height (level: a slightly tilted fit of a thin strip would miss it)
    const int seen = Support(sample, Eigen::Vector4f(0, 1, 0, tracked_m), a.track_gate_m);
    const bool lower_larger = !levels.empty() &&
                              levels.front().height_m > tracked_m + a.height_gate_m &&
                              levels.front().support > seen;
    out.tracked = seen > 0 && seen >= a.min_track_fraction * static_cast<double>(sample.size()) &&
                  !lower_larger;
    if (out.tracked) heights.push_back(tracked_m);
  }
  for (const Level& l : levels) {
    if (out.tracked && l.height_m < heights.front() - a.height_gate_m) continue;
    const bool tried = std::any_of(heights.begin(), heights.end(), [&](double h) {
      return std::abs(h - l.height_m) < a.height_gate_m;
    });
    if (!tried && static_cast<int>(heights.size()) < a.max_candidates)
      heights.push_back(l.height_m);
  }
  return out;
}

// The first candidate height whose floor is confirmed: by its v-disparity line, else by the
// gravity-constrained fit.
std::optional<Eigen::Vector4f> ConfirmedFloor(const SensorFrame& frame,
                                              const std::vector<Eigen::Vector3f>& sample,
                                              const std::vector<double>& heights,
                                              const std::optional<Eigen::Vector3f>& tracked_normal,
                                              const GroundDetectionParams& g,
                                              const Eigen::Matrix3f& R, GroundDetectionResult& r) {
  if (heights.empty()) return std::nullopt;
  const OrganizedCloud derolled = SearchLines(frame, g, r);
  for (std::size_t k = 0; k < heights.size(); ++k) {
    const double h = heights[k];
    // the tracked floor turns little from frame to frame; a new one is level up to a ramp
    const bool tracked = k == 0 && tracked_normal;
    const Eigen::Vector3f normal = tracked ? *tracked_normal : Eigen::Vector3f::UnitY();
    const double line_tilt_deg = tracked ? g.adaptive.max_fit_tilt_deg : g.adaptive.max_normal_deg;
    // the line search for that height on the de-rolled image
    if (const std::optional<HoughLine> line = LineFor(frame, h, g, r)) {
      r.line.chosen = line;
      if (auto plane = LinePlane(frame, derolled, *line, {h, normal, line_tilt_deg}, g, R, r))
        return plane;
    }
    // else the gravity-constrained fit on the points near it
    const double min_inliers =
        std::max<double>(g.adaptive.min_fit_points,
                         g.adaptive.min_track_fraction * static_cast<double>(sample.size()));
    // a tracked floor may be a strip before a step; a new one must be an area
    const double min_spread_m = tracked ? g.adaptive.min_tracked_spread_m : g.adaptive.min_spread_m;
    if (auto plane = GravityConstrainedPlane(Band(sample, h, g.adaptive.fit_band_m),
                                             {h, normal, g.adaptive.max_fit_tilt_deg}, min_inliers,
                                             min_spread_m, g, r))
      return plane;
  }
  return std::nullopt;
}

}  // namespace

std::optional<Eigen::Vector4f> FloorTracker::Predict(const SensorFrame& frame) const {
  if (!has_plane_) return std::nullopt;
  // the pose's translation, in the OpenGL world axes (core/frames.h)
  const Eigen::Vector3d t =
      frame.has_pose
          ? Eigen::Vector3d(RotationGlWorld() * frame.T_world_device.topRightCorner<3, 1>())
          : Eigen::Vector3d::Zero();
  const Eigen::Vector3d n = plane_gl_.head<3>();
  return Eigen::Vector4d(n.x(), n.y(), n.z(), plane_gl_.w() + n.dot(t)).cast<float>();
}

void FloorTracker::Update(const SensorFrame& frame, const std::optional<Eigen::Vector4f>& plane,
                          bool seen, int max_coast_frames) {
  // no floor, or a prior kept too long unseen: dropped (no stale plane)
  coasted_ = seen ? 0 : coasted_ + 1;
  if (!plane || coasted_ > max_coast_frames) {
    Reset();
    return;
  }
  // into the world's OpenGL axes without the device's translation
  const Eigen::Vector3d t =
      frame.has_pose
          ? Eigen::Vector3d(RotationGlWorld() * frame.T_world_device.topRightCorner<3, 1>())
          : Eigen::Vector3d::Zero();
  const Eigen::Vector4d p = plane->cast<double>();
  plane_gl_ = Eigen::Vector4d(p.x(), p.y(), p.z(), p.w() - p.head<3>().dot(t));
  has_plane_ = true;
}

GroundDetectionResult DetectGroundAdaptive(const SensorFrame& frame,
                                           const GroundDetectionParams& params,
                                           FloorTracker& tracker) {
  const AdaptiveParams& a = params.adaptive;
  // 1. organize (Eq. 4.1-4.3), and the valid points in the gravity frame
  GroundDetectionResult r = BeginDetection(frame, params.method);
  const Eigen::Matrix3f R = r.R_gl_camera.cast<float>();
  auto t = Clock::now();
  const std::vector<Eigen::Vector3f> sample =
      GravityFrameSample(frame.points, AllValid(r.labels), R, a.max_points);
  r.times.transform_ms = MsSince(t);
  // 2. the heights to try: the tracked plane's, then the large level planes from the lowest
  const std::optional<Eigen::Vector4f> prior = tracker.Predict(frame);
  const Candidates candidates = CandidateHeights(sample, prior, a);
  // 3. the floor confirmed by the line search or the gravity-constrained fit
  std::optional<Eigen::Vector4f> plane = ConfirmedFloor(
      frame, sample, candidates.heights_m,
      candidates.tracked ? std::optional(prior->head<3>().normalized().eval()) : std::nullopt,
      params, R, r);
  const bool seen = plane.has_value();
  if (!plane && prior && Band(sample, prior->w(), a.fit_band_m).size() < a.min_fit_points) {
    // 4. a hard frame (next to nothing near the tracked height): the tracked plane stands
    plane = prior;
    r.plane.verdict = PlaneVerdict::kAccepted;
    r.plane.coefficients = *prior, r.plane.height_m = prior->w();
    r.plane.input_points = static_cast<int>(sample.size());
  }
  // 5. the tracker keeps this frame's floor; a contradicted prior is kept unseen, not used
  tracker.Update(frame, plane ? plane : prior, seen, a.max_coast_frames);
  if (!tracker.HasPlane()) plane.reset();
  // 6. classify the whole cloud by the plane (§3.2.2: 7 cm)
  t = Clock::now();
  if (plane) ClassifyByPlane(frame.points, R, *plane, params.classify, r.labels);
  if (!plane && r.plane.verdict == PlaneVerdict::kAccepted)
    r.plane.verdict = PlaneVerdict::kTooFewPoints;
  r.times.classify_ms = MsSince(t);
  // the rows of Table 5.1 its times fill: the line search's always, the mask's with a line, the
  // RANSAC's when a fit had points
  r.times.vdisparity_row = true;
  r.times.filter_row = r.line.chosen.has_value();
  r.times.ransac_row = r.plane.input_points > 0;
  return r;
}

namespace {

GroundDetectionResult DetectAdaptive(const SensorFrame& frame, const GroundDetectionParams& params,
                                     MethodState& state) {
  // the floor tracked over this sequence's frames
  return DetectGroundAdaptive(frame, params, state.Get<FloorTracker>());
}

}  // namespace

const GroundMethod& AdaptiveMethod() {
  static const GroundMethod method{
      .name = "adaptive",
      .description =
          "ours: tracked holding height, roll compensation, gravity-constrained fit (issue 11)",
      .parameter_groups = {"vdisparity", "line", "mask", "ransac", "classify", "adaptive"},
      .state = "the floor plane, carried with the device pose (FloorTracker)",
      .vdisparity_image = true,
      .detect = DetectAdaptive,
  };
  return method;
}

}  // namespace vwc::core
