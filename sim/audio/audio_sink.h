// The acoustic warning's sinks over OpenAL Soft (§3.3.2, §4.2.5): the core decides what plays
// when and where (core::SoundEvent); these decide how. Offline, an ALC_SOFT_loopback device
// renders the whole preview into memory as fast as the CPU allows (then a WAV file); live, the
// default playback device plays the bursts as they come (the simulator window).
//
// The listener is the device: at the origin of the translated OpenGL world (x right, y up, z
// towards the viewer, which is OpenAL's own right-handed frame with -z ahead), upright (up = the
// world's y) and facing the device's heading (DeviceState::heading_deg, the CPH's angle of the
// optical axis projected on the ground, §3.3.2), so turning the device turns the sound, as on the
// phone; tilting it does not, as for the CPH and the tactile sector. Sources stay where their
// obstacles are in the world. With HRTF (ALC_SOFT_HRTF, Debian's MIT KEMAR set) the user hears
// the direction; the gain law (sim/audio/audio_render.h) tells the distance.
#pragma once

#include <condition_variable>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <ostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/warnings.h"
#include "sim/audio/audio_render.h"

namespace vwc::sim {

// OpenAL Soft could not give what was asked: no device, no HRTF, an unsupported format.
class AudioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct AudioOutputParams {
  int rate_hz = 48000;    // 44100 or 48000, the rates of libopenal-data's KEMAR sets; 48 kHz
                          // is Android's native output rate
  bool hrtf = true;       // §4.2.5: HRTF as with Google VR Audio; false: plain stereo panning
  std::string hrtf_name;  // one of HrtfNames() (--hrtf); empty: OpenAL Soft's choice for the rate
};

struct SoundParams {
  BurstParams burst;
  HazardToneParams hazard_tone;  // beyond the thesis: the floor's edge (core/hazard.h)
  DistanceGainParams gain;
  bool ear_level = true;  // sources at the listener's height (y = 0): the CPH's Y = 1 of
                          // Eq. 3.6 is a placeholder, not the obstacle's height, and a source
                          // 1 m above the head blurs its azimuth; false: the events' y as given
};

struct AudioSinkParams {
  AudioOutputParams output;
  SoundParams sound;
  // With HRTF the loopback device mixes only while a burst or its HRTF tail can sound and leaves
  // the silence between as zeros: the same samples, byte for byte, for a fraction of the work
  // (OpenAL Soft's HRTF mixing costs about 4 ms per second of audio even with nothing playing).
  // The tail is a finite filter, at most 192 samples in OpenAL Soft 1.19; 5 ms are mixed after
  // each burst's end. Plain panning is mixed throughout: its output filters decay to exact zeros
  // only after a time we cannot bound (measured: more than 5 ms, less than 20 ms). false: every
  // sample is mixed (the reference the tests compare with).
  bool skip_silence = true;
};

// The HRTF data sets OpenAL Soft offers (alcGetStringiSOFT(ALC_HRTF_SPECIFIER_SOFT)), e.g.
// "default-44100", "default-48000". Each works only at its own rate.
std::vector<std::string> HrtfNames();

// What OpenAL Soft made of the request.
struct AudioDeviceInfo {
  int rate_hz = 0;
  bool hrtf = false;
  std::string hrtf_name;  // empty without HRTF
};

class AlScene;  // the OpenAL Soft device, context, buffers and sources (audio_sink.cpp)

// Interleaved stereo float samples (left, right), as the loopback device renders them.
struct StereoAudio {
  int rate_hz = 0;
  std::vector<float> samples;
  std::size_t Frames() const { return samples.size() / 2; }
};

// What both sinks do beyond the acoustic module's bursts: follow the device, and buzz while the
// vibrator is on (RumbleParams, on both ears, where the user is; the window's optional buzz).
class RadarSink : public core::AudioSink {
 public:
  // The listener takes the device's pose at device.time_s (once per frame).
  virtual void MoveListener(const core::DeviceState& device) = 0;
  // From simulated time t_s on the buzz sounds (on) or is silent; off at first.
  virtual void SetBuzz(double t_s, bool on) = 0;
};

// The offline sink: records the poses and the events as the warning modules run and renders them
// through an OpenAL Soft loopback device (ALC_SOFT_loopback, stereo float, no output limiter),
// each step at the sample ScheduleTimeline gives: either all at once in Render, or, after
// RenderAhead, on a thread of its own while the pipeline runs, up to the listener's latest pose
// (nothing recorded later may start before it). Both give the same samples: same calls, same
// samples. Throws AudioError from the constructor when the device, the format or the HRTF is not
// available (HRTF asked for and not enabled is an error, never a silent fallback to panning).
// Play, MoveListener and RenderAhead are for one thread (the warning modules').
class LoopbackSink : public RadarSink {
 public:
  explicit LoopbackSink(AudioSinkParams params = {});
  ~LoopbackSink() override;
  LoopbackSink(const LoopbackSink&) = delete;
  LoopbackSink& operator=(const LoopbackSink&) = delete;

