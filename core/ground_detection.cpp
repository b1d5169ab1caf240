#include "core/ground_detection.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "core/ivdep.h"
#include "core/method_registry.h"
#include "core/plane_model.h"
#include "core/stage_timer.h"
#include "core/units.h"

namespace vwc::core {

namespace {

using Clock = StageClock;

bool IsFinite(const PointXYZC& p) {
  return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.z_m);
}

// Native pixel (u, v) of a W x H image to the display orientation (clockwise rotation).
std::array<int, 2> ToDisplay(int u, int v, int w, int h, DisplayRotation r) {
  switch (r) {
    case DisplayRotation::kRot90:
      return {h - 1 - v, u};
    case DisplayRotation::kRot180:
      return {w - 1 - u, h - 1 - v};
    case DisplayRotation::kRot270:
      return {v, w - 1 - u};
    default:
      return {u, v};
  }
}

bool Transposed(DisplayRotation r) {
  return r == DisplayRotation::kRot90 || r == DisplayRotation::kRot270;
}

// Eq. 4.1-4.3 for every point: the native pixel v * w + u nearest to its projection, -1 for a
// point without a return or off the image. Branch-free, so that the loop vectorises; for
// col >= 0 truncation is floor, so (int)col is floor(col) wherever the point is kept.
std::vector<std::int32_t> NativePixels(const std::vector<PointXYZC>& points, const Intrinsics& K) {
  const int w = K.width_px, h = K.height_px;
  std::vector<std::int32_t> pixel(points.size());
  const PointXYZC* p = points.data();
  VWC_IVDEP
  for (std::size_t i = 0; i < points.size(); ++i) {
    // the distorted projection, in float quotients as the device's float cloud gives them
    const double x = p[i].x_m / p[i].z_m, y = p[i].y_m / p[i].z_m;
    const Eigen::Vector2d d = Distort(K, {x, y});
    const double col = K.fx_px * d.x() + K.cx_px + 0.5;
    const double row = K.fy_px * d.y() + K.cy_px + 0.5;
    // kept: a finite point in front of the camera whose nearest pixel is on the image
    const bool keep = std::isfinite(p[i].x_m) & std::isfinite(p[i].y_m) & (p[i].z_m > 0) &
                      (p[i].z_m <= std::numeric_limits<float>::max()) & (col >= 0) & (col < w) &
                      (row >= 0) & (row < h);
    const std::int32_t u = static_cast<std::int32_t>(keep ? col : 0.0);
    const std::int32_t v = static_cast<std::int32_t>(keep ? row : 0.0);
    pixel[i] = keep ? v * w + u : -1;
  }
  return pixel;
}

// Focal length and principal point along the display's rows (row = "v" of the display image).
std::array<double, 2> RowFocalAndCentre(const Intrinsics& K, DisplayRotation r) {
  switch (r) {
    case DisplayRotation::kRot90:
      return {K.fx_px, K.cx_px};
    case DisplayRotation::kRot180:
      return {K.fy_px, K.height_px - 1 - K.cy_px};
    case DisplayRotation::kRot270:
      return {K.fx_px, K.width_px - 1 - K.cx_px};
    default:
      return {K.fy_px, K.cy_px};
  }
}

// PIPELINE.md step 3: 1/z = (cos p (v - c)/f + sin p) / h, as a disparity index (Eq. 4.4).
double FloorIndexAtRow(double row, double tilt_deg, double height_m, double f, double c,
                       const VDisparityParams& vd) {
  const double p = tilt_deg * kDegToRad;
  const double inv_z = (std::cos(p) * (row - c) / f + std::sin(p)) / height_m;
  return vd.focal_baseline_m * inv_z * (vd.bins - 1);
}

// The slope of that line, as OpenCV's theta: x = a y + b has its normal at 180 - atan(a).
double FloorThetaDeg(double tilt_deg, double height_m, double f, const VDisparityParams& vd) {
  const double a =
      vd.focal_baseline_m * (vd.bins - 1) * std::cos(tilt_deg * kDegToRad) / (f * height_m);
  return 180.0 - std::atan(a) / kDegToRad;
}

// §3.2.2, §4.3.3: the plane with the most inliers, if it is the floor.
PlaneResult FitFloorPlane(const std::vector<Eigen::Vector3f>& cloud, const RansacParams& params) {
  PlaneResult result;
  result.input_points = static_cast<int>(cloud.size());
  result.verdict = PlaneVerdict::kTooFewPoints;
  const std::optional<UpPlane> fit =
      FitUpPlane(cloud, params.distance_threshold_m, params.max_iterations);
  if (!fit) return result;
  const Eigen::Vector4f& c = fit->coefficients;
  result.coefficients = c;
  result.inliers = fit->inliers;
  result.height_m = c.w();  // the device (origin) is d above the plane n.p + d = 0
  // the three checks of §4.3.3: dominant y, 0.8-1.3 m below the device, >= 30 % inliers
  result.verdict = VerdictOf(std::abs(c.y()) > std::abs(c.x()) && std::abs(c.y()) > std::abs(c.z()),
                             !(result.height_m < params.min_height_m - params.height_tolerance_m ||
                               result.height_m > params.max_height_m + params.height_tolerance_m),
                             !(result.inliers < params.min_inlier_fraction * result.input_points));
  return result;
}

// The disparity bins within +-half_width_bins of any of `lines`, per row: row r's flags are
// in_band[r * (bins + 1) + 1 + b] for bin b (slot 0 of a row stands for "no disparity"). A bin b
// is in a line's band when lo <= b <= hi, compared in float as the per-pixel test was.
std::vector<std::uint8_t> BandUnion(const VDisparityMap& map, int rows,
                                    const std::vector<HoughLine>& lines, const MaskParams& mask) {
  const std::size_t stride = static_cast<std::size_t>(map.bins) + 1;
  std::vector<std::uint8_t> in_band(static_cast<std::size_t>(rows) * stride, 0);
  for (const HoughLine& line : lines)
    for (int row = 0; row < rows; ++row) {
      // the line's disparity band on this row
      const double line_x = line.XAtRow(row);
      const float lo = static_cast<float>(line_x - mask.half_width_bins);
      const float hi = static_cast<float>(line_x + mask.half_width_bins);
      // the whole bins inside [lo, hi], clipped to the map (NaN bounds hold none)
      const float first = std::max(0.0f, std::ceil(lo));
      const float last = std::min(static_cast<float>(map.bins - 1), std::floor(hi));
      if (!(first <= last)) continue;
      std::uint8_t* row_band = &in_band[static_cast<std::size_t>(row) * stride + 1];
      std::fill(row_band + static_cast<int>(first), row_band + static_cast<int>(last) + 1, 1);
    }
  return in_band;
}

}  // namespace

