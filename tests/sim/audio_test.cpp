// The acoustic warning as heard (issue 5 §5): events built here go through the real OpenAL Soft
// loopback device with the KEMAR HRTF into a WAV file, which is read back with libsndfile and
// measured: level and time differences between the ears, burst onsets, silence, the distance
// law, determinism. Plus `vwc audio` end to end on a short library scene.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sndfile.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/warnings.h"
#include "sim/audio/audio_render.h"
#include "sim/audio/audio_sink.h"
#include "sim/io/atomic_output.h"
#include "tests/sim/vwc_process.h"

namespace vwc::sim {
namespace {

namespace fs = std::filesystem;

// The live sink plays on OpenAL Soft's null backend: a playback device to OpenAL that needs no
// sound card, so the live sink's tests run, and fail, the same on every machine. Set before
// OpenAL's first call reads it; an ALSOFT_DRIVERS already set is kept (the death test's child).
[[maybe_unused]] const bool kNullAudioBackend = ::setenv("ALSOFT_DRIVERS", "null", 0) == 0;

// --- helpers --------------------------------------------------------------------------------

struct Wav {
  int rate_hz = 0, channels = 0;
  std::vector<float> left, right;
};

// A WAV file read back by libsndfile (an independent reader of what we wrote).
Wav ReadWav(const fs::path& path) {
  SF_INFO info{};
  SNDFILE* f = sf_open(path.c_str(), SFM_READ, &info);
  if (!f) throw std::runtime_error(path.string() + ": " + sf_strerror(nullptr));
  std::vector<float> interleaved(static_cast<std::size_t>(info.frames * info.channels));
  sf_readf_float(f, interleaved.data(), info.frames);
  sf_close(f);
  Wav w{info.samplerate, info.channels, {}, {}};
  for (std::size_t i = 0; i + 1 < interleaved.size(); i += info.channels) {
    w.left.push_back(interleaved[i]);
    w.right.push_back(interleaved[i + 1]);
  }
  return w;
}

// The device looking along -z_G (heading 270, the CPH's "ahead"), at time t.
core::DeviceState Device(double time_s, double heading_deg = 270) {
  core::DeviceState d;
  d.time_s = time_s;
  d.heading_deg = heading_deg;
  return d;
}

// One radar burst for a centroid (X, Z) on the ground, through the core's own schedule.
core::SoundEvent Burst(float x, float z, double start_s, double heading_deg = 270) {
  return core::RadarSchedule({Eigen::Vector4f(x, 1, z, 0)}, heading_deg, start_s, {}).front();
}

// The events through the loopback sink into a float WAV, read back.
Wav RenderWav(const std::vector<core::SoundEvent>& events, double seconds,
              AudioSinkParams params = {}, double heading_deg = 270) {
  LoopbackSink sink(params);
  for (const core::SoundEvent& e : events) sink.Play(e, Device(e.start_s, heading_deg));
  const fs::path file = TempDir("audio_wav") / "render.wav";
  WriteFileAtomic(file, WavBytes(sink.Render(0, seconds), SampleFormat::kFloat));
  return ReadWav(file);
}

std::size_t At(double time_s, int rate_hz) { return static_cast<std::size_t>(time_s * rate_hz); }

// Energy level in dB of x[from, to).
double LevelDb(const std::vector<float>& x, std::size_t from, std::size_t to) {
  double e = 1e-30;
  for (std::size_t i = from; i < std::min(to, x.size()); ++i) e += double(x[i]) * x[i];
  return 10.0 * std::log10(e);
}

// The interaural time difference in ms: the lag (within +-1.5 ms) at which the left ear's signal
// best matches the right ear's, positive when the sound reaches the right ear first.
double ItdMs(const Wav& w, std::size_t from, std::size_t to) {
  const int max_lag = static_cast<int>(0.0015 * w.rate_hz);
  int best_lag = 0;
  double best = -1e300;
  for (int lag = -max_lag; lag <= max_lag; ++lag) {
    double c = 0;
    for (std::size_t n = from; n < to; ++n) {
      const auto m = static_cast<std::ptrdiff_t>(n) + lag;
      if (m >= 0 && static_cast<std::size_t>(m) < w.left.size())
        c += double(w.right[n]) * w.left[m];
    }
    if (c > best) best = c, best_lag = lag;
  }
  return 1000.0 * best_lag / w.rate_hz;
}

// The first sample in [from, to) where either ear exceeds a tenth (-20 dB) of the window's peak.
std::size_t Onset(const Wav& w, std::size_t from, std::size_t to) {
  float peak = 0;
  for (std::size_t i = from; i < to; ++i)
    peak = std::max({peak, std::abs(w.left[i]), std::abs(w.right[i])});
  for (std::size_t i = from; i < to; ++i)
    if (std::max(std::abs(w.left[i]), std::abs(w.right[i])) > 0.1f * peak) return i;
  return to;
}

// The window of a burst: its start to its end plus the HRIR's tail (10 ms).
struct Window {
  std::size_t from, to;
};
Window BurstWindow(const core::SoundEvent& e, int rate_hz) {
  return {At(e.start_s, rate_hz), At(e.start_s + e.duration_s + 0.01, rate_hz)};
}

// --- the sound ------------------------------------------------------------------------------

TEST(Burst, IsShortBroadbandAndSeeded) {
  const BurstParams p;
  const std::vector<float> a = SynthesizeBurst(p, 0.04, 48000);
  // 40 ms at 48 kHz (AcousticParams::burst_s), the same samples every time
  ASSERT_EQ(a.size(), 1920u);
  EXPECT_EQ(a, SynthesizeBurst(p, 0.04, 48000));
  float peak = 0;
  for (float v : a) peak = std::max(peak, std::abs(v));
  EXPECT_FLOAT_EQ(peak, 0.5f);  // BurstParams::peak
  // not a sine (§3.3.2): energy in each of the bands 0.25-1, 1-4 and 4-16 kHz (naive DFT)
  std::vector<double> band(3, 0.0);
  for (int k = 1; k < 960; ++k) {
    std::complex<double> s = 0;
    for (std::size_t n = 0; n < a.size(); ++n)
      s += double(a[n]) * std::polar(1.0, -2.0 * M_PI * k * double(n) / a.size());
    const double f_hz = k * 48000.0 / a.size();
    const int b = f_hz < 250 ? -1 : f_hz < 1000 ? 0 : f_hz < 4000 ? 1 : f_hz < 16000 ? 2 : -1;
    if (b >= 0) band[b] += std::norm(s);
  }
  const double total = band[0] + band[1] + band[2];
  for (double e : band) EXPECT_GT(e / total, 0.02) << "a band within 17 dB of the total";
}

// The zero crossings of a signal's samples [from, to): twice its pitch times the duration.
int ZeroCrossings(const std::vector<float>& a, std::size_t from, std::size_t to) {
  int n = 0;
  for (std::size_t i = from + 1; i < to; ++i) n += (a[i - 1] < 0) != (a[i] < 0);
  return n;
}

TEST(HazardTone, FallsForADropAndRisesForAStepUp) {
  const HazardToneParams p;
  const std::vector<float> drop =
      SynthesizeHazardTone(p, core::SoundKind::kHazardDrop, 0.15, 48000);
  // 150 ms at 48 kHz (AcousticParams::hazard_tone_s)
  ASSERT_EQ(drop.size(), 7200u);
  float peak = 0;
  for (float v : drop) peak = std::max(peak, std::abs(v));
  EXPECT_FLOAT_EQ(peak, 0.4f);  // HazardToneParams::peak
  // the glide from 1000 to 500 Hz: the first 30 ms near 1 kHz, the last near 500 Hz (an
  // exponential glide is at 1000 x 2^-0.1 = 933 Hz and 536 Hz at those windows' middles)
  const int first = ZeroCrossings(drop, 0, 1440), last = ZeroCrossings(drop, 5760, 7200);
  EXPECT_NEAR(first / (2 * 0.03), 933, 60);
  EXPECT_NEAR(last / (2 * 0.03), 536, 60);
  const std::vector<float> up =
      SynthesizeHazardTone(p, core::SoundKind::kHazardStepUp, 0.15, 48000);
  EXPECT_GT(ZeroCrossings(up, 5760, 7200), ZeroCrossings(up, 0, 1440));  // rising
}

TEST(Vibration, HazardPulsesAreATrackAndABuzzOfTheirOwn) {
  const std::vector<core::HazardPulse> pulses = {{1.2, 0.08, core::HazardKind::kDrop},
                                                 {1.36, 0.08, core::HazardKind::kDrop}};
  EXPECT_EQ(HazardPulsesCsv(pulses, 1.0),
            "start_s,duration_s,kind\n0.200000,0.080000,drop\n0.360000,0.080000,drop\n");
  EXPECT_EQ(HazardPulsesJson(pulses, 1.0)[1]["start_s"], 0.36);
  // the buzz only within the two pulses: 0.2-0.28 s and 0.36-0.44 s after the start
  std::vector<float> stereo(2 * 48000, 0.0f);
  MixHazardPulses(pulses, 1.0, 48000, HazardRumble(), stereo);
  double inside = 0, between = 0;
  for (std::size_t i = 0; i < 48000; ++i) {
    const bool on = (i >= 9600 && i < 13440) || (i >= 17280 && i < 21120);
    (on ? inside : between) += std::abs(stereo[2 * i]);
  }
  EXPECT_GT(inside, 0);
  EXPECT_EQ(between, 0);
}

TEST(DistanceGain, CloserIsLouderWithinTheClamp) {
  const DistanceGainParams p;                   // near 0.5 m, far 10 m, inverse distance
  EXPECT_DOUBLE_EQ(DistanceGain(0.2, p), 1.0);  // within near_m: full gain
  EXPECT_DOUBLE_EQ(DistanceGain(1.0, p), 0.5);  // 0.5 / 1
  EXPECT_DOUBLE_EQ(DistanceGain(50.0, p), DistanceGain(10.0, p));  // beyond far_m: as far_m
  EXPECT_GT(DistanceGain(1.0, p), DistanceGain(3.0, p));
}

TEST(ScheduleTimeline, OrdersBySampleWithTheListenerFirst) {
  const std::vector<core::DeviceState> poses = {Device(0.0), Device(0.2)};
  std::vector<core::SoundEvent> events(3);
  events[0].start_s = 0.2, events[1].start_s = 0.06, events[2].start_s = 0.5;
  const std::vector<TimelineStep> steps =
      ScheduleTimeline(poses, events, 0.0, 48000, 48000 * 4 / 10);
  // 0.0 pose, 0.06 burst, 0.2 pose before the 0.2 burst; the 0.5 s burst is past the 0.4 s end
  ASSERT_EQ(steps.size(), 4u);
  EXPECT_EQ(steps[0].kind, TimelineStep::Kind::kListener);
  EXPECT_EQ(steps[1].sample, 2880);  // 0.06 s * 48 kHz
  EXPECT_EQ(steps[2].kind, TimelineStep::Kind::kListener);
  EXPECT_EQ(steps[3].index, 0u);
}

// --- measured in the WAV --------------------------------------------------------------------

TEST(LoopbackSink, ObstacleOnTheRightIsLouderAndEarlierOnTheRight) {
  // +90 deg: the centroid at +x while the device looks along -z
  const core::SoundEvent e = Burst(1, 0, 0.1);
  ASSERT_NEAR(e.relative_deg, 90, 1e-9);
  const Wav w = RenderWav({e}, 0.3);
  const Window win = BurstWindow(e, w.rate_hz);
  // issue 5 §5: the right ear >= 6 dB louder, the ITD 0.3-0.9 ms with the right ear first
  EXPECT_GE(LevelDb(w.right, win.from, win.to) - LevelDb(w.left, win.from, win.to), 6.0);
  const double itd = ItdMs(w, win.from, win.to);
  EXPECT_GE(itd, 0.3);
  EXPECT_LE(itd, 0.9);
}

TEST(LoopbackSink, ObstacleOnTheLeftIsTheMirrorImage) {
  // -90 deg: the centroid at -x
  const core::SoundEvent e = Burst(-1, 0, 0.1);
  ASSERT_NEAR(e.relative_deg, -90, 1e-9);
  const Wav w = RenderWav({e}, 0.3);
  const Window win = BurstWindow(e, w.rate_hz);
  // issue 5 §5: the mirror image of +90 deg
  EXPECT_GE(LevelDb(w.left, win.from, win.to) - LevelDb(w.right, win.from, win.to), 6.0);
  const double itd = ItdMs(w, win.from, win.to);
  EXPECT_LE(itd, -0.3);
  EXPECT_GE(itd, -0.9);
}

TEST(LoopbackSink, HazardToneSoundsWhereTheFloorEnds) {
  // a drop 2 m away on the right (core::HazardSound), the device looking along -z
  core::Hazard h;
  h.kind = core::HazardKind::kDrop, h.distance_m = 2, h.bearing_deg = 90;
  h.position_gl = Eigen::Vector3f(2, -1.1f, 0);
  const core::SoundEvent e = core::HazardSound(h, 0.1, {});
  const Wav w = RenderWav({e}, 0.4);
  const Window win = BurstWindow(e, w.rate_hz);
  // the tone is heard, and louder on the right: the head shadows 0.5-1 kHz less than a broadband
  // burst's 6 dB (issue 5), about 5-6 dB in the KEMAR set; 3 dB leaves room for the glide
  EXPECT_GT(LevelDb(w.right, win.from, win.to), LevelDb(w.right, 0, win.from) + 40);
  EXPECT_GE(LevelDb(w.right, win.from, win.to) - LevelDb(w.left, win.from, win.to), 3.0);
}

TEST(LoopbackSink, ObstacleAheadIsBalanced) {
  const core::SoundEvent e = Burst(0, -1.5, 0.1);
  const Wav w = RenderWav({e}, 0.3);
  const Window win = BurstWindow(e, w.rate_hz);
  // issue 5 §5: straight ahead |ILD| < 2 dB (the KEMAR set is not perfectly symmetric)
  EXPECT_LT(std::abs(LevelDb(w.right, win.from, win.to) - LevelDb(w.left, win.from, win.to)), 2.0);
}

TEST(LoopbackSink, TurningTheDeviceMovesTheSound) {
  // the same obstacle at +x in the world; the device turned to face it (heading 0)
  const core::SoundEvent e = Burst(1, 0, 0.1, 0);
  const Wav ahead = RenderWav({e}, 0.3, {}, 0);
  // and turned on to face +z (heading 90): now it is on the left
  const Wav left = RenderWav({e}, 0.3, {}, 90);
  const Window win = BurstWindow(e, ahead.rate_hz);
  auto ild = [&](const Wav& w) {
    return LevelDb(w.right, win.from, win.to) - LevelDb(w.left, win.from, win.to);
  };
  EXPECT_LT(std::abs(ild(ahead)), 2.0);  // as straight ahead (issue 5 §5)
  EXPECT_LE(ild(left), -6.0);            // as at -90 deg
}

TEST(LoopbackSink, BurstsStartAtTheirScheduledTimes) {
  // three bursts at times that fall inside OpenAL's mixing blocks, ahead, right and left
  const std::vector<core::SoundEvent> events = {Burst(0, -1, 0.1013), Burst(2, 0, 0.3571),
                                                Burst(-1, -1, 0.7229)};
  AudioSinkParams params;
  params.output.rate_hz = 44100;  // the other rate of the KEMAR sets
  const Wav w = RenderWav(events, 1.0, params);
  ASSERT_EQ(w.rate_hz, 44100);
  for (const core::SoundEvent& e : events) {
    // search from 20 ms before the scheduled start: an early burst would be found early
    const std::size_t onset =
        Onset(w, At(e.start_s - 0.02, w.rate_hz), At(e.start_s + 0.05, w.rate_hz));
    EXPECT_NEAR(1000.0 * onset / w.rate_hz, 1000.0 * e.start_s, 2.0) << "issue 5 §5: +-2 ms";
  }
}

TEST(LoopbackSink, SilentWhenNothingIsThere) {
  // the acoustic module with no obstacles for five warning cycles
  LoopbackSink sink;
  core::AcousticWarning acoustic(&sink);
  for (int i = 0; i < 5; ++i) {
    acoustic.Warn({}, Device(0.2 * i));
    sink.MoveListener(Device(0.2 * i, 270 + 10 * i));
  }
  EXPECT_EQ(sink.EventCount(), 0u);
  const StereoAudio audio = sink.Render(0, 1.0);
  ASSERT_EQ(audio.Frames(), 48000u);  // 1 s at the default 48 kHz
  // every sample exactly zero: no noise floor, no dither
  EXPECT_EQ(*std::max_element(audio.samples.begin(), audio.samples.end()), 0.0f);
  EXPECT_EQ(*std::min_element(audio.samples.begin(), audio.samples.end()), 0.0f);
}

TEST(LoopbackSink, LevelFromOneToThreeMetresFollowsTheLaw) {
  for (double exponent : {1.0, 2.0}) {
    AudioSinkParams params;
    params.sound.gain.exponent = exponent;
    // the same direction (ahead-right), at 1 m and at 3 m
    const core::SoundEvent near = Burst(0.7071f, -0.7071f, 0.1);
    const core::SoundEvent far = Burst(2.1213f, -2.1213f, 0.4);
    const Wav w = RenderWav({near, far}, 0.6, params);
    auto level = [&](const core::SoundEvent& e) {
      const Window win = BurstWindow(e, w.rate_hz);
      return 10 * std::log10(std::pow(10, LevelDb(w.left, win.from, win.to) / 10) +
                             std::pow(10, LevelDb(w.right, win.from, win.to) / 10));
    };
    // the configured law: 20 log10(g(1 m) / g(3 m)) = 20 * exponent * log10(3), 9.54 or 19.08 dB
    const double expected_db =
        20 * std::log10(DistanceGain(1, params.sound.gain) / DistanceGain(3, params.sound.gain));
    EXPECT_NEAR(expected_db, 20 * exponent * std::log10(3.0), 1e-6);
    EXPECT_NEAR(level(near) - level(far), expected_db, 0.1) << "exponent " << exponent;
  }
}

TEST(LoopbackSink, SameEventsGiveIdenticalBytes) {
  const std::vector<core::SoundEvent> events = {Burst(1, -1, 0.05), Burst(-2, -0.5, 0.11),
                                                Burst(0.3, -3, 0.17)};
  auto render = [&](SampleFormat format) {
    LoopbackSink sink;
    for (const core::SoundEvent& e : events) sink.Play(e, Device(0.05));
    return WavBytes(sink.Render(0, 0.4), format);
  };
  // a second render, by a second sink, is byte for byte the first (DESIGN.md)
  for (SampleFormat f : {SampleFormat::kS16, SampleFormat::kFloat}) EXPECT_EQ(render(f), render(f));
  // and so is a second render by the same sink
  LoopbackSink sink;
  for (const core::SoundEvent& e : events) sink.Play(e, Device(0.05));
  const StereoAudio a = sink.Render(0, 0.4), b = sink.Render(0, 0.4);
  EXPECT_EQ(a.samples, b.samples);
}

TEST(LoopbackSink, RenderingAheadGivesTheSameSamples) {
  // a pipeline's calls: per 0.2 s frame a burst or two, then the listener's pose (turning)
  auto record = [](LoopbackSink& sink) {
    for (int i = 0; i < 10; ++i) {
      const double t = 0.2 * i, heading = 250 + 4 * i;
      sink.Play(Burst(1, -1, t, heading), Device(t, heading));
      if (i % 3 == 0) sink.Play(Burst(-1, -2, t + 0.06, heading), Device(t, heading));
      sink.MoveListener(Device(t, heading));
    }
  };
  LoopbackSink batch;
  record(batch);
  LoopbackSink ahead;
  ahead.RenderAhead(0);
  record(ahead);
  // on a thread while recording, or all at the end: the same samples (DESIGN.md)
  EXPECT_EQ(ahead.Render(0, 2.0).samples, batch.Render(0, 2.0).samples);
}

// AudioSinkParams::skip_silence: leaving the silence unmixed changes no sample, with HRTF and
// without, at both rates, whatever the gaps (shorter and longer than the 5 ms tail) and the
// listener's turns.
TEST(LoopbackSink, SkippingTheSilenceGivesTheSameSamples) {
  auto render = [](int rate_hz, bool hrtf, bool skip) {
    AudioSinkParams params;
    params.output.rate_hz = rate_hz;
    params.output.hrtf = hrtf;
    params.skip_silence = skip;
    LoopbackSink sink(params);
    for (int i = 0; i < 12; ++i) {
      // bursts 10 ms to 300 ms apart, two of them overlapping, from all around; turning
      const double t = 0.025 * i * i, heading = 200 + 15 * i;
      sink.Play(Burst(std::cos(i), std::sin(i) - 1, t, heading), Device(t, heading));
      if (i % 4 == 1) sink.Play(Burst(-1, -2, t + 0.01, heading), Device(t, heading));
      sink.MoveListener(Device(t + 0.05, heading + 40));
    }
    return sink.Render(0, 4.0).samples;
  };
  EXPECT_EQ(render(48000, true, true), render(48000, true, false));
  EXPECT_EQ(render(44100, true, true), render(44100, true, false));
  EXPECT_EQ(render(48000, false, true), render(48000, false, false));
}

TEST(LoopbackSink, BurstInThePastStartsAtTheListenersLatestPose) {
  LoopbackSink sink;
  sink.MoveListener(Device(0.5));
  // scheduled at 0.3 s, after the listener's pose at 0.5 s was given: it starts at 0.5 s
  sink.Play(Burst(0, -1, 0.3), Device(0.3));
  const StereoAudio audio = sink.Render(0, 1.0);
  Wav w{audio.rate_hz, 2, {}, {}};
  for (std::size_t i = 0; i < audio.Frames(); ++i)
    w.left.push_back(audio.samples[2 * i]), w.right.push_back(audio.samples[2 * i + 1]);
  const std::size_t onset = Onset(w, 0, At(1.0, w.rate_hz));
  EXPECT_NEAR(1000.0 * onset / w.rate_hz, 500.0, 2.0);  // issue 5 §5: +-2 ms
}

TEST(LoopbackSink, NoHrtfPansWithoutDelay) {
  AudioSinkParams params;
  params.output.hrtf = false;  // --no-hrtf
  EXPECT_FALSE(LoopbackSink(params).Info().hrtf);
  // ahead-right (+45 deg): in both ears, louder on the right, at the same time (no HRTF delay)
  const core::SoundEvent e = Burst(0.7071f, -0.7071f, 0.1);
  const Wav w = RenderWav({e}, 0.3, params);
  const Window win = BurstWindow(e, w.rate_hz);
  EXPECT_GT(LevelDb(w.right, win.from, win.to), LevelDb(w.left, win.from, win.to));
  EXPECT_GT(LevelDb(w.left, win.from, win.to), -100.0);  // not hard panned
  EXPECT_EQ(ItdMs(w, win.from, win.to), 0.0);
}

TEST(LoopbackSink, UnknownOrMismatchedHrtfIsAClearError) {
  // Debian's libopenal-data: the MIT KEMAR set at both rates
  EXPECT_THAT(HrtfNames(), testing::IsSupersetOf({"default-44100", "default-48000"}));
  AudioSinkParams params;
  params.output.hrtf_name = "no-such-hrtf";
  try {
    LoopbackSink sink(params);
    FAIL() << "an unknown HRTF must not fall back";
  } catch (const AudioError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("--hrtf no-such-hrtf"));
    EXPECT_THAT(e.what(), testing::HasSubstr("default-48000"));  // the list (libopenal-data)
  }
  // the 44.1 kHz set at 48 kHz: OpenAL Soft cannot use it
  params.output.hrtf_name = "default-44100";
  EXPECT_THROW(LoopbackSink{params}, AudioError);
  // the right one for the rate is taken
  params.output.hrtf_name = "default-48000";
  EXPECT_EQ(LoopbackSink(params).Info().hrtf_name, "default-48000");
}

// The live sink on OpenAL Soft's null backend (kNullAudioBackend): a playback device to OpenAL, its
// mixer thread and all, with no sound card. The scheduler's thread plays what this thread queues.
TEST(LiveSink, OpensTheDefaultDeviceAndPlaysWhatIsQueuedOnItsThread) {
  LiveSink sink;
  // a playback device takes ALC_FREQUENCY only as a hint: OpenAL Soft 1.19's default output rate,
  // 44.1 kHz, with HRTF on and the KEMAR set for that rate (libopenal-data)
  EXPECT_EQ(sink.Info().rate_hz, 44100);
  EXPECT_TRUE(sink.Info().hrtf);
  EXPECT_EQ(sink.Info().hrtf_name, "default-44100");
  // a second of frames queued from here, 5 a second (§3.1): listener moves, bursts, the buzz
  for (int k = 0; k < 5; ++k) {
    const double t_s = 0.2 * k;
    sink.MoveListener(Device(t_s, 270 + 10 * k));
    sink.Play(Burst(1, -1, t_s + 0.05), Device(t_s));
    sink.SetBuzz(t_s, k % 2 == 0);
  }
  // played out in wall-clock time while this thread waits; the destructor then joins the thread
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
}

// Without any playback device: one clear message, never a crash. Run in a child process that
// starts with an OpenAL Soft offered no backend at all (a name that is none; it reads the list
// once, at its first call, so this process's own OpenAL cannot be changed).
TEST(LiveSink, WithoutAPlaybackDeviceSaysSo) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");  // the child runs this binary anew
  const std::string before = std::getenv("ALSOFT_DRIVERS") ? std::getenv("ALSOFT_DRIVERS") : "";
  ::setenv("ALSOFT_DRIVERS", "no-such-backend", 1);
  EXPECT_EXIT(
      {
        try {
          LiveSink sink;
        } catch (const AudioError& e) {
          std::fprintf(stderr, "%s\n", e.what());
          std::_Exit(3);
        }
        std::_Exit(0);
      },
      testing::ExitedWithCode(3), "no audio playback device");
  ::setenv("ALSOFT_DRIVERS", before.c_str(), 1);
}

