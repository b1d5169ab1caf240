#include "sim/audio/audio_sink.h"

#include <AL/al.h>
#include <AL/alc.h>
#include <AL/alext.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <iterator>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <span>
#include <sstream>
#include <thread>
#include <utility>

#include "sim/process/prefault.h"

namespace vwc::sim {

namespace {

// The extension entry points, looked up as OpenAL Soft's own examples do (alloopback.c).
struct AlcExtensions {
  LPALCLOOPBACKOPENDEVICESOFT loopback_open = nullptr;
  LPALCISRENDERFORMATSUPPORTEDSOFT is_render_format_supported = nullptr;
  LPALCRENDERSAMPLESSOFT render_samples = nullptr;
  LPALCGETSTRINGISOFT get_string_i = nullptr;
  PFNALCSETTHREADCONTEXTPROC set_thread_context = nullptr;
};

template <typename F>
F Proc(const char* name) {
  return reinterpret_cast<F>(alcGetProcAddress(nullptr, name));
}

const AlcExtensions& Extensions() {
  static const AlcExtensions ext = {
      Proc<LPALCLOOPBACKOPENDEVICESOFT>("alcLoopbackOpenDeviceSOFT"),
      Proc<LPALCISRENDERFORMATSUPPORTEDSOFT>("alcIsRenderFormatSupportedSOFT"),
      Proc<LPALCRENDERSAMPLESSOFT>("alcRenderSamplesSOFT"),
      Proc<LPALCGETSTRINGISOFT>("alcGetStringiSOFT"),
      Proc<PFNALCSETTHREADCONTEXTPROC>("alcSetThreadContext"),
  };
  return ext;
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

const char* HrtfStatusName(ALCint status) {
  switch (status) {
    case ALC_HRTF_DISABLED_SOFT:
      return "disabled";
    case ALC_HRTF_ENABLED_SOFT:
      return "enabled";
    case ALC_HRTF_DENIED_SOFT:
      return "denied by the configuration";
    case ALC_HRTF_REQUIRED_SOFT:
      return "required by the device";
    case ALC_HRTF_HEADPHONES_DETECTED_SOFT:
      return "enabled for headphones";
    case ALC_HRTF_UNSUPPORTED_FORMAT_SOFT:
      return "unsupported for this format or rate";
    default:
      return "unknown";
  }
}

ALCint DeviceInt(ALCdevice* device, ALCenum what) {
  ALCint value = 0;
  alcGetIntegerv(device, what, 1, &value);
  return value;
}

// The HRTFs a device offers.
std::vector<std::string> DeviceHrtfNames(ALCdevice* device) {
  std::vector<std::string> names;
  if (!alcIsExtensionPresent(device, "ALC_SOFT_HRTF")) return names;
  const ALCint n = DeviceInt(device, ALC_NUM_HRTF_SPECIFIERS_SOFT);
  for (ALCint i = 0; i < n; ++i)
    names.emplace_back(Extensions().get_string_i(device, ALC_HRTF_SPECIFIER_SOFT, i));
  return names;
}

// The loopback device (ALC_SOFT_loopback), owned by the caller.
ALCdevice* OpenLoopbackDevice(const AudioOutputParams& out) {
  const AlcExtensions& ext = Extensions();
  if (!ext.loopback_open || !ext.render_samples || !ext.is_render_format_supported)
    throw AudioError("OpenAL Soft without ALC_SOFT_loopback: cannot render offline");
  ALCdevice* device = ext.loopback_open(nullptr);
  if (!device) throw AudioError("OpenAL Soft could not open a loopback device");
  // stereo float at the rate asked for (HRTF needs stereo)
  if (!ext.is_render_format_supported(device, out.rate_hz, ALC_STEREO_SOFT, ALC_FLOAT_SOFT)) {
    alcCloseDevice(device);
    throw AudioError("--rate " + std::to_string(out.rate_hz) +
                     ": OpenAL Soft cannot render stereo float at this rate (use 44100 or 48000)");
  }
  return device;
}

// ALC_SOFT_HRTF asks for HRTF on or off, and the data set by its index in the device's list.
std::vector<ALCint> ContextAttributes(ALCdevice* device, const AudioOutputParams& out,
                                      bool loopback) {
  std::vector<ALCint> a = {ALC_FREQUENCY, out.rate_hz};
  if (loopback)
    a.insert(a.end(),
             {ALC_FORMAT_CHANNELS_SOFT, ALC_STEREO_SOFT, ALC_FORMAT_TYPE_SOFT, ALC_FLOAT_SOFT});
  if (out.hrtf && !alcIsExtensionPresent(device, "ALC_SOFT_HRTF"))
    throw AudioError("OpenAL Soft without ALC_SOFT_HRTF: no HRTF (use --no-hrtf for panning)");
  a.insert(a.end(), {ALC_HRTF_SOFT, out.hrtf ? ALC_TRUE : ALC_FALSE});
  if (out.hrtf && !out.hrtf_name.empty()) {
    const std::vector<std::string> names = DeviceHrtfNames(device);
    const auto it = std::find(names.begin(), names.end(), out.hrtf_name);
    if (it == names.end())
      throw AudioError("--hrtf " + out.hrtf_name + ": not an HRTF OpenAL Soft offers (" +
                       Join(names) + ")");
    a.insert(a.end(), {ALC_HRTF_ID_SOFT, static_cast<ALCint>(it - names.begin())});
  }
  // no effect sends (no reverb is used), and 64 mono sources are plenty (the radar plays one or
  // two at once); OpenAL Soft 1.19 keeps at least its configured 256 sources all the same
  // (ALSOFT_LOGLEVEL=3: "Max sources: 256 (256 + 0) ... sends: 0")
  a.insert(a.end(), {ALC_MONO_SOURCES, 64, ALC_STEREO_SOURCES, 0, ALC_MAX_AUXILIARY_SENDS, 0});
  // levels exactly as mixed: no output limiter
  if (alcIsExtensionPresent(device, "ALC_SOFT_output_limiter"))
    a.insert(a.end(), {ALC_OUTPUT_LIMITER_SOFT, ALC_FALSE});
  a.push_back(0);
  return a;
}

// What the device did with the request; an HRTF asked for and not given is an error.
AudioDeviceInfo CheckDevice(ALCdevice* device, const AudioOutputParams& out) {
  AudioDeviceInfo info;
  info.rate_hz = DeviceInt(device, ALC_FREQUENCY);
  const ALCint status = alcIsExtensionPresent(device, "ALC_SOFT_HRTF")
                            ? DeviceInt(device, ALC_HRTF_STATUS_SOFT)
                            : ALC_HRTF_DISABLED_SOFT;
  info.hrtf = status == ALC_HRTF_ENABLED_SOFT || status == ALC_HRTF_REQUIRED_SOFT ||
              status == ALC_HRTF_HEADPHONES_DETECTED_SOFT;
  if (info.hrtf) info.hrtf_name = alcGetString(device, ALC_HRTF_SPECIFIER_SOFT);
  if (out.hrtf && !info.hrtf)
    throw AudioError("HRTF could not be enabled at " + std::to_string(info.rate_hz) +
                     " Hz (OpenAL Soft: " + HrtfStatusName(status) +
                     "); HRTFs offered: " + Join(DeviceHrtfNames(device)) +
                     " (each for its own rate); pick one with --hrtf, or --no-hrtf for panning");
  if (out.hrtf && !out.hrtf_name.empty() && info.hrtf_name != out.hrtf_name)
    throw AudioError("--hrtf " + out.hrtf_name + ": not usable at " + std::to_string(info.rate_hz) +
                     " Hz (OpenAL Soft took " + info.hrtf_name +
                     " instead); give the --rate it was made for");
  if (!out.hrtf && info.hrtf)
    throw AudioError("--no-hrtf: this OpenAL Soft device forces HRTF (" +
                     std::string(HrtfStatusName(status)) + ")");
  return info;
}

}  // namespace

std::vector<std::string> HrtfNames() {
  const AlcExtensions& ext = Extensions();
  if (!ext.loopback_open) return {};
  ALCdevice* device = ext.loopback_open(nullptr);
  if (!device) return {};
  std::vector<std::string> names = DeviceHrtfNames(device);
  alcCloseDevice(device);
  return names;
}

// --- AlScene --------------------------------------------------------------------------------

// One OpenAL Soft device and context with the listener, the burst buffers (one per burst length)
// and a pool of sources reused in turn. Used from one thread at a time; every call makes the
// context current on the calling thread (ALC_EXT_thread_local_context), so sinks can coexist.
class AlScene {
 public:
  AlScene(ALCdevice* device, const AudioSinkParams& params, bool loopback);
  ~AlScene();
  AlScene(const AlScene&) = delete;
  AlScene& operator=(const AlScene&) = delete;