bool InsideWindow(const HoughLine& line, const LineWindow& w, int rows) {
  const double top = line.XAtRow(0), bottom = line.XAtRow(rows - 1);
  return line.theta_deg >= w.theta_min_deg && line.theta_deg <= w.theta_max_deg &&
         top >= w.top_min && top <= w.top_max && bottom >= w.bottom_min && bottom <= w.bottom_max;
}

std::vector<Eigen::Vector3f> GravityFrameSample(const std::vector<PointXYZC>& points,
                                                const std::vector<std::int32_t>& indices,
                                                const Eigen::Matrix3f& R, int max_points,
                                                std::optional<double> y_filter_m) {
  std::vector<Eigen::Vector3f> cloud;
  // a deterministic stride sample when there are more than max_points
  const std::size_t stride =
      max_points > 0 ? std::max<std::size_t>(1, (indices.size() + max_points - 1) / max_points) : 1;
  cloud.reserve(indices.size() / stride + 1);
  for (std::size_t k = 0; k < indices.size(); k += stride) {
    const PointXYZC& p = points[indices[k]];
    const Eigen::Vector3f q = R * Eigen::Vector3f(p.x_m, p.y_m, p.z_m);
    if (!y_filter_m || q.y() < *y_filter_m) cloud.push_back(q);
  }
  return cloud;
}