// --- the vibration --------------------------------------------------------------------------

TEST(Vibration, TrackAndRumbleFollowTheChanges) {
  const std::vector<core::VibrationChange> changes = {{1.2, true}, {1.6, false}};
  // the track, from the preview's start at 1.0 s
  EXPECT_EQ(VibrationCsv(changes, 1.0), "time_s,on\n0.200000,1\n0.600000,0\n");
  const nlohmann::json j = VibrationJson(changes, 1.0, 2.0);
  EXPECT_EQ(j["changes"].size(), 2u);
  EXPECT_EQ(j["initial_on"], false);
  // the rumble: on both channels alike between 0.2 and 0.6 s, nothing elsewhere
  std::vector<float> stereo(2 * 48000, 0.0f);
  MixRumble(changes, 1.0, 48000, {}, stereo);
  double inside = 0, outside = 0;
  for (std::size_t i = 0; i < 48000; ++i) {
    EXPECT_EQ(stereo[2 * i], stereo[2 * i + 1]);
    (i >= 9600 && i < 28800 ? inside : outside) += std::abs(stereo[2 * i]);
  }
  EXPECT_GT(inside, 0);
  EXPECT_EQ(outside, 0);
}

TEST(LoopbackSink, BuzzSoundsOnlyWhileOn) {
  // the window's buzz: on from 0.5 s to 1.0 s, through the loopback device
  LoopbackSink sink;
  sink.MoveListener(Device(0));
  sink.SetBuzz(0.5, true);
  sink.SetBuzz(1.0, false);
  sink.MoveListener(Device(1.5));
  const StereoAudio audio = sink.Render(0, 1.5);
  ASSERT_EQ(audio.Frames(), 72000u);  // 1.5 s at the default 48 kHz
  const auto peak = [&audio](double from_s, double to_s) {
    float p = 0;
    for (std::size_t i = At(from_s, 48000); i < At(to_s, 48000); ++i)
      p = std::max({p, std::abs(audio.samples[2 * i]), std::abs(audio.samples[2 * i + 1])});
    return p;
  };
  EXPECT_EQ(peak(0, 0.5), 0.0f);  // off: exact silence before (nothing mixed)
  // on: the rumble's -20 dBFS peak (RumbleParams::amplitude 0.1), the HRTF's gain at the
  // listener's centre within a factor of 3
  EXPECT_GT(peak(0.55, 0.95), 0.03f);
  EXPECT_LT(peak(0.55, 0.95), 0.3f);
  EXPECT_EQ(peak(1.01, 1.5), 0.0f);  // off again: silence after its 5 ms tail
}