  // The listener at the origin, upright, facing the device's heading.
  void Listen(const core::DeviceState& device);
  // A burst at the event's world position, its gain from the distance law.
  void Start(const core::SoundEvent& event);
  // The vibrator's buzz: a looping source at the listener, on or off.
  void Buzz(bool on);
  // The next `frames` stereo frames of a loopback device.
  void RenderInto(float* out, std::int64_t frames);
  const AudioDeviceInfo& Info() const { return info_; }

 private:
  void MakeCurrent() const;
  ALuint BufferFor(core::SoundKind kind, double duration_s);
  ALuint NextSource();

  ALCdevice* device_;
  ALCcontext* context_ = nullptr;
  SoundParams sound_;
  AudioDeviceInfo info_;
  std::map<std::pair<core::SoundKind, std::int64_t>, ALuint> buffers_;  // by kind and samples
  std::vector<ALuint> sources_;
  std::size_t next_source_ = 0;
  ALuint buzz_source_ = 0, buzz_buffer_ = 0;  // made on the first Buzz(true)
};

AlScene::AlScene(ALCdevice* device, const AudioSinkParams& params, bool loopback)
    : device_(device), sound_(params.sound) {
  try {
    // the context with HRTF as asked (ALC_SOFT_HRTF), then what the device made of it
    const std::vector<ALCint> attributes = ContextAttributes(device_, params.output, loopback);
    context_ = alcCreateContext(device_, attributes.data());
    if (!context_)
      throw AudioError("OpenAL Soft could not create a context (error " +
                       std::to_string(alcGetError(device_)) + ")");
    info_ = CheckDevice(device_, params.output);
  } catch (...) {
    if (context_) alcDestroyContext(context_);
    alcCloseDevice(device_);
    throw;
  }
  MakeCurrent();
  // our own gain law instead of OpenAL's distance models
  alDistanceModel(AL_NONE);
  Listen(core::DeviceState{});
  // the constructing thread lets go of the context (it may end before the scene is used)
  if (Extensions().set_thread_context) Extensions().set_thread_context(nullptr);
}

AlScene::~AlScene() {
  MakeCurrent();
  for (ALuint s : sources_) alSourceStop(s);
  if (!sources_.empty()) alDeleteSources(static_cast<ALsizei>(sources_.size()), sources_.data());
  for (const auto& [n, b] : buffers_) alDeleteBuffers(1, &b);
  if (buzz_source_ != 0) alSourceStop(buzz_source_), alDeleteSources(1, &buzz_source_);
  if (buzz_buffer_ != 0) alDeleteBuffers(1, &buzz_buffer_);
  if (Extensions().set_thread_context) Extensions().set_thread_context(nullptr);
  alcMakeContextCurrent(nullptr);
  alcDestroyContext(context_);
  alcCloseDevice(device_);
}

void AlScene::MakeCurrent() const {
  if (Extensions().set_thread_context)
    Extensions().set_thread_context(context_);
  else
    alcMakeContextCurrent(context_);
}

void AlScene::Listen(const core::DeviceState& device) {
  // no heading (looking straight down or up): the listener keeps its last pose
  if (!std::isfinite(device.heading_deg)) return;
  MakeCurrent();
  // facing the heading on the ground (the CPH's angle: x = cos, z = sin), up = the world's y
  const double b = device.heading_deg * M_PI / 180.0;
  const ALfloat orientation[6] = {
      static_cast<ALfloat>(std::cos(b)), 0, static_cast<ALfloat>(std::sin(b)), 0, 1, 0};
  alListener3f(AL_POSITION, 0, 0, 0);
  alListenerfv(AL_ORIENTATION, orientation);
}

void AlScene::Start(const core::SoundEvent& e) {
  MakeCurrent();
  const ALuint source = NextSource();
  alSourcei(source, AL_BUFFER, static_cast<ALint>(BufferFor(e.kind, e.duration_s)));
  // where the obstacle is, in the world (the listener turns, the source stays)
  const float y = sound_.ear_level ? 0.0f : e.position_gl.y();
  alSourcei(source, AL_SOURCE_RELATIVE, AL_FALSE);
  alSource3f(source, AL_POSITION, e.position_gl.x(), y, e.position_gl.z());
  // closer is louder
  alSourcef(source, AL_GAIN, static_cast<ALfloat>(DistanceGain(e.distance_m, sound_.gain)));
  alSourcePlay(source);
}

void AlScene::Buzz(bool on) {
  MakeCurrent();
  if (buzz_source_ == 0) {
    if (!on) return;
    // the rumble's loop on a source that moves with the listener, at its centre
    const std::vector<float> loop = RumbleLoop(RumbleParams{}, info_.rate_hz);
    alGenBuffers(1, &buzz_buffer_);
    alBufferData(buzz_buffer_, AL_FORMAT_MONO_FLOAT32, loop.data(),
                 static_cast<ALsizei>(loop.size() * sizeof(float)), info_.rate_hz);
    alGenSources(1, &buzz_source_);
    alSourcei(buzz_source_, AL_BUFFER, static_cast<ALint>(buzz_buffer_));
    alSourcei(buzz_source_, AL_LOOPING, AL_TRUE);
    alSourcei(buzz_source_, AL_SOURCE_RELATIVE, AL_TRUE);
    alSource3f(buzz_source_, AL_POSITION, 0, 0, 0);
    if (alGetError() != AL_NO_ERROR) throw AudioError("OpenAL Soft refused the buzz source");
  }
  ALint state = AL_STOPPED;
  alGetSourcei(buzz_source_, AL_SOURCE_STATE, &state);
  if (on && state != AL_PLAYING) alSourcePlay(buzz_source_);
  if (!on && state == AL_PLAYING) alSourceStop(buzz_source_);
}

void AlScene::RenderInto(float* out, std::int64_t frames) {
  MakeCurrent();
  // in pieces that fit ALCsizei
  constexpr std::int64_t kChunk = 1 << 20;
  for (std::int64_t done = 0; done < frames; done += kChunk)
    Extensions().render_samples(device_, out + 2 * done,
                                static_cast<ALCsizei>(std::min(kChunk, frames - done)));
}

ALuint AlScene::BufferFor(core::SoundKind kind, double duration_s) {
  const std::pair key(kind, SampleAt(duration_s, 0, info_.rate_hz));
  if (auto it = buffers_.find(key); it != buffers_.end()) return it->second;
  // the burst (or the hazard's tone), synthesised once per kind and length
  const std::vector<float> burst =
      kind == core::SoundKind::kObstacle
          ? SynthesizeBurst(sound_.burst, duration_s, info_.rate_hz)
          : SynthesizeHazardTone(sound_.hazard_tone, kind, duration_s, info_.rate_hz);
  ALuint buffer = 0;
  alGenBuffers(1, &buffer);
  alBufferData(buffer, AL_FORMAT_MONO_FLOAT32, burst.data(),
               static_cast<ALsizei>(burst.size() * sizeof(float)), info_.rate_hz);
  if (alGetError() != AL_NO_ERROR) throw AudioError("OpenAL Soft refused the burst buffer");
  buffers_[key] = buffer;
  return buffer;
}

ALuint AlScene::NextSource() {
  // the next source that is not playing, in turn
  for (std::size_t k = 0; k < sources_.size(); ++k) {
    const std::size_t i = (next_source_ + k) % sources_.size();
    ALint state = AL_STOPPED;
    alGetSourcei(sources_[i], AL_SOURCE_STATE, &state);
    if (state == AL_PLAYING) continue;
    next_source_ = (i + 1) % sources_.size();
    return sources_[i];
  }
  // all busy: one more source
  ALuint source = 0;
  alGenSources(1, &source);
  if (alGetError() != AL_NO_ERROR) throw AudioError("OpenAL Soft has no more sources");
  sources_.push_back(source);
  return source;
}

// --- LoopbackSink ---------------------------------------------------------------------------

// One render of the timeline through one loopback device: the steps are taken as they are
// recorded, kept in RendersBefore order, and rendered up to a horizon.
struct LoopbackSink::Stream {
  // Mixed after a burst's last sample: OpenAL Soft 1.19's HRTF tail is at most HRIR_LENGTH +
  // HRTF_HISTORY_LENGTH = 128 + 64 samples (4.4 ms at 44.1 kHz; 57 samples measured with KEMAR).
  static constexpr double kTailS = 0.005;

