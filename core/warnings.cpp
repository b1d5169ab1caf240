#include "core/warnings.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "core/units.h"

namespace vwc::core {

namespace {

constexpr double kDistanceToleranceM = 1e-6;  // float round trip of Eq. 3.5-3.6
constexpr double kAngleToleranceDeg = 1e-6;   // float round trip of Eq. 3.4, 3.6

// Degrees wrapped to [0, 360).
double Wrap360(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w < 0.0) w += 360.0;
  return w >= 360.0 ? 0.0 : w;
}

// Degrees wrapped to (-180, 180].
double WrapSigned(double deg) {
  const double w = Wrap360(deg);
  return w > 180.0 ? w - 360.0 : w;
}

// The CPH angle beta of a centroid: its bin centre (Eq. 3.4, 3.6).
double DirectionDeg(const Eigen::Vector4f& c) {
  return Wrap360(std::atan2(static_cast<double>(c.z()), static_cast<double>(c.x())) * kRadToDeg);
}

double GroundDistanceM(const Eigen::Vector4f& c) {
  return std::hypot(static_cast<double>(c.x()), static_cast<double>(c.z()));
}

// The angular order of the sweep: relative angle, then bin.
bool SweepsBefore(double a_deg, int a_bin, double b_deg, int b_bin) {
  return std::tie(a_deg, a_bin) < std::tie(b_deg, b_bin);
}

}  // namespace

double HeadingDeg(const Eigen::Vector3d& forward_gl) {
  // project the axis on the ground: (x, z)
  const double x = forward_gl.x(), z = forward_gl.z();
  if (x * x + z * z < 1e-18) return std::numeric_limits<double>::quiet_NaN();
  // the CPH's angle convention (Listing 4.4)
  return Wrap360(std::atan2(z, x) * kRadToDeg);
}

// --- hazards -------------------------------------------------------------------------------

std::string_view HazardKindName(HazardKind kind) {
  switch (kind) {
    case HazardKind::kNone:
      return "none";
    case HazardKind::kDrop:
      return "drop";
    case HazardKind::kStepUp:
      return "step_up";
    case HazardKind::kUnknownGap:
      return "unknown_gap";
  }
  return "none";
}

// --- tactile ------------------------------------------------------------------------------

bool TactileTriggered(const std::vector<Eigen::Vector4f>& centroids, double heading_deg,
                      const TactileParams& params) {
  if (!std::isfinite(heading_deg)) return false;
  for (const Eigen::Vector4f& c : centroids) {
    // in front: the bin centre within the sector around the heading (§3.3.2)
    const double off_deg = std::abs(WrapSigned(DirectionDeg(c) - heading_deg));
    const bool in_front = off_deg <= params.sector_half_width_deg + kAngleToleranceDeg;
    // near: within the warning distance on the ground (§3.3.2: 1 m)
    const bool near = GroundDistanceM(c) <= params.distance_m + kDistanceToleranceM;
    if (in_front && near) return true;
  }
  return false;
}

void TactileWarning::Warn(const std::vector<Eigen::Vector4f>& centroids,
                          const DeviceState& device) {
  const bool on = TactileTriggered(centroids, device.heading_deg, params_);
  std::lock_guard lock(mutex_);
  // the vibrator is switched only when the state changes
  if (on == on_) return;
  on_ = on;
  changes_.push_back({device.time_s, on});
}

bool TactileWarning::IsOn() const {
  std::lock_guard lock(mutex_);
  return on_;
}

std::vector<VibrationChange> TactileWarning::Changes() const {
  std::lock_guard lock(mutex_);
  return changes_;
}

void TactileWarning::WarnHazard(const Hazard& hazard, const DeviceState& device) {
  if (!hazard.Present()) return;
  std::lock_guard lock(mutex_);
  // once per hazard_repeat_s while the hazard lasts (a new one starts at once)
  if (device.time_s - last_pattern_s_ < params_.hazard_repeat_s) return;
  last_pattern_s_ = device.time_s;
  // the double pulse: on, off for the gap, on again
  pulses_.push_back({device.time_s, params_.hazard_pulse_s, hazard.kind});
  pulses_.push_back({device.time_s + params_.hazard_pulse_s + params_.hazard_gap_s,
                     params_.hazard_pulse_s, hazard.kind});
}

std::vector<HazardPulse> TactileWarning::HazardPulses() const {
  std::lock_guard lock(mutex_);
  return pulses_;
}

// --- acoustic -----------------------------------------------------------------------------

