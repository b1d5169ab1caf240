#include "eval/timing_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vwc::eval {

namespace {

constexpr double kNone = std::numeric_limits<double>::infinity();

// Pools b into a, ascending.
void PoolSorted(std::vector<double>& a, const std::vector<double>& b) {
  a.insert(a.end(), b.begin(), b.end());
  std::sort(a.begin(), a.end());
}

// Whether the vibrator is on at time t_s: the last change at or before it.
bool OnAt(const std::vector<core::VibrationChange>& changes, double t_s) {
  bool on = false;
  for (const core::VibrationChange& c : changes) {
    if (c.time_s > t_s) break;
    on = c.on;
  }
  return on;
}

// When the true front distance crosses `limit_m` on the way into episode frame i.
double OnsetS(const std::vector<TruthSample>& truth, std::size_t i, double limit_m) {
  if (i == 0 || !std::isfinite(truth[i - 1].front_m) || !std::isfinite(truth[i].front_m))
    return truth[i].time_s;
  // linear between the previous frame (beyond the limit) and this one (within)
  const TruthSample &a = truth[i - 1], &b = truth[i];
  const double drop_m = a.front_m - b.front_m;
  if (!(drop_m > 0)) return b.time_s;
  const double f = std::clamp((a.front_m - limit_m) / drop_m, 0.0, 1.0);
  return a.time_s + f * (b.time_s - a.time_s);
}

// The true front distance at t_s, linear between the frames around it; +inf with nothing in
// front on either side.
double FrontAtM(const std::vector<TruthSample>& truth, double t_s) {
  // the last frame at or before t_s (the first frame before it)
  std::size_t j = 0;
  while (j + 1 < truth.size() && truth[j + 1].time_s <= t_s) ++j;
  const TruthSample& a = truth[j];
  if (j + 1 >= truth.size() || a.time_s >= t_s) return a.front_m;
  const TruthSample& b = truth[j + 1];
  if (!std::isfinite(a.front_m)) return b.front_m;
  if (!std::isfinite(b.front_m)) return a.front_m;
  const double f = (t_s - a.time_s) / (b.time_s - a.time_s);
  return a.front_m + f * (b.front_m - a.front_m);
}

// Whether the vibrator is on at any time in [from_s, to_s].
bool OnDuring(const std::vector<core::VibrationChange>& changes, double from_s, double to_s) {
  if (OnAt(changes, from_s)) return true;
  for (const core::VibrationChange& c : changes)
    if (c.on && c.time_s > from_s && c.time_s <= to_s) return true;
  return false;
}

// The approach into the episode starting at frame `first`: the time of the last frame before it
// with the true front beyond start_beyond_m, searched back to the last frame asking a warning;
// empty when there is none or when the quiet time before it lies before the first frame or holds
// a vibration.
std::optional<double> ApproachStartS(const std::vector<TruthSample>& truth, std::size_t first,
                                     const std::vector<core::VibrationChange>& changes,
                                     const ApproachParams& p) {
  for (std::size_t j = first; j-- > 0 && !truth[j].asks_warning;) {
    if (!(truth[j].front_m > p.start_beyond_m)) continue;
    const double start_s = truth[j].time_s;
    // the vibrator off for quiet_s before the approach, with frames to show it
    if (start_s - p.quiet_s < truth.front().time_s) return std::nullopt;
    if (OnDuring(changes, start_s - p.quiet_s, start_s)) return std::nullopt;
    return start_s;
  }
  return std::nullopt;
}

// The first switch-on at or after from_s and before to_s.
std::optional<double> FirstOnS(const std::vector<core::VibrationChange>& changes, double from_s,
                               double to_s) {
  for (const core::VibrationChange& c : changes)
    if (c.on && c.time_s >= from_s && c.time_s < to_s) return c.time_s;
  return std::nullopt;
}

// The approach into episode frame `first` (onset_s, the next episode's onset next_s), if it is
// one: an early warning, a latency or a missed approach.
void CountApproach(const std::vector<TruthSample>& truth, std::size_t first, double onset_s,
                   double next_s, const std::vector<core::VibrationChange>& changes,
                   const ApproachParams& p, TimingCounts& out) {
  const std::optional<double> start_s = ApproachStartS(truth, first, changes, p);
  if (!start_s) return;
  ++out.approaches;
  // vibration from a frame taken before the true crossing: an early warning, not a delay
  const double early_until_s = onset_s + p.min_delay_s - 1e-9;
  if (early_until_s > *start_s && OnDuring(changes, *start_s, early_until_s)) {
    ++out.early_warnings;
    return;
  }
  const std::optional<double> on_s = FirstOnS(changes, onset_s, next_s);
  if (!on_s) {
    ++out.missed_approaches;
    return;
  }
  out.approach_latency_s.push_back(*on_s - onset_s);
}

}  // namespace

