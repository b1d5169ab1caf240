#include "eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scenes/scene.h"

namespace vwc::eval {

namespace {

std::optional<double> Ratio(std::int64_t numerator, std::int64_t denominator) {
  if (denominator <= 0) return std::nullopt;
  return static_cast<double>(numerator) / static_cast<double>(denominator);
}

bool IsStep(scenes::SemanticClass c) {
  return c == scenes::SemanticClass::kStairsUp || c == scenes::SemanticClass::kStairsDown;
}

// The scored class of one returned point (the protocol of the reports).
ScoredTruth ScoreTruthOf(const renderer::PointTruth& t, const TruePolarHistogram& cph,
                         const ProtocolParams& protocol) {
  ScoredTruth s;
  // flying pixels lie between two surfaces, on neither; returns without a surface are noise
  if (t.flying || t.semantic == scenes::SemanticClass::kNone) return s;
  // a level surface at the user's floor height is floor (UserFloor), whatever its class
  const bool floor_level = t.pixel < cph.floor_level.size() && cph.floor_level[t.pixel];
  s.kind = t.walkable || floor_level ? TruthKind::kFloor : TruthKind::kObstacle;
  s.step = IsStep(t.semantic);
  // near: the clean hit's ground distance from the device
  const float r_m = t.pixel < cph.ground_range_m.size() ? cph.ground_range_m[t.pixel] : NAN;
  s.near = s.kind == TruthKind::kObstacle && r_m <= protocol.near_radius_m;
  return s;
}

// The cause of a frame's missed or false warning: where the device puts the nearest obstacle in
// front (device_front_m, +inf: nothing) against the truth.
WarningCauses CausesOf(const Counts& c, const FrameTruth& truth, double device_front_m,
                       const ProtocolParams& protocol) {
  WarningCauses w;
  const double margin_m = protocol.tactile.distance_m + protocol.warning_margin_m;
  if (c.missed_warnings) {
    w.missed_unseen = !std::isfinite(device_front_m);
    w.missed_boundary = std::isfinite(device_front_m) && device_front_m <= margin_m;
    w.missed_farther = std::isfinite(device_front_m) && device_front_m > margin_m;
  }
  if (c.false_warnings) {
    w.false_phantom = !std::isfinite(truth.front_m);
    w.false_nearer = std::isfinite(truth.front_m);
  }
  return w;
}

}  // namespace

bool ProtocolParams::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(near_radius_m > 0)) return fail("near_radius_m must be positive");
  if (!(tactile.distance_m > 0)) return fail("tactile.distance_m must be positive");
  if (!(tactile.sector_half_width_deg >= 0 && tactile.sector_half_width_deg <= 180))
    return fail("tactile.sector_half_width_deg must be in [0, 180]");
  if (!(warning_margin_m >= 0)) return fail("warning_margin_m must not be negative");
  if (!(floor_band_m >= 0 && floor_band_m <= 1)) return fail("floor_band_m must be in [0, 1]");
  return true;
}

void ErrorHistogram::Add(double error_m) {
  // the bin of |error|, the last one open-ended
  const double e = std::min(std::abs(error_m), kMaxM);
  const auto last = static_cast<std::size_t>(kMaxM / kResolutionM);
  const auto bin = std::min(static_cast<std::size_t>(e / kResolutionM), last);
  if (counts.size() <= bin) counts.resize(bin + 1, 0);
  ++counts[bin];
}

void ErrorHistogram::Merge(const ErrorHistogram& other) {
  if (counts.size() < other.counts.size()) counts.resize(other.counts.size(), 0);
  for (std::size_t b = 0; b < other.counts.size(); ++b) counts[b] += other.counts[b];
}

std::int64_t ErrorHistogram::Total() const {
  std::int64_t n = 0;
  for (std::int64_t c : counts) n += c;
  return n;
}