std::optional<UpPlane> FitUpPlane(const std::vector<Eigen::Vector3f>& cloud,
                                  double distance_threshold_m, int max_iterations) {
  if (cloud.size() < 3) return std::nullopt;
  const PclPlane plane = SegmentPlanePcl(cloud, distance_threshold_m, max_iterations);
  if (plane.coefficients.size() != 4 || plane.inliers == 0) return std::nullopt;
  // the normal points up (n_y > 0), |n| = 1
  Eigen::Vector4f c(plane.coefficients[0], plane.coefficients[1], plane.coefficients[2],
                    plane.coefficients[3]);
  c /= c.head<3>().norm();
  if (c.y() < 0) c = -c;
  return UpPlane{c, plane.inliers};
}

PlaneVerdict VerdictOf(bool level, bool at_height, bool enough_inliers) {
  if (!level) return PlaneVerdict::kNotDominantY;
  if (!at_height) return PlaneVerdict::kOutsideHeight;
  if (!enough_inliers) return PlaneVerdict::kTooFewInliers;
  return PlaneVerdict::kAccepted;
}

std::vector<std::int32_t> MaskCandidates(const OrganizedCloud& organized, const VDisparityMap& map,
                                         std::size_t point_count,
                                         const std::vector<HoughLine>& lines,
                                         const MaskParams& mask) {
  // per row, the union of every line's disparity band: in_band[row * bins + b]
  const std::vector<std::uint8_t> in_band = BandUnion(map, organized.height_px, lines, mask);
  // on_line[i + 1]: point i lies on a line; slot 0 takes the pixels without a point. A point
  // has at most one pixel (Organize), so every pixel stores its flag without a branch. One pass
  // over the pixels, however many lines were accepted.
  std::vector<std::uint8_t> on_line(point_count + 1, 0);
  for (int row = 0; row < organized.height_px; ++row) {
    const std::uint8_t* row_band = &in_band[static_cast<std::size_t>(row) * (map.bins + 1)];
    const std::size_t begin = static_cast<std::size_t>(row) * organized.width_px;
    for (std::size_t px = begin; px < begin + organized.width_px; ++px) {
      // index -1 (no disparity) reads the row's slot 0, which is never in a band
      const int index = map.index[px];
      on_line[static_cast<std::size_t>(organized.point[px] + 1)] |= row_band[index + 1];
    }
  }
  // the points on the line, in the input's order
  std::vector<std::int32_t> candidates(point_count);
  std::size_t count = 0;
  for (std::size_t i = 0; i < point_count; ++i) {
    candidates[count] = static_cast<std::int32_t>(i);
    count += on_line[i + 1];
  }
  candidates.resize(count);
  return candidates;
}

// PIPELINE.md step 7: floor within the band of the plane, every other point an obstacle.
void ClassifyByPlane(const std::vector<PointXYZC>& points, const Eigen::Matrix3f& R,
                     const Eigen::Vector4f& plane, const ClassifyParams& params,
                     std::vector<PointLabel>& labels) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (labels[i] == PointLabel::kNoReturn) continue;
    const PointXYZC& p = points[i];
    const Eigen::Vector3f q = R * Eigen::Vector3f(p.x_m, p.y_m, p.z_m);
    const float distance = std::abs(plane.head<3>().dot(q) + plane.w());
    labels[i] = distance <= params.floor_band_m ? PointLabel::kFloor : PointLabel::kObstacle;
  }
}

// Every valid point starts as an obstacle; invalid ones have no return.
std::vector<PointLabel> InitialLabels(const std::vector<PointXYZC>& points) {
  std::vector<PointLabel> labels(points.size(), PointLabel::kObstacle);
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!IsFinite(points[i]) || !(points[i].z_m > 0)) labels[i] = PointLabel::kNoReturn;
  return labels;
}