TEST(Vibration, RumbleLoopIsWholePeriods) {
  // 50 Hz at 48 kHz: 960 samples a period (RumbleParams), 5 periods in about 0.1 s
  const std::vector<float> loop = RumbleLoop({}, 48000);
  ASSERT_EQ(loop.size(), 4800u);
  // it joins without a jump: the sample after the last is the first (sin(0) = 0)
  EXPECT_EQ(loop.front(), 0.0f);
  EXPECT_LT(std::abs(loop.back()), 0.01f);  // one sample before a zero crossing of the sum
  EXPECT_NEAR(*std::max_element(loop.begin(), loop.end()), 0.1f, 1e-3);  // peak: the amplitude
}

// --- vwc audio ------------------------------------------------------------------------------

TEST(AudioCommand, RendersAShortSceneWithItsVibrationTrack) {
  const fs::path dir = TempDir("audio_cmd");
  const fs::path wav = dir / "preview.wav";
  // large_table: the table is within 1 m ahead from the start (the vibrator turns on)
  const Result r =
      RunVwc("audio large_table --seconds 2 --vibration-audio --json -o " + wav.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json summary = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  // 10 frames at 5 FPS = 2 s at the default 48 kHz, stereo 16-bit
  SF_INFO info{};
  SNDFILE* f = sf_open(wav.c_str(), SFM_READ, &info);
  ASSERT_NE(f, nullptr);
  sf_close(f);
  EXPECT_EQ(info.samplerate, 48000);
  EXPECT_EQ(info.channels, 2);
  EXPECT_EQ(info.format, SF_FORMAT_WAV | SF_FORMAT_PCM_16);
  EXPECT_EQ(info.frames, 2 * 48000);
  EXPECT_DOUBLE_EQ(summary["duration_s"], 2.0);
  EXPECT_GT(summary["sound_events"], 0);
  EXPECT_GT(summary["realtime_factor"], 0.0);
  // the vibration track beside it, as CSV and JSON
  const std::string csv = ReadAll(dir / "preview.vibration.csv");
  EXPECT_EQ(csv.rfind("time_s,on\n", 0), 0u);
  const nlohmann::json track = nlohmann::json::parse(ReadAll(dir / "preview.vibration.json"));
  EXPECT_EQ(track["duration_s"], 2.0);
  EXPECT_EQ(track["changes"].size(), summary["vibration_changes"]);
  EXPECT_FALSE(track["changes"].empty());
}

TEST(AudioCommand, TimingDelaysTheVibrationAsThePhoneWould) {
  // large_table: the table is within 1 m ahead at the first frame (t = 0), so the vibrator's
  // first switch-on is that frame's warning cycle
  const fs::path dir = TempDir("audio_timing");
  auto first_on_s = [&dir](const std::string& timing) {
    const fs::path wav = dir / (timing + ".wav");
    const Result r =
        RunVwc("audio large_table --seconds 1 --timing " + timing + " -o " + wav.string());
    EXPECT_EQ(r.status, 0) << r.output;
    const nlohmann::json track = nlohmann::json::parse(ReadAll(dir / (timing + ".vibration.json")));
    EXPECT_FALSE(track["changes"].empty()) << timing;
    return track["changes"].empty() ? -1.0 : track["changes"][0]["time_s"].get<double>();
  };
  // zero: at the capture time, as before --timing
  EXPECT_EQ(first_on_s("zero"), 0.0);
  // phab2pro: the result at 0.142449 s (Table 5.1), the poll at 0.15 s, then the CPH's
  // 7.6 ms + 0.686 us per obstacle point (Table 5.2), at most 224 x 172 points: 34 ms
  const double phone_s = first_on_s("phab2pro");
  EXPECT_GE(phone_s, 0.15 + 0.0076);
  EXPECT_LE(phone_s, 0.15 + 0.0076 + 0.686e-6 * 224 * 172);
  // desktop: the result at 1.8 ms, the poll at 0.05 s, the CPH's 0.087 ms (vwc bench)
  EXPECT_NEAR(first_on_s("desktop"), 0.05 + 0.000087, 1e-6);
}

TEST(AudioCommand, BadOutputOrRateIsAClearErrorWithoutAFile) {
  const fs::path dir = TempDir("audio_bad");
  // a folder that does not exist
  Result r = RunVwc("audio empty_room --seconds 1 -o " + (dir / "missing" / "p.wav").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.output, testing::HasSubstr("no folder"));
  // a rate the KEMAR sets do not have
  r = RunVwc("audio empty_room --seconds 1 --rate 22050 -o " + (dir / "p.wav").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.output, testing::HasSubstr("--rate"));
  // an unknown scene: nothing written, not even a temporary file
  r = RunVwc("audio no_such_scene -o " + (dir / "p.wav").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
}  // namespace vwc::sim