std::optional<double> ErrorHistogram::Median() const {
  const std::int64_t n = Total();
  if (n == 0) return std::nullopt;
  // the lower median: the (n + 1) / 2-th smallest sample
  const std::int64_t rank = (n + 1) / 2;
  std::int64_t seen = 0;
  for (std::size_t b = 0; b < counts.size(); ++b) {
    seen += counts[b];
    if (seen >= rank) return (static_cast<double>(b) + 0.5) * kResolutionM;
  }
  return std::nullopt;
}

void WarningCauses::Add(const WarningCauses& o) {
  missed_unseen += o.missed_unseen, missed_boundary += o.missed_boundary;
  missed_farther += o.missed_farther;
  false_phantom += o.false_phantom, false_nearer += o.false_nearer;
}

void Counts::Add(const Counts& o) {
  frames += o.frames;
  valid_points += o.valid_points;
  excluded_points += o.excluded_points;
  floor_tp += o.floor_tp, floor_fp += o.floor_fp, floor_fn += o.floor_fn, floor_tn += o.floor_tn;
  obstacles_near += o.obstacles_near;
  obstacles_near_detected += o.obstacles_near_detected;
  steps += o.steps, steps_detected += o.steps_detected;
  cph_error.Merge(o.cph_error);
  missed_warnings += o.missed_warnings, false_warnings += o.false_warnings;
  warning_frames_gt += o.warning_frames_gt, warning_frames_on += o.warning_frames_on;
  warning_causes.Add(o.warning_causes);
  pipeline_ms += o.pipeline_ms;
  timing.Add(o.timing);
  hazard.Add(o.hazard);
}

std::string FigureText(const std::optional<double>& x, const char* format) {
  if (!x) return "-";
  char text[32];
  std::snprintf(text, sizeof text, format, *x);
  return text;
}

Metrics MetricsOf(const Counts& c) {
  Metrics m;
  // floor: IoU = TP / (TP + FP + FN), precision, recall and their harmonic mean
  m.floor_iou = Ratio(c.floor_tp, c.floor_tp + c.floor_fp + c.floor_fn);
  m.floor_precision = Ratio(c.floor_tp, c.floor_tp + c.floor_fp);
  m.floor_recall = Ratio(c.floor_tp, c.floor_tp + c.floor_fn);
  m.floor_f1 = Ratio(2 * c.floor_tp, 2 * c.floor_tp + c.floor_fp + c.floor_fn);
  // obstacles: true obstacles not called floor
  m.obstacle_recall = Ratio(c.floor_tn, c.floor_tn + c.floor_fp);
  m.obstacle_recall_2m = Ratio(c.obstacles_near_detected, c.obstacles_near);
  m.steps_obstacle_fraction = Ratio(c.steps_detected, c.steps);
  m.cph_error_m = c.cph_error.Median();
  m.missed_warnings = c.missed_warnings;
  m.false_warnings = c.false_warnings;
  m.warning_frames_gt = c.warning_frames_gt;
  m.ms_per_frame = c.frames > 0 ? c.pipeline_ms / static_cast<double>(c.frames) : 0.0;
  m.timed_missed_warnings = c.timing.missed_warnings;
  m.missed_approaches = c.timing.missed_approaches;
  m.timing = FiguresOf(c.timing);
  m.hazard = FiguresOf(c.hazard);
  m.false_hazard_frames = c.hazard.false_frames;
  return m;
}

