#include "eval/hazard_metrics.h"

#include <algorithm>
#include <cmath>

#include "eval/timing_metrics.h"

namespace vwc::eval {

// --- metrics ----------------------------------------------------------------------------------

void HazardCounts::Add(const HazardCounts& o) {
  frames_gt += o.frames_gt, frames_detected += o.frames_detected;
  frames_clear += o.frames_clear, false_frames += o.false_frames;
  approaches += o.approaches, approaches_warned += o.approaches_warned;
  goal_approaches += o.goal_approaches, goal_met += o.goal_met;
  first_warning_m.insert(first_warning_m.end(), o.first_warning_m.begin(), o.first_warning_m.end());
  std::sort(first_warning_m.begin(), first_warning_m.end());
  distance_error_m.insert(distance_error_m.end(), o.distance_error_m.begin(),
                          o.distance_error_m.end());
  std::sort(distance_error_m.begin(), distance_error_m.end());
}

HazardFigures FiguresOf(const HazardCounts& c) {
  const auto ratio = [](std::int64_t a, std::int64_t b) -> std::optional<double> {
    if (b == 0) return std::nullopt;
    return static_cast<double>(a) / static_cast<double>(b);
  };
  HazardFigures f;
  f.recall = ratio(c.frames_detected, c.frames_gt);
  f.false_rate = ratio(c.false_frames, c.frames_clear);
  f.goal_fraction = ratio(c.goal_met, c.goal_approaches);
  f.first_warning_median_m = NearestRank(c.first_warning_m, 0.5);
  if (!c.first_warning_m.empty()) f.first_warning_min_m = c.first_warning_m.front();
  f.distance_error_m = NearestRank(c.distance_error_m, 0.5);
  return f;
}

HazardCounts HazardCountsOf(const std::vector<HazardSample>& samples, const HazardProtocol& p) {
  HazardCounts c;
  bool in_approach = false, warned = false, goal = false;
  // an approach ends: count whether and how early it was warned
  const auto close = [&] {
    if (!in_approach) return;
    c.approaches_warned += warned;
    in_approach = false;
  };
  for (const HazardSample& s : samples) {
    const bool said = s.detected.Present();
    // frame by frame: recall where the truth has a hazard, false alarms where it has none
    if (s.truth.Present()) {
      ++c.frames_gt, c.frames_detected += said;
      if (said) c.distance_error_m.push_back(std::abs(s.detected.distance_m - s.truth.distance_m));
    }
    if (!s.truth_lenient.Present()) ++c.frames_clear, c.false_frames += said;
    // approaches: runs of frames with a true hazard ahead
    if (!s.truth.Present()) {
      close();
      continue;
    }
    if (!in_approach) {
      in_approach = true, warned = false;
      ++c.approaches;
      goal = s.truth.kind == core::HazardKind::kDrop && s.truth.drop_m >= p.goal_drop_m &&
             s.truth.distance_m >= p.goal_distance_m;
      c.goal_approaches += goal;
    }
    if (said && !warned) {
      warned = true;
      c.first_warning_m.push_back(s.truth.distance_m);
      c.goal_met += goal && s.truth.distance_m >= p.goal_distance_m;
    }
  }
  close();
  std::sort(c.first_warning_m.begin(), c.first_warning_m.end());
  std::sort(c.distance_error_m.begin(), c.distance_error_m.end());
  return c;
}

}  // namespace vwc::eval
