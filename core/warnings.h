// The warning modules (§3.3.2, §4.3.5): the interface of Listing 3.6 plus the device pose, the
// tactile (vibration) and the acoustic (radar) warning. The acoustic module decides what plays
// when and where; an AudioSink (sim/, OpenAL Soft) decides how.
#pragma once

#include <Eigen/Core>
#include <mutex>
#include <string_view>
#include <vector>

namespace vwc::core {

// What a warning module knows besides the centroids: the time and where the device looks.
struct DeviceState {
  double time_s = 0;
  // Heading of the optical axis in the translated OpenGL world frame: the angle beta of
  // atan2(z, x) of the axis projected on the ground, degrees in [0, 360) (the CPH's convention).
  double heading_deg = 270;                                   // looking along -z_G
  Eigen::Matrix4d T_gl_device = Eigen::Matrix4d::Identity();  // rotation only (translation removed)
};

// Heading (CPH angle, degrees) of a camera whose optical axis is `forward_gl` in the OpenGL world:
// atan2(z, x) of the axis projected on the ground, in [0, 360). NaN when the axis is vertical
// (its projection shorter than 1e-9): looking straight down or up has no heading.
double HeadingDeg(const Eigen::Vector3d& forward_gl);

// --- hazards -------------------------------------------------------------------------------

enum class HazardKind {
  kNone,
  kDrop,        // returns below the floor plane where the floor should continue
  kStepUp,      // the floor rises in steps (stairs up)
  kUnknownGap,  // the floor ends and nothing returns beyond it
};
std::string_view HazardKindName(HazardKind kind);

// What a frame says about the floor ahead.
struct Hazard {
  HazardKind kind = HazardKind::kNone;
  double distance_m = 0;   // ground distance from the device to where the floor ends
  double bearing_deg = 0;  // relative to the heading, negative = left (as SoundEvent)
  double confidence = 0;   // 0..1
  double drop_m = 0;       // how far below the plane the returns beyond the edge are (kDrop)
  Eigen::Vector3f position_gl = Eigen::Vector3f::Zero();  // the edge on the floor plane,
                                                          // translated OpenGL world, metres
  bool Present() const { return kind != HazardKind::kNone; }
};

// Listing 3.6, with the device state the modules of §3.3.2 need.
class WarningModule {
 public:
  virtual ~WarningModule() = default;
  virtual void Warn(const std::vector<Eigen::Vector4f>& centroids, const DeviceState& device) = 0;
  // Beyond the thesis (core/hazard.h): where the floor ahead ends, once per warning cycle after
  // Warn; a module that does not warn of hazards ignores it.
  virtual void WarnHazard(const Hazard& /*hazard*/, const DeviceState& /*device*/) {}
};

// --- tactile ------------------------------------------------------------------------------

struct TactileParams {
  double sector_half_width_deg = 10.0;  // bins facing the heading, +-10 deg (issue 3 default)
  double distance_m = 1.0;  // vibrate while the nearest obstacle is within 1 m (§3.3.2)
  // beyond the thesis: a hazard ahead (core/hazard.h) is a double pulse, felt apart from the
  // steady vibration of an obstacle, repeated while the hazard lasts
  double hazard_pulse_s = 0.08;   // each of the two pulses
  double hazard_gap_s = 0.08;     // the pause between them
  double hazard_repeat_s = 0.6;   // the pattern again after this, every third warning cycle
};

struct VibrationChange {
  double time_s = 0;
  bool on = false;
};

// One pulse of the hazard pattern (a double pulse is two of them).
struct HazardPulse {
  double start_s = 0;
  double duration_s = 0;
  HazardKind kind = HazardKind::kDrop;
};

// §3.3.2 "Vibrator Warning": on/off only, from the bins in front of the device. Each Warn call
// is one warning cycle at device.time_s; the vibrator starts off and a VibrationChange is
// recorded only when the state flips. Beyond the thesis, WarnHazard adds the hazard's double
// pulse (HazardPulses), at most every hazard_repeat_s. Thread safe: the getters return copies.
class TactileWarning : public WarningModule {
 public:
  explicit TactileWarning(TactileParams params = {}) : params_(params) {}
  void Warn(const std::vector<Eigen::Vector4f>& centroids, const DeviceState& device) override;
  void WarnHazard(const Hazard& hazard, const DeviceState& device) override;

  bool IsOn() const;
  std::vector<VibrationChange> Changes() const;  // every state change so far, in time order
  std::vector<HazardPulse> HazardPulses() const;  // every hazard pulse so far, in time order