int RadarSlotsPerCycle(const AcousticParams& params) {
  if (!(params.slot_s > 0.0)) return std::numeric_limits<int>::max();
  // floor, with a little slack for quotients like 0.2 / 0.05 = 3.9999...
  const double slots = std::floor(params.cycle_period_s / params.slot_s + 1e-9);
  return static_cast<int>(std::clamp(slots, 1.0, 1e9));
}

std::vector<SoundEvent> RadarSchedule(const std::vector<Eigen::Vector4f>& centroids,
                                      double heading_deg, double cycle_start_s,
                                      const AcousticParams& params) {
  const double heading = std::isfinite(heading_deg) ? heading_deg : 0.0;
  // a sound source at every centroid (§3.3.2)
  std::vector<SoundEvent> sweep;
  sweep.reserve(centroids.size());
  for (const Eigen::Vector4f& c : centroids) {
    SoundEvent e;
    e.position_gl = c.head<3>();
    e.bin = static_cast<int>(std::lround(c.w()));
    e.distance_m = GroundDistanceM(c);
    e.relative_deg = WrapSigned(DirectionDeg(c) - heading);
    sweep.push_back(e);
  }
  // one after another like a radar: in angular order across the heading
  std::stable_sort(sweep.begin(), sweep.end(), [](const SoundEvent& a, const SoundEvent& b) {
    return SweepsBefore(a.relative_deg, a.bin, b.relative_deg, b.bin);
  });
  // a slot each
  for (std::size_t j = 0; j < sweep.size(); ++j) {
    sweep[j].start_s = cycle_start_s + static_cast<double>(j) * params.slot_s;
    sweep[j].duration_s = params.burst_s;
  }
  return sweep;
}

void AcousticWarning::Warn(const std::vector<Eigen::Vector4f>& centroids,
                           const DeviceState& device) {
  // the sweep over every occupied bin, and the part of it this cycle plays
  const std::vector<SoundEvent> cycle = NextCycle(
      RadarSchedule(centroids, device.heading_deg, device.time_s, params_), device.time_s);
  // the sink decides how it sounds (HRTF, §3.3.2)
  if (sink_ == nullptr) return;
  for (const SoundEvent& e : cycle) sink_->Play(e, device);
}

void AcousticWarning::WarnHazard(const Hazard& hazard, const DeviceState& device) {
  if (!hazard.Present()) return;
  {
    std::lock_guard lock(mutex_);
    // once per hazard_repeat_s while the hazard lasts
    if (device.time_s - last_hazard_s_ < params_.hazard_repeat_s) return;
    last_hazard_s_ = device.time_s;
  }
  if (sink_ != nullptr) sink_->Play(HazardSound(hazard, device.time_s, params_), device);
}

SoundEvent HazardSound(const Hazard& hazard, double start_s, const AcousticParams& params) {
  SoundEvent e;
  e.kind = hazard.kind == HazardKind::kStepUp ? SoundKind::kHazardStepUp : SoundKind::kHazardDrop;
  e.position_gl = hazard.position_gl;
  e.bin = -1;  // not a CPH sector
  e.distance_m = hazard.distance_m;
  e.relative_deg = hazard.bearing_deg;
  e.start_s = start_s;
  e.duration_s = params.hazard_tone_s;
  return e;
}

std::vector<SoundEvent> AcousticWarning::NextCycle(const std::vector<SoundEvent>& sweep,
                                                   double cycle_start_s) {
  const auto slots = static_cast<std::size_t>(RadarSlotsPerCycle(params_));
  std::lock_guard lock(mutex_);
  // the whole sweep fits into the cycle: play all of it
  if (sweep.size() <= slots) {
    has_cursor_ = false;
    return sweep;
  }
  // round robin: start after the last burst played, in angular order (wrapping to the first)
  std::size_t first = 0;
  while (has_cursor_ && first < sweep.size() &&
         !SweepsBefore(cursor_deg_, cursor_bin_, sweep[first].relative_deg, sweep[first].bin))
    ++first;
  // the next slots, retimed into this cycle
  std::vector<SoundEvent> cycle;
  for (std::size_t j = 0; j < slots; ++j) {
    SoundEvent e = sweep[(first + j) % sweep.size()];
    e.start_s = cycle_start_s + static_cast<double>(j) * params_.slot_s;
    cycle.push_back(e);
  }
  // remember where the sweep stopped
  has_cursor_ = true;
  cursor_deg_ = cycle.back().relative_deg;
  cursor_bin_ = cycle.back().bin;
  return cycle;
}

}  // namespace vwc::core