  Stream(std::unique_ptr<AlScene> scene, double from, bool skip)
      : al(std::move(scene)), from_s(from), skip_silence(skip && al->Info().hrtf) {
    audio.rate_hz = al->Info().rate_hz;
  }

  // What was recorded since the last look, merged into the steps still to come.
  void Take(std::span<const core::DeviceState> new_poses,
            std::span<const core::SoundEvent> new_events,
            std::span<const core::VibrationChange> new_buzz) {
    for (const core::VibrationChange& b : new_buzz)
      buzz.emplace_back(SampleAt(b.time_s, from_s, audio.rate_hz), b.on);
    const std::vector<TimelineStep> steps =
        ScheduleTimeline(new_poses, new_events, from_s, audio.rate_hz,
                         std::numeric_limits<std::int64_t>::max(), poses.size(), events.size());
    poses.insert(poses.end(), new_poses.begin(), new_poses.end());
    events.insert(events.end(), new_events.begin(), new_events.end());
    std::vector<TimelineStep> merged;
    std::merge(pending.begin() + static_cast<std::ptrdiff_t>(next), pending.end(), steps.begin(),
               steps.end(), std::back_inserter(merged), RendersBefore);
    pending = std::move(merged);
    next = 0;
  }

  // Renders up to the sample `horizon`, taking every step before it in turn.
  void AdvanceTo(std::int64_t horizon) {
    if (horizon <= rendered) return;
    audio.samples.resize(static_cast<std::size_t>(2 * horizon), 0.0f);
    for (; next < pending.size() && pending[next].sample < horizon; ++next) {
      // mix up to the step, then take it
      const TimelineStep& step = pending[next];
      BuzzBefore(step.sample);
      RenderTo(step.sample);
      if (step.kind == TimelineStep::Kind::kListener) {
        al->Listen(poses[step.index]);
      } else {
        // the burst sounds, with its tail, until here
        const core::SoundEvent& e = events[step.index];
        al->Start(e);
        audible_until = std::max(audible_until,
                                 step.sample + SampleAt(e.duration_s + kTailS, 0, audio.rate_hz));
      }
    }
    BuzzBefore(horizon);
    RenderTo(horizon);
  }

