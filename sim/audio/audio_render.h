// What the warnings sound like, without OpenAL (§3.3.2): the radar burst, the distance gain law,
// where the events fall on the preview's sample timeline, and the vibration as a track and as a
// rumble. The OpenAL Soft sinks (sim/audio/audio_sink.h) play these; the tests measure them.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "core/warnings.h"

namespace vwc::sim {

// --- the burst ------------------------------------------------------------------------------

// §3.3.2: "various frequencies and not a simple sine wave", short enough for a sonar. Shaped
// noise: seeded white noise, high-passed, with a sharp raised-cosine onset (easy to place in
// time), an exponential decay (a percussive "tick") and a raised-cosine fade-out (no click).
struct BurstParams {
  double attack_s = 0.001;      // onset ramp: 1 ms, a transient the ear localises well
  double decay_time_s = 0.02;   // exponential decay time constant: 40 ms burst ends at -17 dB
  double release_s = 0.008;     // fade-out over the last 8 ms of the burst
  double highpass_hz = 250.0;   // one-pole high-pass: broadband, but clear of the rumble's band
  double peak = 0.5;            // peak amplitude at full gain: -6 dBFS, headroom for the HRTF
  std::uint64_t seed = 0x5eed;  // the noise is the same in every preview (DESIGN.md: seeded)
};

// One burst of `duration_s` (the event's, AcousticParams::burst_s = 40 ms by default) at
// `rate_hz`, mono, peak exactly params.peak. Same arguments, same samples.
std::vector<float> SynthesizeBurst(const BurstParams& params, double duration_s, int rate_hz);

// --- the hazard tone ------------------------------------------------------------------------

// Beyond the thesis (core/hazard.h): the floor's edge has its own timbre, a tone and not noise,
// so that it is never taken for an obstacle's tick: a glide between two pitches with its
// octave, falling for a drop or a gap (the floor goes down), rising for a step up.
struct HazardToneParams {
  double low_hz = 500.0;     // the glide's ends: well above the rumble, in the ear's best band
  double high_hz = 1000.0;   //   (one octave)
  double octave_gain = 0.3;  // the second harmonic, for a clearer pitch
  double fade_s = 0.01;      // raised-cosine ramps at both ends: no click
  double peak = 0.4;         // peak amplitude at full gain, under the bursts' 0.5
};

// One tone of `duration_s` at `rate_hz`, mono, peak at most params.peak; kObstacle gets the
// falling one too (the caller synthesises bursts for obstacles).
std::vector<float> SynthesizeHazardTone(const HazardToneParams& params, core::SoundKind kind,
                                        double duration_s, int rate_hz);

// --- the gain law ---------------------------------------------------------------------------

// Closer is louder (issue 5): gain = (near_m / clamp(d, near_m, far_m))^exponent, 1 at and
// within near_m. exponent 1 is the inverse-distance law of a point source in free field
// (-6 dB per doubling, 20 log10(3) = 9.54 dB between 1 m and 3 m); 2 doubles the contrast.
struct DistanceGainParams {
  double near_m = 0.5;    // full level within half a metre: nearer obstacles (the CPH sees
                          // from 0.2 m, Eq. 3.3) get no louder than the burst's -6 dBFS peak
  double far_m = 10.0;    // farther obstacles all sound like 10 m (-26 dB)
  double exponent = 1.0;  // inverse distance
};

double DistanceGain(double distance_m, const DistanceGainParams& params);

// --- the timeline ---------------------------------------------------------------------------

// The sample of simulated time `time_s` on a timeline starting at `origin_s` (rounded to the
// nearest sample, never before the first).
std::int64_t SampleAt(double time_s, double origin_s, int rate_hz);

// What happens at a sample of the loopback timeline: the listener turns to a new device pose, or
// a burst starts. `index` points into the poses or the events the step was made from.
struct TimelineStep {
  enum class Kind { kListener, kBurst };
  std::int64_t sample = 0;
  Kind kind = Kind::kListener;
  std::size_t index = 0;
};

// The order of the timeline: by sample; at the same sample the listener first (the burst hears
// the new pose), then by index, i.e. in the order recorded. A total order.
bool RendersBefore(const TimelineStep& a, const TimelineStep& b);

// The poses (at their time_s) and the events (at their start_s) in the order they are rendered
// (RendersBefore); steps at or after `end_sample` are dropped. `first_pose` and `first_event` are
// the indices of poses[0] and events[0] in the whole recording, for a sink that schedules what
// was recorded since it last looked.
std::vector<TimelineStep> ScheduleTimeline(std::span<const core::DeviceState> poses,
                                           std::span<const core::SoundEvent> events,
                                           double origin_s, int rate_hz, std::int64_t end_sample,
                                           std::size_t first_pose = 0, std::size_t first_event = 0);

// --- the vibration --------------------------------------------------------------------------

// The tactile module's changes as a track: `time_s` from the preview's start (the WAV's time),
// the vibrator off before the first change (TactileWarning starts off).
std::string VibrationCsv(const std::vector<core::VibrationChange>& changes, double origin_s);
nlohmann::json VibrationJson(const std::vector<core::VibrationChange>& changes, double origin_s,
                             double duration_s);

// The hazard's double pulses as a track: `start_s` from the preview's start, per pulse its
// duration and the hazard's kind (core::HazardKindName).
std::string HazardPulsesCsv(const std::vector<core::HazardPulse>& pulses, double origin_s);
nlohmann::json HazardPulsesJson(const std::vector<core::HazardPulse>& pulses, double origin_s);

// The vibrator heard: a low buzz on both channels while it is on (--vibration-audio).
struct RumbleParams {
  double fundamental_hz = 50.0;  // a motor's hum, with its 2nd and 3rd harmonics, below the
                                 // bursts' 250 Hz high-pass
  double amplitude = 0.1;        // peak -20 dBFS: under the bursts, above the silence
  double fade_s = 0.01;          // raised-cosine ramps at on and off
};

// The rumble as a mono loop for an OpenAL source that loops while the vibrator is on (the
// simulator window's buzz): whole periods of the fundamental, about 0.1 s, peak params.amplitude.
std::vector<float> RumbleLoop(const RumbleParams& params, int rate_hz);

// Adds the rumble to interleaved stereo `samples` (left, right) at `rate_hz`.
void MixRumble(const std::vector<core::VibrationChange>& changes, double origin_s, int rate_hz,
               const RumbleParams& params, std::vector<float>& samples);
// Adds the hazard's pulses, each a burst of the rumble at `params` (its own pitch, see
// HazardRumble), to interleaved stereo `samples`.
void MixHazardPulses(const std::vector<core::HazardPulse>& pulses, double origin_s, int rate_hz,
                     const RumbleParams& params, std::vector<float>& samples);
// The hazard pulses' rumble: a motor driven harder, an octave above the steady one.
inline RumbleParams HazardRumble() { return {100.0, 0.15, 0.005}; }

}  // namespace vwc::sim