std::vector<std::int32_t> AllValid(const std::vector<PointLabel>& labels) {
  std::vector<std::int32_t> indices;
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] != PointLabel::kNoReturn) indices.push_back(static_cast<std::int32_t>(i));
  return indices;
}

std::vector<Eigen::Vector3f> ObstaclesGl(const std::vector<PointXYZC>& points,
                                         const std::vector<PointLabel>& labels,
                                         const Eigen::Matrix3f& R) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    if (labels[i] == PointLabel::kObstacle)
      out.push_back(R * Eigen::Vector3f(points[i].x_m, points[i].y_m, points[i].z_m));
  return out;
}

GroundDetectionResult BeginDetection(const SensorFrame& frame, Method method) {
  GroundDetectionResult r;
  r.method = method;
  // the device's tilt and orientation from gravity, every valid point an obstacle for now
  r.tilt_deg = TiltDeg(frame.gravity_camera);
  r.R_gl_camera = RotationGlCamera(frame);
  r.labels = InitialLabels(frame.points);
  // step 1: organize (Eq. 4.1-4.3)
  const auto t = Clock::now();
  r.organized = OrganizeFrame(frame);
  r.times.organize_ms = MsSince(t);
  return r;
}

std::string_view VerdictName(PlaneVerdict v) {
  switch (v) {
    case PlaneVerdict::kAccepted:
      return "accepted";
    case PlaneVerdict::kNoLine:
      return "no_line";
    case PlaneVerdict::kTooFewPoints:
      return "too_few_points";
    case PlaneVerdict::kNotDominantY:
      return "not_dominant_y";
    case PlaneVerdict::kOutsideHeight:
      return "outside_0.8_1.3_m";
    case PlaneVerdict::kTooFewInliers:
      return "under_30_percent_inliers";
  }
  return "unknown";
}

double HoughLine::XAtRow(double row) const {
  const double t = theta_deg * kDegToRad;
  return (rho_px - row * std::sin(t)) / std::cos(t);
}

OrganizedCloud Organize(const std::vector<PointXYZC>& points, const Intrinsics& K,
                        DisplayRotation rotation) {
  const int w = K.width_px, h = K.height_px;
  // 1. every point's native pixel, -1 off the image (a branch-free pass the compiler vectorises)
  const std::vector<std::int32_t> pixel = NativePixels(points, K);
  // 2. turned to the display orientation (§4.4.1); the nearest point wins a shared pixel
  OrganizedCloud out;
  out.width_px = Transposed(rotation) ? h : w;
  out.height_px = Transposed(rotation) ? w : h;
  out.z_m.assign(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::quiet_NaN());
  out.point.assign(out.z_m.size(), -1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (pixel[i] < 0) continue;
    const auto [col, row] = ToDisplay(pixel[i] % w, pixel[i] / w, w, h, rotation);
    const std::size_t px = static_cast<std::size_t>(row) * out.width_px + col;
    if (out.point[px] < 0 || points[i].z_m < out.z_m[px]) {
      out.z_m[px] = points[i].z_m;
      out.point[px] = static_cast<std::int32_t>(i);
    }
  }
  return out;
}

OrganizedCloud OrganizeFrame(const SensorFrame& frame) {
  const int w = frame.grid_width_px, h = frame.grid_height_px;
  if (w <= 0 || h <= 0 || static_cast<std::size_t>(w) * h != frame.points.size())
    return Organize(frame.points, frame.intrinsics, frame.display_rotation);
  // an organized grid: point i is native pixel (i % w, i / w), turned for display
  OrganizedCloud out;
  out.width_px = Transposed(frame.display_rotation) ? h : w;
  out.height_px = Transposed(frame.display_rotation) ? w : h;
  out.z_m.assign(frame.points.size(), std::numeric_limits<float>::quiet_NaN());
  out.point.assign(frame.points.size(), -1);
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    const PointXYZC& p = frame.points[i];
    if (!IsFinite(p) || !(p.z_m > 0)) continue;
    const auto [col, row] =
        ToDisplay(static_cast<int>(i % w), static_cast<int>(i / w), w, h, frame.display_rotation);
    const std::size_t px = static_cast<std::size_t>(row) * out.width_px + col;
    out.z_m[px] = p.z_m;
    out.point[px] = static_cast<std::int32_t>(i);
  }
  return out;
}