  // Takes the buzz's changes before the sample `before`, each at its own sample.
  void BuzzBefore(std::int64_t before) {
    for (; next_buzz < buzz.size() && buzz[next_buzz].first < before; ++next_buzz) {
      const auto [sample, on] = buzz[next_buzz];
      RenderTo(sample);
      al->Buzz(on);
      buzzing = on;
      // the buzz's tail, as a burst's
      if (!on) audible_until = std::max(audible_until, sample + SampleAt(kTailS, 0, audio.rate_hz));
    }
  }

  // Mixes up to `sample`; what lies past the last audible sample stays zero unmixed.
  void RenderTo(std::int64_t sample) {
    if (sample <= rendered) return;
    const std::int64_t mixed_to =
        skip_silence && !buzzing ? std::clamp(audible_until, rendered, sample) : sample;
    if (mixed_to > rendered)
      al->RenderInto(audio.samples.data() + 2 * rendered, mixed_to - rendered);
    rendered = sample;
  }

  std::unique_ptr<AlScene> al;
  double from_s;
  StereoAudio audio;
  std::int64_t rendered = 0;             // frames rendered so far
  std::vector<core::DeviceState> poses;  // the sink's records, as far as taken
  std::vector<core::SoundEvent> events;
  std::vector<TimelineStep> pending;  // in RendersBefore order, from `next` on
  std::size_t next = 0;
  bool skip_silence = true;
  std::int64_t audible_until = 0;                   // no burst or tail sounds from this sample on
  std::vector<std::pair<std::int64_t, bool>> buzz;  // the buzz's changes by sample, as taken
  std::size_t next_buzz = 0;
  bool buzzing = false;
};

LoopbackSink::LoopbackSink(AudioSinkParams params)
    : params_(std::move(params)),
      first_(std::make_unique<AlScene>(OpenLoopbackDevice(params_.output), params_, true)) {
  info_ = first_->Info();
}

LoopbackSink::~LoopbackSink() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    finish_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void LoopbackSink::Play(const core::SoundEvent& event, const core::DeviceState& device) {
  std::lock_guard lock(mutex_);
  // nothing starts before the listener's latest pose: that part may be rendered already
  core::DeviceState pose = device;
  pose.time_s = std::max(pose.time_s, horizon_s_);
  core::SoundEvent e = event;
  e.start_s = std::max(e.start_s, horizon_s_);
  poses_.push_back(pose);
  events_.push_back(e);
}

void LoopbackSink::MoveListener(const core::DeviceState& device) {
  {
    std::lock_guard lock(mutex_);
    core::DeviceState pose = device;
    pose.time_s = std::max(pose.time_s, horizon_s_);
    poses_.push_back(pose);
    horizon_s_ = pose.time_s;
  }
  // the render ahead may go on up to here
  wake_.notify_all();
}

void LoopbackSink::SetBuzz(double t_s, bool on) {
  std::lock_guard lock(mutex_);
  buzz_.push_back({std::max(t_s, horizon_s_), on});
}

std::size_t LoopbackSink::EventCount() const {
  std::lock_guard lock(mutex_);
  return events_.size();
}

void LoopbackSink::RenderAhead(double from_s, double expected_to_s) {
  if (thread_.joinable() || !first_) throw std::logic_error("RenderAhead: only once, first");
  ahead_ = std::make_unique<Stream>(std::move(first_), from_s, params_.skip_silence);
  // the buffer to reserve: the expected length, at most an hour (a hint, not a limit)
  const double hour_samples = 2.0 * 3600 * ahead_->audio.rate_hz;
  const double expected =
      2.0 * static_cast<double>(SampleAt(expected_to_s, from_s, ahead_->audio.rate_hz));
  const auto expected_samples = static_cast<std::size_t>(std::clamp(expected, 0.0, hour_samples));
  thread_ = std::thread([this, expected_samples] {
    // nothing may escape a thread: a failure is kept for Render
    try {
      AheadLoop(expected_samples);
    } catch (...) {
      ahead_failure_ = std::current_exception();
      if (Extensions().set_thread_context) Extensions().set_thread_context(nullptr);
    }
  });
}

void LoopbackSink::AheadLoop(std::size_t expected_samples) {
  // the preview's buffer at once, on this thread while the caller goes on with the frames
  std::vector<float>& samples = ahead_->audio.samples;
  samples.reserve(expected_samples);
  Prefault(samples.data(), samples.capacity() * sizeof(float));
  std::unique_lock lock(mutex_);
  double rendered_to_s = -std::numeric_limits<double>::infinity();
  for (;;) {
    // wait for the horizon to move, or for Render
    wake_.wait(lock, [&] { return finish_ || horizon_s_ > rendered_to_s; });
    if (finish_) break;
    // copy what is new, render it without the lock
    const std::vector<core::DeviceState> poses(poses_.begin() + ahead_->poses.size(), poses_.end());
    const std::vector<core::SoundEvent> events(events_.begin() + ahead_->events.size(),
                                               events_.end());
    const std::vector<core::VibrationChange> buzz(buzz_.begin() + ahead_->buzz.size(), buzz_.end());
    rendered_to_s = horizon_s_;
    lock.unlock();
    ahead_->Take(poses, events, buzz);
    ahead_->AdvanceTo(SampleAt(rendered_to_s, ahead_->from_s, ahead_->audio.rate_hz));
    lock.lock();
  }
  // this thread lets go of the context
  if (Extensions().set_thread_context) Extensions().set_thread_context(nullptr);
}

StereoAudio LoopbackSink::Render(double from_s, double to_s) {
  std::unique_ptr<Stream> stream;
  if (thread_.joinable()) {
    // the render ahead stops where it is
    {
      std::lock_guard lock(mutex_);
      finish_ = true;
    }
    wake_.notify_all();
    thread_.join();
    finish_ = false;
    if (ahead_failure_) std::rethrow_exception(std::exchange(ahead_failure_, nullptr));
    stream = std::move(ahead_);
    if (stream->from_s != from_s) throw std::logic_error("Render: from_s differs from RenderAhead");
  } else {
    // a fresh device for every render but the first
    std::unique_ptr<AlScene> al =
        first_ ? std::move(first_)
               : std::make_unique<AlScene>(OpenLoopbackDevice(params_.output), params_, true);
    stream = std::make_unique<Stream>(std::move(al), from_s, params_.skip_silence);
  }
  // the rest of the records, up to the end
  {
    std::lock_guard lock(mutex_);
    stream->Take(std::span(poses_).subspan(stream->poses.size()),
                 std::span(events_).subspan(stream->events.size()),
                 std::span(buzz_).subspan(stream->buzz.size()));
  }
  const std::int64_t end = SampleAt(to_s, from_s, stream->audio.rate_hz);
  stream->AdvanceTo(end);
  stream->audio.samples.resize(static_cast<std::size_t>(2 * end));
  return std::move(stream->audio);
}

// --- LiveSink -------------------------------------------------------------------------------

// The live sink's thread: a queue of listener moves and bursts by wall-clock time.
struct LiveSink::Scheduler {
  using Clock = std::chrono::steady_clock;
  struct Item {
    enum class Kind { kListener, kBurst, kBuzzOn, kBuzzOff };
    Kind kind = Kind::kListener;
    core::SoundEvent event;
    core::DeviceState device;
  };