void TimingCounts::Add(const TimingCounts& o) {
  PoolSorted(latency_s, o.latency_s);
  PoolSorted(distance_at_warning_m, o.distance_at_warning_m);
  episodes += o.episodes, missed_episodes += o.missed_episodes;
  frames_dropped += o.frames_dropped, missed_warnings += o.missed_warnings;
  PoolSorted(approach_latency_s, o.approach_latency_s);
  approaches += o.approaches, early_warnings += o.early_warnings;
  missed_approaches += o.missed_approaches;
}

std::optional<double> NearestRank(const std::vector<double>& ascending, double p) {
  if (ascending.empty()) return std::nullopt;
  // rank ceil(p n), 1-based, at least 1
  const auto n = static_cast<double>(ascending.size());
  const auto rank = static_cast<std::size_t>(std::max(1.0, std::ceil(p * n - 1e-9)));
  return ascending[std::min(rank, ascending.size()) - 1];
}

TimingFigures FiguresOf(const TimingCounts& c) {
  TimingFigures f;
  f.latency_p50_s = NearestRank(c.latency_s, 0.50);
  f.latency_p95_s = NearestRank(c.latency_s, 0.95);
  f.latency_max_s = NearestRank(c.latency_s, 1.0);
  f.approach_p50_s = NearestRank(c.approach_latency_s, 0.50);
  f.approach_p95_s = NearestRank(c.approach_latency_s, 0.95);
  f.approach_max_s = NearestRank(c.approach_latency_s, 1.0);
  f.distance_min_m =
      c.distance_at_warning_m.empty() ? std::nullopt : std::optional(c.distance_at_warning_m[0]);
  f.distance_p5_m = NearestRank(c.distance_at_warning_m, 0.05);
  return f;
}

double FrontDistanceM(const std::vector<Eigen::Vector4f>& centroids, double heading_deg,
                      const core::TactileParams& params) {
  // the tactile module's sector test, any distance
  core::TactileParams any_distance = params;
  any_distance.distance_m = kNone;
  double nearest_m = kNone;
  for (const Eigen::Vector4f& c : centroids)
    if (core::TactileTriggered({c}, heading_deg, any_distance))
      nearest_m =
          std::min(nearest_m, std::hypot(static_cast<double>(c.x()), static_cast<double>(c.z())));
  return nearest_m;
}

TimingCounts TimingCountsOf(const std::vector<TruthSample>& truth,
                            const std::vector<core::VibrationChange>& changes,
                            std::int64_t frames_dropped, double warning_distance_m,
                            const ApproachParams& approach) {
  TimingCounts out;
  out.frames_dropped = frames_dropped;
  // the episodes: the first frame of each run asking a warning, and its onset
  std::vector<double> onsets_s;
  std::vector<std::size_t> firsts;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    // missed warnings: the truth asks at capture time, the vibrator is off then
    if (truth[i].asks_warning && !OnAt(changes, truth[i].time_s)) ++out.missed_warnings;
    if (truth[i].asks_warning && (i == 0 || !truth[i - 1].asks_warning)) {
      onsets_s.push_back(OnsetS(truth, i, warning_distance_m));
      firsts.push_back(i);
    }
  }
  out.episodes = static_cast<std::int64_t>(onsets_s.size());
  for (std::size_t k = 0; k < onsets_s.size(); ++k) {
    const double onset_s = onsets_s[k];
    const double next_s = k + 1 < onsets_s.size() ? onsets_s[k + 1] : kNone;
    CountApproach(truth, firsts[k], onset_s, next_s, changes, approach, out);
    // vibration on at the onset already, or the first switch-on in the episode's window
    std::optional<double> on_s;
    if (OnAt(changes, onset_s)) on_s = onset_s;
    for (const core::VibrationChange& c : changes)
      if (!on_s && c.on && c.time_s >= onset_s && c.time_s < next_s) on_s = c.time_s;
    if (!on_s) {
      ++out.missed_episodes;
      continue;
    }
    out.latency_s.push_back(*on_s - onset_s);
    // how close the obstacle was then
    const double d_m = FrontAtM(truth, *on_s);
    if (std::isfinite(d_m)) out.distance_at_warning_m.push_back(d_m);
  }
  std::sort(out.latency_s.begin(), out.latency_s.end());
  std::sort(out.approach_latency_s.begin(), out.approach_latency_s.end());
  std::sort(out.distance_at_warning_m.begin(), out.distance_at_warning_m.end());
  return out;
}

}  // namespace vwc::eval