VDisparityMap ComputeVDisparity(const OrganizedCloud& organized, const VDisparityParams& params) {
  VDisparityMap map;
  map.rows = organized.height_px;
  map.bins = params.bins;
  map.counts.assign(static_cast<std::size_t>(map.rows) * map.bins, 0);
  map.index.assign(organized.z_m.size(), -1);
  for (int row = 0; row < organized.height_px; ++row) {
    std::uint8_t* line = map.counts.data() + static_cast<std::size_t>(row) * map.bins;
    const std::size_t begin = static_cast<std::size_t>(row) * organized.width_px;
    for (std::size_t px = begin; px < begin + organized.width_px; ++px) {
      // Eq. 4.4 and Listing 4.2, counting with saturation instead of the listing's wrap
      const int index = DisparityIndex(organized.z_m[px], params);
      map.index[px] = static_cast<std::int16_t>(index);
      if (index >= 0 && line[index] < 255) ++line[index];
    }
  }
  return map;
}

LineWindow ComputeLineWindow(double tilt_deg, const Intrinsics& K, DisplayRotation rotation,
                             int rows, const LineSearchParams& params, const VDisparityParams& vd) {
  const auto [f, c] = RowFocalAndCentre(K, rotation);
  LineWindow w;
  // where a floor 0.8-1.3 m below would cross the top and bottom rows (§3.1, PIPELINE.md step 3)
  const double top_near = FloorIndexAtRow(0, tilt_deg, params.min_height_m, f, c, vd);
  const double top_far = FloorIndexAtRow(0, tilt_deg, params.max_height_m, f, c, vd);
  const double bottom_near = FloorIndexAtRow(rows - 1, tilt_deg, params.min_height_m, f, c, vd);
  const double bottom_far = FloorIndexAtRow(rows - 1, tilt_deg, params.max_height_m, f, c, vd);
  w.top_min = std::min(top_near, top_far) - params.border_tolerance_bins;
  w.top_max = std::max(top_near, top_far) + params.border_tolerance_bins;
  w.bottom_min = std::min(bottom_near, bottom_far) - params.border_tolerance_bins;
  w.bottom_max = std::max(bottom_near, bottom_far) + params.border_tolerance_bins;
  if (params.mode == WindowMode::kThesis) {
    // Eq. 3.1: angle = k * tilt + d, within +-1 deg
    const double theta = params.k * tilt_deg + params.d_deg;
    w.theta_min_deg = theta - params.window_deg;
    w.theta_max_deg = theta + params.window_deg;
  } else {
    // the slope of the floor line for the 0.8-1.3 m range, from the intrinsics and the tilt
    const double near = FloorThetaDeg(tilt_deg, params.min_height_m, f, vd);
    const double far = FloorThetaDeg(tilt_deg, params.max_height_m, f, vd);
    w.theta_min_deg = std::min(near, far) - params.geometric_margin_deg;
    w.theta_max_deg = std::max(near, far) + params.geometric_margin_deg;
  }
  return w;
}

std::string_view CountScalingName(CountScaling s) {
  return s == CountScaling::kLog ? "log" : "raw";
}

std::optional<CountScaling> CountScalingFromName(std::string_view name) {
  if (name == "raw") return CountScaling::kRaw;
  if (name == "log") return CountScaling::kLog;
  return std::nullopt;
}