  explicit Scheduler(const AudioSinkParams& params) : al(OpenDefault(), params, false) {
    thread = std::thread([this] { Run(); });
  }
  ~Scheduler() {
    {
      std::lock_guard lock(mutex);
      stop = true;
    }
    wake.notify_all();
    thread.join();
  }

  static ALCdevice* OpenDefault() {
    ALCdevice* device = alcOpenDevice(nullptr);
    if (!device)
      throw AudioError(
          "no audio playback device: OpenAL Soft could not open the default output (no sound "
          "card or sound server?); render a preview with `vwc audio` instead");
    return device;
  }

  // simulated time -> wall clock, fixed by the first call
  Clock::time_point WallTime(double sim_s, double now_sim_s) {
    if (!epoch)
      epoch = Clock::now() -
              std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(now_sim_s));
    return *epoch +
           std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(sim_s));
  }

  void Push(double sim_s, double now_sim_s, Item item) {
    {
      std::lock_guard lock(mutex);
      queue.emplace(WallTime(sim_s, now_sim_s), std::move(item));
    }
    wake.notify_all();
  }

  void Run() {
    std::unique_lock lock(mutex);
    while (!stop) {
      // sleep until the next item is due
      if (queue.empty()) {
        wake.wait(lock);
        continue;
      }
      if (queue.begin()->first > Clock::now()) {
        wake.wait_until(lock, queue.begin()->first);
        continue;
      }
      const Item item = queue.begin()->second;
      queue.erase(queue.begin());
      // play it outside the lock
      lock.unlock();
      if (item.kind == Item::Kind::kBurst)
        al.Start(item.event);
      else if (item.kind == Item::Kind::kListener)
        al.Listen(item.device);
      else
        al.Buzz(item.kind == Item::Kind::kBuzzOn);
      lock.lock();
    }
    // this thread lets go of the context
    if (Extensions().set_thread_context) Extensions().set_thread_context(nullptr);
  }

