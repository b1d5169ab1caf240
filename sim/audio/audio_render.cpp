#include "sim/audio/audio_render.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

namespace vwc::sim {

namespace {

// SplitMix64: a portable generator, so the burst is the same on every standard library.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  // uniform in [-1, 1), from the top 24 bits
  float Uniform() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return static_cast<float>(z >> 40) * (2.0f / 16777216.0f) - 1.0f;
  }

 private:
  std::uint64_t state_;
};

// Raised cosine from 0 (x <= 0) to 1 (x >= 1).
double RaisedCosine(double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  return 0.5 - 0.5 * std::cos(M_PI * x);
}

// The burst's envelope at t of a burst `duration_s` long.
double BurstEnvelope(const BurstParams& p, double t, double duration_s) {
  const double attack = p.attack_s > 0 ? RaisedCosine(t / p.attack_s) : 1.0;
  const double release = p.release_s > 0 ? RaisedCosine((duration_s - t) / p.release_s) : 1.0;
  const double decay = p.decay_time_s > 0 ? std::exp(-t / p.decay_time_s) : 1.0;
  return attack * decay * release;
}

// The rumble's waveform at t: a fundamental with its 2nd and 3rd harmonics, peak 1 (the sum's
// maximum is 1.38757).
double Buzz(double f_hz, double t) {
  const double w = 2.0 * M_PI * f_hz * t;
  return (std::sin(w) + 0.5 * std::sin(2.0 * w) + 0.25 * std::sin(3.0 * w)) / 1.38757;
}

// The vibrator's on intervals [on, off) in samples; one still on at the end ends at `end`.
std::vector<std::pair<std::int64_t, std::int64_t>> OnIntervals(
    const std::vector<core::VibrationChange>& changes, double origin_s, int rate_hz,
    std::int64_t end) {
  std::vector<std::pair<std::int64_t, std::int64_t>> out;
  bool on = false;  // TactileWarning starts off
  std::int64_t since = 0;
  for (const core::VibrationChange& c : changes) {
    if (c.on == on) continue;
    const std::int64_t s = SampleAt(c.time_s, origin_s, rate_hz);
    if (on) out.push_back({since, s});
    on = c.on, since = s;
  }
  if (on) out.push_back({since, end});
  return out;
}

// Seconds rounded to the microsecond, as in the CSV.
double Microseconds(double s) { return std::round(s * 1e6) / 1e6; }

}  // namespace

// --- the burst ------------------------------------------------------------------------------

std::vector<float> SynthesizeBurst(const BurstParams& p, double duration_s, int rate_hz) {
  const auto n =
      static_cast<std::size_t>(std::max<std::int64_t>(SampleAt(duration_s, 0, rate_hz), 1));
  const double dt = 1.0 / rate_hz;
  // white noise from the seed, through a one-pole high-pass (RC = 1 / (2 pi f))
  SplitMix64 rng(p.seed);
  const double rc = 1.0 / (2.0 * M_PI * p.highpass_hz);
  const double a = rc / (rc + dt);
  std::vector<double> x(n);
  double prev_in = 0, prev_out = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double in = rng.Uniform();
    prev_out = a * (prev_out + in - prev_in);
    prev_in = in;
    // shaped by the envelope
    x[i] = prev_out * BurstEnvelope(p, (static_cast<double>(i) + 0.5) * dt, duration_s);
  }
  // normalised to the peak
  double peak = 0;
  for (double v : x) peak = std::max(peak, std::abs(v));
  std::vector<float> out(n);
  for (std::size_t i = 0; i < n; ++i)
    out[i] = static_cast<float>(peak > 0 ? x[i] * p.peak / peak : 0);
  return out;
}

// --- the gain law ---------------------------------------------------------------------------

double DistanceGain(double distance_m, const DistanceGainParams& p) {
  // clamped to [near, far]: full gain within near_m
  const double d = std::clamp(distance_m, p.near_m, std::max(p.near_m, p.far_m));
  return std::pow(p.near_m / d, p.exponent);
}

// --- the timeline ---------------------------------------------------------------------------

std::int64_t SampleAt(double time_s, double origin_s, int rate_hz) {
  return std::max<std::int64_t>(0, std::llround((time_s - origin_s) * rate_hz));
}

bool RendersBefore(const TimelineStep& a, const TimelineStep& b) {
  return std::tie(a.sample, a.kind, a.index) < std::tie(b.sample, b.kind, b.index);
}

std::vector<TimelineStep> ScheduleTimeline(std::span<const core::DeviceState> poses,
                                           std::span<const core::SoundEvent> events,
                                           double origin_s, int rate_hz, std::int64_t end_sample,
                                           std::size_t first_pose, std::size_t first_event) {
  std::vector<TimelineStep> steps;
  // every pose at its time, every burst at its start, nothing from the end on
  auto add = [&](double time_s, TimelineStep::Kind kind, std::size_t index) {
    const std::int64_t sample = SampleAt(time_s, origin_s, rate_hz);
    if (sample < end_sample) steps.push_back({sample, kind, index});
  };
  for (std::size_t i = 0; i < poses.size(); ++i)
    add(poses[i].time_s, TimelineStep::Kind::kListener, first_pose + i);
  for (std::size_t i = 0; i < events.size(); ++i)
    add(events[i].start_s, TimelineStep::Kind::kBurst, first_event + i);
  // in the order they are rendered
  std::sort(steps.begin(), steps.end(), RendersBefore);
  return steps;
}