std::vector<std::uint8_t> ScaledCounts(const VDisparityMap& map, CountScaling scaling) {
  if (scaling == CountScaling::kRaw) return map.counts;
  // 255 ln(1 + c) / ln(1 + c_max), one table entry per count
  const std::uint8_t max_count = *std::max_element(map.counts.begin(), map.counts.end());
  if (max_count == 0) return map.counts;
  std::array<std::uint8_t, 256> table{};
  for (int c = 0; c < 256; ++c)
    table[c] = static_cast<std::uint8_t>(
        std::lround(std::min(255.0, 255.0 * std::log1p(c) / std::log1p(max_count))));
  std::vector<std::uint8_t> out(map.counts.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = table[map.counts[i]];
  return out;
}

LineSearchResult FindFloorLine(const VDisparityMap& map, double tilt_deg, const Intrinsics& K,
                               DisplayRotation rotation, const LineSearchParams& params,
                               const VDisparityParams& vd) {
  LineSearchResult result;
  result.window = ComputeLineWindow(tilt_deg, K, rotation, map.rows, params, vd);
  // Canny on the v-disparity image keeps the most prominent lines (§3.2.1)
  std::vector<std::uint8_t> scaled = ScaledCounts(map, params.scaling);
  const cv::Mat image(map.rows, map.bins, CV_8U, scaled.data());
  cv::Mat edges;
  cv::Canny(image, edges, params.canny_low, params.canny_high);
  result.edges.assign(edges.datastart, edges.dataend);
  // Hough lines near the window (the window itself is checked below, to report rejections)
  const double lo = std::max(0.0, result.window.theta_min_deg - 5.0);
  const double hi = std::min(180.0, result.window.theta_max_deg + 5.0);
  std::vector<cv::Vec3f> lines;
  const int votes =
      std::max(5, static_cast<int>(std::lround(params.hough_votes_per_row * map.rows)));
  cv::HoughLines(edges, lines, params.hough_rho_px, params.hough_theta_deg * kDegToRad, votes, 0, 0,
                 lo * kDegToRad, hi * kDegToRad);
  for (const cv::Vec3f& l : lines)
    result.lines.push_back({l[0], l[1] / kDegToRad, static_cast<int>(l[2])});
  std::stable_sort(result.lines.begin(), result.lines.end(),
                   [](const HoughLine& a, const HoughLine& b) { return a.votes > b.votes; });
  // only lines where a floor 0.8-1.3 m below would be (§3.1)
  for (const HoughLine& l : result.lines)
    if (InsideWindow(l, result.window, map.rows)) result.accepted.push_back(l);
  if (!result.accepted.empty()) result.chosen = result.accepted.front();
  return result;
}

PclPlane SegmentPlanePcl(const std::vector<Eigen::Vector3f>& points, double distance_threshold_m,
                         int max_iterations) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points.size());
  for (const Eigen::Vector3f& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  // the steps of pcl::SACSegmentation::segment (SACMODEL_PLANE, SAC_RANSAC, optimised
  // coefficients, PCL 1.13), taken here so that the binary needs libpcl_sample_consensus only:
  // libpcl_segmentation pulls in libpcl_features and libpcl_filters, whose 160 000 eager
  // relocations cost every start of the process about 80 ms
  // 1. the plane model over every point, PCL's fixed seed (random = false), its inlier count
  //    vectorised (core/plane_model.h)
  auto model = std::make_shared<PlaneModel>(cloud, false);
  // 2. RANSAC at the threshold; PCL's default probability (0.99) is SACSegmentation's too
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, distance_threshold_m);
  ransac.setMaxIterations(max_iterations);
  if (!ransac.computeModel(0)) return {};
  // 3. the best hypothesis, refined by least squares over its inliers
  pcl::Indices inliers;
  ransac.getInliers(inliers);
  Eigen::VectorXf coefficients(model->getModelSize());
  ransac.getModelCoefficients(coefficients);
  Eigen::VectorXf refined(model->getModelSize());
  model->optimizeModelCoefficients(inliers, coefficients, refined);
  // 4. the inliers of the refined plane
  model->selectWithinDistance(refined, distance_threshold_m, inliers);
  return {std::vector<float>(refined.data(), refined.data() + refined.size()),
          static_cast<int>(inliers.size())};
}

Eigen::Matrix3d RotationGlCamera(const Eigen::Matrix4d& T_world_device) {
  // the pose keeps the world heading: G <- W <- D <- C (core/frames.h)
  return RotationGlWorld() * T_world_device.topLeftCorner<3, 3>() * RotationDeviceCamera();
}