  AlScene al;
  std::mutex mutex;
  std::condition_variable wake;
  std::multimap<Clock::time_point, Item> queue;
  std::optional<Clock::time_point> epoch;
  bool stop = false;
  std::thread thread;  // last: starts when everything above is built
};

LiveSink::LiveSink(AudioSinkParams params) : scheduler_(std::make_unique<Scheduler>(params)) {}

LiveSink::~LiveSink() = default;

void LiveSink::Play(const core::SoundEvent& event, const core::DeviceState& device) {
  using Kind = Scheduler::Item::Kind;
  scheduler_->Push(device.time_s, device.time_s, {Kind::kListener, {}, device});
  scheduler_->Push(event.start_s, device.time_s, {Kind::kBurst, event, {}});
}

void LiveSink::MoveListener(const core::DeviceState& device) {
  scheduler_->Push(device.time_s, device.time_s, {Scheduler::Item::Kind::kListener, {}, device});
}

void LiveSink::SetBuzz(double t_s, bool on) {
  using Kind = Scheduler::Item::Kind;
  scheduler_->Push(t_s, t_s, {on ? Kind::kBuzzOn : Kind::kBuzzOff, {}, {}});
}

const AudioDeviceInfo& LiveSink::Info() const { return scheduler_->al.Info(); }

