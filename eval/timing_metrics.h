// The device's timing as the user feels it (issue 10 §2): how long after the true nearest
// obstacle in the tactile sector comes within 1 m the phone vibrates, how close the obstacle is
// then, and the frames the virtual-clock runtime (core/virtual_clock_runtime.h) dropped. Pooled
// as sorted samples and counts, so that shards merge exactly.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "core/warnings.h"

namespace vwc::eval {

// What the truth says about the front of the device in one frame, at its capture time.
struct TruthSample {
  double time_s = 0;
  bool asks_warning = false;  // FrameTruth::asks_warning: a true obstacle within 1 m in front
  double front_m = 0;         // ground distance of the nearest true obstacle in the tactile
                              // sector, +inf when there is none
};

// Which episodes measure the device's reaction (issue 24): an approach starts at the last frame
// whose true front distance is beyond start_beyond_m (nothing in front counts), and only when the
// vibrator has been off for quiet_s before it; an episode entered any other way (the obstacle
// appears within 1.5 m, or the vibrator was on) says nothing about the delay.
struct ApproachParams {
  double start_beyond_m = 1.5;  // the obstacle beyond this at the approach's start
  double quiet_s = 1.0;         // the vibrator off for this long before it
  double min_delay_s = 0;       // the device's shortest capture-to-vibration time (its timing
                                // profile's ground + CPH stage times): a switch-on sooner than
                                // this after the onset comes from a frame taken before it
};

// Per scene and method, summed over seeds and scenes.
struct TimingCounts {
  std::vector<double> latency_s;              // per warned episode, ascending
  std::vector<double> distance_at_warning_m;  // per warned episode with an obstacle in front,
                                              // ascending
  std::int64_t episodes = 0;                  // runs of frames where the truth asks a warning
  std::int64_t missed_episodes = 0;  // of those, without vibration before the next (or the end)
  std::int64_t frames_dropped = 0;   // frames the ground worker never took
  std::int64_t missed_warnings = 0;  // frames where the truth asks and the timed vibrator is off
  // the approaches (ApproachParams): onset to the first switch-on at or after it, ascending
  std::vector<double> approach_latency_s;
  std::int64_t approaches = 0;         // episodes entered by an approach
  std::int64_t early_warnings = 0;     // of those, vibration on between its start and the onset
  std::int64_t missed_approaches = 0;  // of those, no vibration before the next onset (or the end)

  // Merging: counts add up, samples are pooled and sorted (any order gives the same result).
  void Add(const TimingCounts& other);
};

// The report's figures: nearest-rank percentiles of the samples; empty without samples.
struct TimingFigures {
  std::optional<double> latency_p50_s, latency_p95_s, latency_max_s;     // every episode
  std::optional<double> approach_p50_s, approach_p95_s, approach_max_s;  // the approaches
  std::optional<double> distance_min_m, distance_p5_m;
};
TimingFigures FiguresOf(const TimingCounts& counts);

// The p-quantile (0 < p <= 1) of ascending samples by nearest rank: the ceil(p n)-th smallest
// (p = 0.5: the lower median, as ErrorHistogram::Median).
std::optional<double> NearestRank(const std::vector<double>& ascending, double p);

// The ground distance of the nearest centroid in the tactile sector (the sector test of
// core::TactileTriggered, without the distance bound); +inf when none is in front or there is
// no heading.
double FrontDistanceM(const std::vector<Eigen::Vector4f>& centroids, double heading_deg,
                      const core::TactileParams& params);

// The timing of one run of a scene (one seed, one method): the truth of every frame in time
// order, the vibrator's changes from the runtime, and the frames it dropped.
//  - an episode starts at the first frame of a run where the truth asks a warning; its onset is
//    where the true front distance crosses warning_distance_m, linearly between that frame and
//    the previous one when the previous had a finite front distance, else the frame's time;
//  - its latency: the first switch-on at or after the onset and before the next episode's onset
//    (0 when the vibrator is on at the onset already); none before the next: a missed episode;
//  - the distance at warning: the true front distance at the switch-on, linear between the
//    frames around it (the one finite side when the other has nothing in front);
//  - missed warnings: frames asking a warning while the vibrator, as of their capture time, is
//    off;
//  - approaches (ApproachParams): of the episodes, those whose last frame beyond
//    start_beyond_m before the onset comes quiet_s or more after the first frame, with the
//    vibrator off for quiet_s before it. A switch-on between that frame and min_delay_s after
//    the onset is an early warning (the device warned of what the truth did not yet ask when the
//    frame was taken); otherwise its latency is the onset to the first switch-on before the next
//    onset, none: a missed approach.
TimingCounts TimingCountsOf(const std::vector<TruthSample>& truth,
                            const std::vector<core::VibrationChange>& changes,
                            std::int64_t frames_dropped, double warning_distance_m,
                            const ApproachParams& approach = {});

}  // namespace vwc::eval