Eigen::Matrix3d RotationGlCamera(const SensorFrame& frame) {
  if (frame.has_pose) return RotationGlCamera(frame.T_world_device);
  // gravity alone: y_G up, -z_G the optical axis projected on the ground
  const Eigen::Vector3d up = -frame.gravity_camera.normalized();
  Eigen::Vector3d forward = Eigen::Vector3d::UnitZ() - up.z() * up;
  if (forward.norm() < 1e-6)
    forward = Eigen::Vector3d::UnitY() - up.y() * up;  // looking straight down
  forward.normalize();
  const Eigen::Vector3d z_gl = -forward;
  const Eigen::Vector3d x_gl = up.cross(z_gl);
  Eigen::Matrix3d R;
  R.row(0) = x_gl.transpose();
  R.row(1) = up.transpose();
  R.row(2) = z_gl.transpose();
  return R;
}

bool FindLineCandidates(const SensorFrame& frame, const GroundDetectionParams& params,
                        GroundDetectionResult& r) {
  r.times.vdisparity_row = true;
  // step 2: v-disparity map
  auto t = Clock::now();
  r.vdisparity = ComputeVDisparity(r.organized, params.vdisparity);
  r.times.vdisparity_ms = MsSince(t);
  // step 3: Canny + Hough inside the window
  t = Clock::now();
  r.line = FindFloorLine(r.vdisparity, r.tilt_deg, frame.intrinsics, frame.display_rotation,
                         params.line, params.vdisparity);
  r.times.hough_ms = MsSince(t);
  // step 4: no line, no floor (Fig. 3.1)
  if (!r.line.chosen) {
    r.plane.verdict = PlaneVerdict::kNoLine;
    return false;
  }
  // step 5: the disparity mask gives the floor candidates (every accepted line, PIPELINE.md
  // step 5, or the strongest alone)
  t = Clock::now();
  const std::vector<HoughLine> mask_lines =
      params.mask.all_accepted_lines ? r.line.accepted : std::vector<HoughLine>{*r.line.chosen};
  r.candidates =
      MaskCandidates(r.organized, r.vdisparity, frame.points.size(), mask_lines, params.mask);
  r.times.filter_ms = MsSince(t);
  r.times.filter_row = true;
  return true;
}

void FitAndClassify(const SensorFrame& frame, const GroundDetectionParams& params,
                    GroundDetectionResult& r) {
  const Eigen::Matrix3f R = r.R_gl_camera.cast<float>();
  r.times.ransac_row = true;
  // step 6: RANSAC in the gravity frame
  auto t = Clock::now();
  const std::vector<Eigen::Vector3f> cloud = GravityFrameSample(
      frame.points, r.candidates, R, params.ransac.max_points, params.ransac.y_filter_m);
  r.times.transform_ms = MsSince(t);
  t = Clock::now();
  r.plane = FitFloorPlane(cloud, params.ransac);
  r.times.ransac_ms = MsSince(t);
  // step 7: classify the whole cloud by the plane
  t = Clock::now();
  if (r.plane.verdict == PlaneVerdict::kAccepted)
    ClassifyByPlane(frame.points, R, *r.plane.coefficients, params.classify, r.labels);
  r.times.classify_ms = MsSince(t);
}

GroundDetectionResult DetectGround(const SensorFrame& frame, const GroundDetectionParams& params,
                                   MethodState* state) {
  const auto start = Clock::now();
  // the method's labels and plane (core/method_registry.h), with this sequence's state or a
  // fresh one for a lone frame
  MethodState fresh;
  GroundDetectionResult r = MethodInfo(params.method).detect(frame, params, state ? *state : fresh);
  // step 8: the obstacle cloud of every method's labels
  r.obstacles_gl = ObstaclesGl(frame.points, r.labels, r.R_gl_camera.cast<float>());
  r.times.total_ms = MsSince(start);
  return r;
}

}  // namespace vwc::core