 private:
  TactileParams params_;
  mutable std::mutex mutex_;
  bool on_ = false;
  std::vector<VibrationChange> changes_;
  std::vector<HazardPulse> pulses_;
  double last_pattern_s_ = -1e300;  // when the last double pulse started
};

// Whether an obstacle among the centroids is within the tactile sector and distance. Both bounds
// are inclusive: the centroid's direction atan2(Z, X) (its bin centre, Eq. 3.4) at most
// sector_half_width_deg from the heading, with wrap-around at 0/360, and its ground distance
// sqrt(X^2 + Z^2) at most distance_m (+1 um for the float round trip of Eq. 3.5-3.6). Inclusive
// because the CPH reports a sector's range rounded up: the bin i = 51 is at exactly 1 m and holds
// the ranges in (0.98, 1] m, so "<= 1 m" vibrates for every point within 1 m and for no other.
// Without a heading (NaN, the axis vertical) nothing is in front: false.
bool TactileTriggered(const std::vector<Eigen::Vector4f>& centroids, double heading_deg,
                      const TactileParams& params);

// --- acoustic -----------------------------------------------------------------------------

// What a sound event sounds like: the radar's burst (§3.3.2), or beyond the thesis the hazard's
// own tone, falling for a drop or a gap and rising for a step up (core/hazard.h).
enum class SoundKind { kObstacle, kHazardDrop, kHazardStepUp };

// One burst of the radar: a sound source at an obstacle's centroid (§3.3.2), or the hazard tone
// at the floor's edge.
struct SoundEvent {
  SoundKind kind = SoundKind::kObstacle;
  Eigen::Vector3f position_gl = Eigen::Vector3f::Zero();  // translated OpenGL world, metres
  int bin = 0;                                            // CPH sector k
  double distance_m = 0;                                  // ground distance to the centroid
  double relative_deg = 0;  // direction relative to the heading, (-180, 180], negative = left
  double start_s = 0;       // when the burst starts
  double duration_s = 0;    // how long it plays
};

// Where the events go: the OpenAL Soft sinks in sim/ (live, or loopback into a WAV file).
class AudioSink {
 public:
  virtual ~AudioSink() = default;
  virtual void Play(const SoundEvent& event, const DeviceState& device) = 0;
};

struct AcousticParams {
  double burst_s = 0.04;        // a short broadband burst per obstacle (§3.3.2: short, not a sine)
  double slot_s = 0.06;         // spacing of the bursts in the sweep: one after another
  double cycle_period_s = 0.2;  // one warning cycle, at the sensor's 5 FPS (§3.1): it holds
                                // floor(cycle_period_s / slot_s) = 3 slots (at least 1); a sweep
                                // with more obstacles goes on over the next cycles (round robin)
  double hazard_tone_s = 0.15;    // beyond the thesis: the hazard tone, longer than a burst
  double hazard_repeat_s = 0.6;   // and again after this while the hazard lasts
};

// Bursts that fit into one warning cycle: floor(cycle_period_s / slot_s), at least 1.
int RadarSlotsPerCycle(const AcousticParams& params);

// §3.3.2 "Acoustic Warning": one event per occupied bin, played one after another like a radar,
// in angular order relative to the heading (behind-left -> left -> front -> right -> behind-
// right, see RadarSchedule). Each Warn call is one warning cycle starting at device.time_s. When
// the whole sweep fits into a cycle it plays in full every cycle. When it does not, the module
// keeps a cursor (the relative angle of the last burst played) and each cycle plays the next
// RadarSlotsPerCycle bursts after it in angular order, wrapping around, so with a steady scene
// every occupied bin is heard within ceil(bins / slots) consecutive cycles (round robin, §3.3.2).
// The events go to the AudioSink (none with a null sink). Thread safe.
class AcousticWarning : public WarningModule {
 public:
  AcousticWarning(AudioSink* sink, AcousticParams params = {}) : sink_(sink), params_(params) {}
  void Warn(const std::vector<Eigen::Vector4f>& centroids, const DeviceState& device) override;
  // Beyond the thesis: the hazard tone at the floor's edge at the cycle's start, at most every
  // hazard_repeat_s while the hazard lasts.
  void WarnHazard(const Hazard& hazard, const DeviceState& device) override;

 private:
  // the bursts of this cycle: the whole sweep, or the next slots after the cursor
  std::vector<SoundEvent> NextCycle(const std::vector<SoundEvent>& sweep, double cycle_start_s);

  AudioSink* sink_;
  AcousticParams params_;
  std::mutex mutex_;
  bool has_cursor_ = false;  // a sweep is under way over several cycles
  double cursor_deg_ = 0;    // relative angle of the last burst played
  int cursor_bin_ = 0;       // and its bin (the tie break of the angular order)
  double last_hazard_s_ = -1e300;  // when the last hazard tone started
};

// The hazard tone's event (pure function, for tests): at the hazard's edge, starting at
// `start_s`, hazard_tone_s long, falling for a drop or a gap and rising for a step up.
SoundEvent HazardSound(const Hazard& hazard, double start_s, const AcousticParams& params);

// The full radar sweep of one cycle starting at `cycle_start_s` (pure function, for tests): one
// event per centroid, ascending in the angle relative to the heading, wrapped to (-180, 180]
// (ties by bin), starting at cycle_start_s + j * slot_s, burst_s long. In the OpenGL frame beta
// grows clockwise seen from above (x right, -z ahead: beta = 270 ahead, 0 right, 180 left), so
// the ascending relative angle sweeps from behind over the left, the front and the right. The
// sweep may run past the cycle; AcousticWarning plays the slots that fit. Without a heading
// (NaN) the angles are taken relative to beta = 0.
std::vector<SoundEvent> RadarSchedule(const std::vector<Eigen::Vector4f>& centroids,
                                      double heading_deg, double cycle_start_s,
                                      const AcousticParams& params);

}  // namespace vwc::core