// --- the vibration --------------------------------------------------------------------------

std::vector<float> SynthesizeHazardTone(const HazardToneParams& p, core::SoundKind kind,
                                        double duration_s, int rate_hz) {
  const std::int64_t n = SampleAt(duration_s, 0, rate_hz);
  std::vector<float> out(static_cast<std::size_t>(n));
  const bool rising = kind == core::SoundKind::kHazardStepUp;
  double phase = 0, peak = 0;
  for (std::int64_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / rate_hz, x = n > 1 ? double(i) / double(n - 1) : 0;
    // the pitch glides exponentially (evenly in octaves) from one end to the other
    const double f_hz = rising ? p.low_hz * std::pow(p.high_hz / p.low_hz, x)
                               : p.high_hz * std::pow(p.low_hz / p.high_hz, x);
    phase += 2 * M_PI * f_hz / rate_hz;
    // ramps at both ends
    const double ramp = p.fade_s > 0 ? RaisedCosine(std::min(t, duration_s - t) / p.fade_s) : 1.0;
    const double v = ramp * (std::sin(phase) + p.octave_gain * std::sin(2 * phase));
    out[static_cast<std::size_t>(i)] = static_cast<float>(v);
    peak = std::max(peak, std::abs(v));
  }
  // scaled to the peak
  if (peak > 0)
    for (float& v : out) v = static_cast<float>(v * p.peak / peak);
  return out;
}

std::string VibrationCsv(const std::vector<core::VibrationChange>& changes, double origin_s) {
  std::string csv = "time_s,on\n";
  char line[64];
  for (const core::VibrationChange& c : changes) {
    std::snprintf(line, sizeof(line), "%.6f,%d\n", c.time_s - origin_s, c.on ? 1 : 0);
    csv += line;
  }
  return csv;
}

nlohmann::json VibrationJson(const std::vector<core::VibrationChange>& changes, double origin_s,
                             double duration_s) {
  nlohmann::json j = {{"duration_s", Microseconds(duration_s)}, {"initial_on", false}};
  j["changes"] = nlohmann::json::array();
  for (const core::VibrationChange& c : changes)
    j["changes"].push_back({{"time_s", Microseconds(c.time_s - origin_s)}, {"on", c.on}});
  return j;
}

std::string HazardPulsesCsv(const std::vector<core::HazardPulse>& pulses, double origin_s) {
  std::string csv = "start_s,duration_s,kind\n";
  char line[96];
  for (const core::HazardPulse& p : pulses) {
    std::snprintf(line, sizeof(line), "%.6f,%.6f,%s\n", p.start_s - origin_s, p.duration_s,
                  std::string(core::HazardKindName(p.kind)).c_str());
    csv += line;
  }
  return csv;
}

nlohmann::json HazardPulsesJson(const std::vector<core::HazardPulse>& pulses, double origin_s) {
  nlohmann::json j = nlohmann::json::array();
  for (const core::HazardPulse& p : pulses)
    j.push_back({{"start_s", Microseconds(p.start_s - origin_s)},
                 {"duration_s", Microseconds(p.duration_s)},
                 {"kind", core::HazardKindName(p.kind)}});
  return j;
}

void MixHazardPulses(const std::vector<core::HazardPulse>& pulses, double origin_s, int rate_hz,
                     const RumbleParams& params, std::vector<float>& samples) {
  // each pulse is the vibrator switched on and off again
  for (const core::HazardPulse& p : pulses)
    MixRumble({{p.start_s, true}, {p.start_s + p.duration_s, false}}, origin_s, rate_hz, params,
              samples);
}

std::vector<float> RumbleLoop(const RumbleParams& p, int rate_hz) {
  // a whole number of periods, so that the loop joins without a click (50 Hz at 48 kHz: 960
  // samples a period, 5 periods)
  const double periods = std::max(1.0, std::round(0.1 * p.fundamental_hz));
  const auto n = static_cast<std::size_t>(std::llround(periods * rate_hz / p.fundamental_hz));
  const double f_hz = periods * rate_hz / static_cast<double>(n);  // the period rounded to samples
  std::vector<float> loop(n);
  for (std::size_t i = 0; i < n; ++i)
    loop[i] = static_cast<float>(p.amplitude * Buzz(f_hz, double(i) / rate_hz));
  return loop;
}

void MixRumble(const std::vector<core::VibrationChange>& changes, double origin_s, int rate_hz,
               const RumbleParams& p, std::vector<float>& samples) {
  const auto frames = static_cast<std::int64_t>(samples.size() / 2);
  const auto fade = static_cast<double>(SampleAt(p.fade_s, 0, rate_hz));
  for (const auto& [on, off] : OnIntervals(changes, origin_s, rate_hz, frames)) {
    for (std::int64_t i = on; i < std::min(off, frames); ++i) {
      // ramps in and out, so switching does not click
      const double ramp = fade > 0 ? RaisedCosine(std::min(i - on, off - i) / fade) : 1.0;
      // the same buzz on both channels, in phase with the timeline
      const auto v =
          static_cast<float>(p.amplitude * ramp * Buzz(p.fundamental_hz, double(i) / rate_hz));
      samples[2 * i] += v;
      samples[2 * i + 1] += v;
    }
  }
}

}  // namespace vwc::sim