FrameTruth MakeFrameTruth(const core::SensorFrame& frame, const renderer::GroundTruth& truth,
                          const RayTable& rays, double max_range_m,
                          const core::PolarHistogramParams& cph, const ProtocolParams& protocol,
                          double floor_z_m) {
  FrameTruth t;
  // the true histogram, in the frame the pipeline's CPH uses (core::RotationGlCamera), with the
  // floor the user stands on below the device
  const Eigen::Matrix3d R_gl_camera = core::RotationGlCamera(frame);
  const double height_m = frame.has_pose ? frame.T_world_device(2, 3) - floor_z_m : NAN;
  const UserFloor floor{height_m, protocol.floor_band_m};
  t.cph = ComputeTruePolarHistogram(truth.clean, truth.semantic, rays, R_gl_camera, max_range_m,
                                    cph, floor);
  // every point's scored class
  t.points.reserve(truth.points.size());
  for (const renderer::PointTruth& p : truth.points)
    t.points.push_back(ScoreTruthOf(p, t.cph, protocol));
  // the tactile rule on the truth: asks for a warning within 1 m, clear beyond 1 m + margin, of
  // obstacles and of drops (a vibration for a drop is no false warning, its absence no miss)
  t.heading_deg = core::DeviceStateOf(frame, R_gl_camera).heading_deg;
  const std::vector<Eigen::Vector4f> centroids = TrueCentroids(t.cph.nearest_m, cph);
  const std::vector<Eigen::Vector4f> drops = TrueCentroids(t.cph.drop_nearest_m, cph);
  t.asks_warning = core::TactileTriggered(centroids, t.heading_deg, protocol.tactile);
  core::TactileParams wide = protocol.tactile;
  wide.distance_m += protocol.warning_margin_m;
  t.clear = !core::TactileTriggered(centroids, t.heading_deg, wide) &&
            !core::TactileTriggered(drops, t.heading_deg, wide);
  t.front_m = FrontDistanceM(centroids, t.heading_deg, protocol.tactile);
  return t;
}

FrameScore ScoreFrame(const core::FrameResult& r, const FrameTruth& truth,
                      const core::PolarHistogramParams& cph, const ProtocolParams& protocol) {
  FrameScore s;
  Counts& c = s.counts;
  c.frames = 1;
  c.pipeline_ms = r.ground.times.total_ms + r.cph_ms;
  // the confusion matrix over the valid, scored points
  const std::vector<core::PointLabel>& labels = r.ground.labels;
  const std::size_t n = std::min(labels.size(), truth.points.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (labels[i] == core::PointLabel::kNoReturn) continue;
    ++c.valid_points;
    const ScoredTruth& t = truth.points[i];
    if (t.kind == TruthKind::kExcluded) {
      ++c.excluded_points;
      continue;
    }
    const bool said_floor = labels[i] == core::PointLabel::kFloor;
    const bool is_floor = t.kind == TruthKind::kFloor;
    c.floor_tp += said_floor && is_floor;
    c.floor_fp += said_floor && !is_floor;
    c.floor_fn += !said_floor && is_floor;
    c.floor_tn += !said_floor && !is_floor;
    c.obstacles_near += t.near;
    c.obstacles_near_detected += t.near && !said_floor;
    c.steps += t.step;
    c.steps_detected += t.step && !said_floor;
  }
  // the CPH against the truth, per sector occupied in both
  s.cph_m.resize(truth.cph.nearest_m.size());
  for (int k = 0; k < static_cast<int>(s.cph_m.size()); ++k) {
    s.cph_m[k] = k < r.cph.angle_bins ? r.cph.NearestDistanceM(k, cph)
                                      : std::numeric_limits<double>::infinity();
    if (std::isfinite(s.cph_m[k]) && std::isfinite(truth.cph.nearest_m[k]))
      c.cph_error.Add(s.cph_m[k] - truth.cph.nearest_m[k]);
  }
  // the tactile module against the truth's verdict
  s.tactile_on = core::TactileTriggered(r.cph.centroids, r.device.heading_deg, protocol.tactile);
  c.warning_frames_on = s.tactile_on;
  c.warning_frames_gt = truth.asks_warning;
  c.missed_warnings = truth.asks_warning && !s.tactile_on;
  c.false_warnings = s.tactile_on && truth.clear;
  c.warning_causes = CausesOf(
      c, truth, FrontDistanceM(r.cph.centroids, r.device.heading_deg, protocol.tactile), protocol);
  return s;
}

}  // namespace vwc::eval