// --- WAV ------------------------------------------------------------------------------------

namespace {

// `bytes` little-endian bytes of value at out, or appended to it.
void PutLe(char* out, std::uint32_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out[i] = static_cast<char>((value >> (8 * i)) & 0xff);
}
void PutLe(std::string& out, std::uint32_t value, int bytes) {
  char le[4];
  PutLe(le, value, bytes);
  out.append(le, static_cast<std::size_t>(bytes));
}

std::uint32_t FloatBits(float v) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &v, sizeof(bits));
  return bits;
}

// 16-bit PCM: clipped to [-1, 1], rounded to the nearest step, halves away from zero (as
// std::lround; the sum is exact in double, so truncating it rounds; no libm call per sample).
std::int16_t Pcm16(float v) {
  const float x = std::clamp(v, -1.0f, 1.0f) * 32767.0f;
  return static_cast<std::int16_t>(double(x) + std::copysign(0.5, double(x)));
}

// The samples as little-endian s16 or float bytes, in chunks of 64 KiB.
void PutSamples(const std::vector<float>& samples, bool is_float, std::ostream& out) {
  const std::size_t bytes_per_sample = is_float ? 4 : 2, chunk = 32768 / bytes_per_sample * 2;
  std::vector<std::int16_t> pcm(chunk);
  std::vector<char> bytes(chunk * bytes_per_sample);
  for (std::size_t first = 0; first < samples.size(); first += chunk) {
    const std::size_t n = std::min(chunk, samples.size() - first);
    const float* in = samples.data() + first;
    char* at = bytes.data();
    if (is_float) {
      for (std::size_t k = 0; k < n; ++k, at += 4) PutLe(at, FloatBits(in[k]), 4);
    } else {
      // converted in a loop the compiler vectorises; a little-endian host writes them as they are
      for (std::size_t k = 0; k < n; ++k) pcm[k] = Pcm16(in[k]);
      if constexpr (std::endian::native == std::endian::little) {
        out.write(reinterpret_cast<const char*>(pcm.data()), static_cast<std::streamsize>(n * 2));
        continue;
      }
      for (std::size_t k = 0; k < n; ++k, at += 2) PutLe(at, static_cast<std::uint16_t>(pcm[k]), 2);
    }
    out.write(bytes.data(), static_cast<std::streamsize>(n * bytes_per_sample));
  }
}

}  // namespace

