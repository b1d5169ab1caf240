// The evaluation's metrics (issue 4 §1): floor segmentation against the ground-truth walkable
// floor, obstacle recall, and the warning-level safety figures, per frame and pooled per scene.
// Everything pooled is kept as counts, so that shards of a sweep merge exactly.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/pipeline.h"
#include "eval/hazard_metrics.h"
#include "eval/timing_metrics.h"
#include "eval/true_polar_histogram.h"
#include "renderer/tof_model.h"

namespace vwc::eval {

// How points and frames are scored; written into every report.
struct ProtocolParams {
  double near_radius_m = 2.0;      // obstacle recall "within 2 m of the user" (issue 4 §1),
                                   // ground distance from the device
  core::TactileParams tactile;     // the front sector and the 1 m of the tactile module (§3.3.2)
  double warning_margin_m = 0.25;  // a false warning: the truth is clear beyond 1 m + this
  double floor_band_m = 0.07;      // the truth's floor band (UserFloor, issue 24): what lies this
                                   // close to the user's floor and rises no higher is floor, and
                                   // only what rises more is a tactile obstacle (§3.2.2's band)
  HazardProtocol hazard;           // drop-offs and stairs (eval/hazard_metrics.h)

  bool IsValid(std::string* error) const;
};

// A histogram of absolute errors: pooled medians that merge exactly (counts add up).
struct ErrorHistogram {
  static constexpr double kResolutionM = 0.005;  // bin width: medians resolved to 5 mm
  static constexpr double kMaxM = 10.0;          // larger errors land in the last bin
  std::vector<std::int64_t> counts;              // counts[b]: |errors| in [b, b + 1) * kResolutionM

  void Add(double error_m);
  void Merge(const ErrorHistogram& other);
  std::int64_t Total() const;
  // The lower median, as the centre of its bin; empty without samples.
  std::optional<double> Median() const;
};

// Why a frame's tactile verdict disagrees with the truth's (issue 24's truth audit), from the
// device's nearest obstacle in the front sector (its CPH, its heading) against the true one.
struct WarningCauses {
  std::int64_t missed_unseen = 0;    // missed: the device has no obstacle in front at all
  std::int64_t missed_boundary = 0;  // missed: it places the nearest within 1 m + margin
  std::int64_t missed_farther = 0;   // missed: its nearest is beyond that (the near one lost)
  std::int64_t false_phantom = 0;    // false: the truth has nothing in front at all
  std::int64_t false_nearer = 0;     // false: a true obstacle beyond 1 m + margin placed within
  void Add(const WarningCauses& o);
};

// Sums over frames (and seeds, scenes): everything a pooled metric is computed from.
struct Counts {
  std::int64_t frames = 0;
  std::int64_t valid_points = 0;     // valid returns (finite, z > 0)
  std::int64_t excluded_points = 0;  // flying pixels, and returns without a true surface
  // floor is the positive class, over the scored (valid, not excluded) points
  std::int64_t floor_tp = 0, floor_fp = 0, floor_fn = 0, floor_tn = 0;
  std::int64_t obstacles_near = 0, obstacles_near_detected = 0;  // true obstacles within 2 m
  std::int64_t steps = 0, steps_detected = 0;  // stair step points, and those called obstacle
  ErrorHistogram cph_error;                    // |CPH - true| per sector occupied in both
  std::int64_t missed_warnings = 0, false_warnings = 0, warning_frames_gt = 0;
  std::int64_t warning_frames_on = 0;  // frames the tactile module was on
  WarningCauses warning_causes;        // the missed and false warnings by cause
  double pipeline_ms = 0;  // timing: summed time of ground detection + CPH (not compared)
  TimingCounts timing;     // the virtual-clock runtime's warnings (eval/timing_metrics.h): results
  HazardCounts hazard;     // drop-offs and stairs (eval/hazard_metrics.h)

  void Add(const Counts& other);
};

// The figures of a report, from counts. Ratios are empty when their denominator is 0.
struct Metrics {
  std::optional<double> floor_iou, floor_precision, floor_recall, floor_f1;
  std::optional<double> obstacle_recall, obstacle_recall_2m, cph_error_m;
  std::optional<double> steps_obstacle_fraction;
  std::int64_t missed_warnings = 0, false_warnings = 0, warning_frames_gt = 0;
  double ms_per_frame = 0;
  std::int64_t timed_missed_warnings = 0;  // missed_warnings with the device's timing
  std::int64_t missed_approaches = 0;      // approaches without vibration (timing_metrics.h)
  TimingFigures timing;
  HazardFigures hazard;
  std::int64_t false_hazard_frames = 0;  // hazard reports while the truth has none
};
Metrics MetricsOf(const Counts& counts);
// A figure for a printed table: `format` (printf, one double) of the value, "-" when empty.
std::string FigureText(const std::optional<double>& x, const char* format = "%.3f");

// How a returned point is scored.
enum class TruthKind : std::uint8_t { kExcluded, kFloor, kObstacle };
struct ScoredTruth {
  TruthKind kind = TruthKind::kExcluded;
  bool near = false;  // a true obstacle within near_radius_m
  bool step = false;  // a stair step, up or down
};

// What the truth says about one frame, shared by every method run on it.
struct FrameTruth {
  std::vector<ScoredTruth> points;  // parallel to the frame's points
  TruePolarHistogram cph;
  double heading_deg = 0;     // the tactile heading (core::DeviceStateOf)
  bool asks_warning = false;  // a true obstacle within 1 m in the front sector
  bool clear = true;          // no obstacle and no drop within 1 m + margin in the front sector
  double front_m = 0;         // the nearest true obstacle in the front sector, +inf: none
};

// The truth of one simulated frame: per point its scored class, the true polar histogram and
// the tactile verdict of the truth (core::TactileTriggered on the true centroids).
// floor_z_m: the world height of the floor the user stands on (a scene's floor is z = 0,
// core/frames.h; HazardMap::SupportAt under the device after a step); NaN, or a frame without a
// pose: unknown, where every true obstacle counts and no other class is floor.
FrameTruth MakeFrameTruth(const core::SensorFrame& frame, const renderer::GroundTruth& truth,
                          const RayTable& rays, double max_range_m,
                          const core::PolarHistogramParams& cph, const ProtocolParams& protocol,
                          double floor_z_m = 0.0);

// One method's result on one frame against the truth: the frame's counts (frames = 1), and
// per sector the CPH's nearest distance (+inf where empty) for pictures.
struct FrameScore {
  Counts counts;
  std::vector<double> cph_m;
  bool tactile_on = false;
};
FrameScore ScoreFrame(const core::FrameResult& result, const FrameTruth& truth,
                      const core::PolarHistogramParams& cph, const ProtocolParams& protocol);

}  // namespace vwc::eval