  // The acoustic module's burst: the listener takes the device's pose, then the burst starts (not
  // before the listener's latest pose: a burst in the past starts then).
  void Play(const core::SoundEvent& event, const core::DeviceState& device) override;
  // The listener takes the device's pose at device.time_s (once per frame); the time is also the
  // horizon up to which RenderAhead may render.
  void MoveListener(const core::DeviceState& device) override;
  // The buzz from t_s on (not before the listener's latest pose, as Play).
  void SetBuzz(double t_s, bool on) override;
  // From now on render on a thread, from_s being the first sample (Render's from_s); that thread
  // allocates the samples up to expected_to_s at once (a growing buffer costs a copy and page
  // faults), so the caller goes on at once.
  void RenderAhead(double from_s, double expected_to_s = 0);
  // Renders (or finishes rendering) everything recorded over the simulated times [from_s, to_s).
  // Repeatable: a later render starts again from a fresh device.
  StereoAudio Render(double from_s, double to_s);

  const AudioDeviceInfo& Info() const { return info_; }
  std::size_t EventCount() const;

 private:
  struct Stream;

  void AheadLoop(std::size_t expected_samples);

  AudioSinkParams params_;
  AudioDeviceInfo info_;
  std::unique_ptr<AlScene> first_;  // the device opened by the constructor, for the first render

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<core::DeviceState> poses_;
  std::vector<core::SoundEvent> events_;
  std::vector<core::VibrationChange> buzz_;  // SetBuzz's calls, in time order
  double horizon_s_ = -std::numeric_limits<double>::infinity();
  bool finish_ = false;
  std::unique_ptr<Stream> ahead_;     // the stream RenderAhead renders into
  std::exception_ptr ahead_failure_;  // what stopped AheadLoop, rethrown by Render
  std::thread thread_;
};

// The live sink: the default playback device, bursts played at their start times on the wall
// clock (simulated time is mapped to the wall clock at the first call), from a thread of its
// own. Throws AudioError with a clear message when there is no playback device.
class LiveSink : public RadarSink {
 public:
  explicit LiveSink(AudioSinkParams params = {});
  ~LiveSink() override;
  LiveSink(const LiveSink&) = delete;
  LiveSink& operator=(const LiveSink&) = delete;

  void Play(const core::SoundEvent& event, const core::DeviceState& device) override;
  void MoveListener(const core::DeviceState& device) override;
  void SetBuzz(double t_s, bool on) override;
  const AudioDeviceInfo& Info() const;

 private:
  struct Scheduler;
  std::unique_ptr<Scheduler> scheduler_;
};

// --- WAV ------------------------------------------------------------------------------------

enum class SampleFormat { kS16, kFloat };

// A canonical RIFF/WAVE file: PCM 16-bit (rounded, clipped to [-1, 1]) or IEEE float 32-bit
// (format 3, with its fact chunk). No timestamps or other variable chunks: same audio, same bytes.
void WriteWav(std::ostream& out, const StereoAudio& audio, SampleFormat format);
// The same file in memory.
std::string WavBytes(const StereoAudio& audio, SampleFormat format);

}  // namespace vwc::sim
