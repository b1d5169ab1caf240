// The hazard metrics of a run (issue 14): recall and false alarms frame by frame, and per
// approach to a hazard how far before it the first warning came. Pooled as counts and sorted
// samples, so that shards of a sweep merge exactly.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "core/warnings.h"

namespace vwc::eval {

// Where the walkable floor ahead ends, as the scene says.
struct TrueHazard {
  core::HazardKind kind = core::HazardKind::kNone;  // kDrop or kStepUp (never a gap: the
                                                    // geometry knows what is there)
  double distance_m = 0;                            // ground distance from the device
  double bearing_deg = 0;  // relative to the heading, negative = left (core::SoundEvent)
  double drop_m = 0;       // the fall (kDrop; +inf where there is no floor at all) or the rise
  bool Present() const { return kind != core::HazardKind::kNone; }
};

// How a run's hazards are scored.
struct HazardProtocol {
  double goal_drop_m = 0.15;           // the goal's drops: at least 0.15 m (issue 14)
  double goal_distance_m = 1.5;        // warned at least 1.5 m before the edge (issue 14)
  double false_range_margin_m = 0.3;   // a warning is false only when the truth has nothing
  double false_sector_margin_deg = 5;  //   within the range and sector widened by these
};

// One frame: the truth (strict, for recall; lenient, for false alarms) and what the device said.
struct HazardSample {
  TrueHazard truth;
  TrueHazard truth_lenient;
  core::Hazard detected;
};

// Per scene and method, summed over seeds and scenes.
struct HazardCounts {
  std::int64_t frames_gt = 0;          // frames with a true hazard ahead
  std::int64_t frames_detected = 0;    // of those, frames the device reported a hazard in
  std::int64_t frames_clear = 0;       // frames with no true hazard in the widened sector
  std::int64_t false_frames = 0;       // of those, frames the device reported a hazard in
  std::int64_t approaches = 0;         // runs of frames with a true hazard ahead
  std::int64_t approaches_warned = 0;  // of those, with a report in at least one frame
  std::int64_t goal_approaches =
      0;                      // approaches to drops >= goal_drop_m from beyond goal_distance_m
  std::int64_t goal_met = 0;  // of those, first warned at >= goal_distance_m
  std::vector<double> first_warning_m;   // per warned approach, the true distance at its first
                                         // report, ascending
  std::vector<double> distance_error_m;  // |reported - true distance| in frames with both,
                                         // ascending

  void Add(const HazardCounts& other);
};

struct HazardFigures {
  std::optional<double> recall;         // frames_detected / frames_gt
  std::optional<double> false_rate;     // false_frames / frames_clear
  std::optional<double> goal_fraction;  // goal_met / goal_approaches
  std::optional<double> first_warning_median_m, first_warning_min_m, distance_error_m;
};
HazardFigures FiguresOf(const HazardCounts& counts);

// The hazard counts of one run of a scene (one seed, one method), frames in time order.
HazardCounts HazardCountsOf(const std::vector<HazardSample>& samples,
                            const HazardProtocol& protocol = {});

}  // namespace vwc::eval