void WriteWav(std::ostream& stream, const StereoAudio& audio, SampleFormat format) {
  const bool is_float = format == SampleFormat::kFloat;
  const std::uint32_t channels = 2, bytes_per_sample = is_float ? 4 : 2;
  const auto data_bytes = static_cast<std::uint32_t>(audio.samples.size() * bytes_per_sample);
  const std::uint32_t fmt_bytes = is_float ? 18 : 16;
  const std::uint32_t fact_bytes = is_float ? 12 : 0;
  std::string header;
  // RIFF header
  header += "RIFF";
  PutLe(header, 4 + (8 + fmt_bytes) + fact_bytes + (8 + data_bytes), 4);
  header += "WAVE";
  // fmt: PCM (1) or IEEE float (3), stereo
  header += "fmt ";
  PutLe(header, fmt_bytes, 4);
  PutLe(header, is_float ? 3 : 1, 2);
  PutLe(header, channels, 2);
  PutLe(header, static_cast<std::uint32_t>(audio.rate_hz), 4);
  PutLe(header, static_cast<std::uint32_t>(audio.rate_hz) * channels * bytes_per_sample, 4);
  PutLe(header, channels * bytes_per_sample, 2);
  PutLe(header, 8 * bytes_per_sample, 2);
  if (is_float) PutLe(header, 0, 2);  // cbSize
  // fact: the frame count, required for non-PCM data
  if (is_float) {
    header += "fact";
    PutLe(header, 4, 4);
    PutLe(header, static_cast<std::uint32_t>(audio.Frames()), 4);
  }
  // the samples, little-endian
  header += "data";
  PutLe(header, data_bytes, 4);
  stream.write(header.data(), static_cast<std::streamsize>(header.size()));
  PutSamples(audio.samples, is_float, stream);
}

std::string WavBytes(const StereoAudio& audio, SampleFormat format) {
  std::ostringstream out;
  WriteWav(out, audio, format);
  return std::move(out).str();
}

}  // namespace vwc::sim
