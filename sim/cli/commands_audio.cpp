// `vwc audio`: hear what the user would hear walking through a scene (§3.3.2): the scene through
// the device pipeline at 5 FPS of simulated time, its radar bursts rendered binaurally by an
// OpenAL Soft loopback device into a WAV file, and the vibration as a track beside it.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <utility>

#include "core/input/input_checks.h"
#include "core/input/input_limits.h"
#include "core/runtime.h"
#include "core/virtual_clock_runtime.h"
#include "core/warnings.h"
#include "sim/audio/audio_render.h"
#include "sim/audio/audio_sink.h"
#include "sim/cli/cli.h"
#include "sim/io/atomic_output.h"
#include "sim/io/frame_source.h"
#include "sim/io/pcd_reader.h"
#include "sim/process/prefault.h"

namespace vwc::sim {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using Clock = std::chrono::steady_clock;

// Frames the renderer may be ahead of the pipeline: enough to even out the three threads
// (renderer, pipeline, audio) on two cores.
constexpr int kFramesAhead = 8;

struct AudioOptions {
  std::string source;  // scene name, scene file or frames folder
  std::string out;     // the WAV file
  std::string method{core::MethodName(core::DefaultMethod())};
  double seconds = 0;  // 0: the whole scene
  std::uint64_t seed = 1;
  std::string sensor;  // --sensor: overrides the scene's profile
  std::string hrtf;    // empty: OpenAL Soft's choice for the rate
  bool no_hrtf = false;
  int rate_hz = 48000;
  std::string format = "s16";
  std::string timing = "phab2pro";  // the device's stage times (core/virtual_clock_runtime.h)
  bool vibration_audio = false;
  bool json = false;
};

// What one run made, for the summary.
struct AudioRun {
  std::string source;
  double duration_s = 0;
  std::size_t sound_events = 0;
  std::size_t vibration_changes = 0;
  AudioDeviceInfo device;
  double frames_s = 0, audio_s = 0, total_s = 0;  // wall-clock times
  fs::path csv, json_track;
};

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// The vibration track beside the WAV: preview.wav -> preview.vibration.csv / .json.
fs::path TrackPath(const fs::path& wav, const char* ext) {
  return wav.parent_path() / (wav.stem().string() + ".vibration." + ext);
}

// Fails before any work when the WAV cannot be written where asked.
void CheckWritable(const fs::path& out) {
  const fs::path dir = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  if (fs::is_directory(out)) throw InputError("-o " + out.string() + ": is a folder");
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(out, ec);
  if (fs::exists(st) && !fs::is_regular_file(st))
    throw InputError("-o " + out.string() + ": exists and is not a regular file");
  if (!fs::is_directory(dir))
    throw InputError("-o " + out.string() + ": no folder " + dir.string());
  if (::access(dir.c_str(), W_OK) != 0)
    throw InputError("-o " + out.string() + ": folder " + dir.string() + " is not writable");
}

// At most `seconds` of the source at 5 FPS (0: all of it).
int MaxFrames(double seconds, double frame_period_s) {
  if (seconds <= 0) return 0;
  return std::max(1, static_cast<int>(std::ceil(seconds / frame_period_s - 1e-9)));
}

// The sound's defaults (sim/audio/audio_render.h), the output as asked.
AudioSinkParams SinkParams(const AudioOptions& o) {
  AudioSinkParams p;
  p.output.rate_hz = o.rate_hz;
  p.output.hrtf = !o.no_hrtf;
  p.output.hrtf_name = o.hrtf;
  return p;
}

void PrintSummary(const AudioOptions& o, const AudioRun& r) {
  const double factor = r.total_s > 0 ? r.duration_s / r.total_s : 0;
  if (o.json) {
    const json j = {
        {"source", r.source},
        {"output", o.out},
        {"vibration_csv", r.csv.string()},
        {"vibration_json", r.json_track.string()},
        {"duration_s", r.duration_s},
        {"sound_events", r.sound_events},
        {"vibration_changes", r.vibration_changes},
        {"rate_hz", r.device.rate_hz},
        {"format", o.format},
        {"hrtf", r.device.hrtf ? json(r.device.hrtf_name) : json(nullptr)},
        {"method", o.method},
        {"timing", o.timing},
        {"seed", o.seed},
        {"wall_s", {{"frames", r.frames_s}, {"audio_and_files", r.audio_s}, {"total", r.total_s}}},
        {"realtime_factor", factor}};
    std::cout << j.dump() << std::endl;
    return;
  }
  std::printf("vwc audio: %s, %.1f s, %zu sound events, %zu vibration changes -> %s\n",
              input::Shown(r.source).c_str(), r.duration_s, r.sound_events, r.vibration_changes,
              input::Shown(o.out).c_str());
  std::printf(
      "  %d Hz %s, %s; rendered in %.3f s (frames + pipeline %.3f s, audio + files %.3f s): "
      "%.0fx real time\n",
      r.device.rate_hz, o.format.c_str(),
      r.device.hrtf ? ("HRTF " + r.device.hrtf_name).c_str() : "no HRTF (panning)", r.total_s,
      r.frames_s, r.audio_s, factor);
}

// The frames through the ground stage and the device's runtime on the virtual clock, the sink
// rendering alongside; the simulated times of the first and the last frame.
// Only the frames within `seconds` of the first (0: all), and never a preview longer than
// input::kMaxPreviewSeconds (a frame later than that is refused, naming the source).
std::pair<double, double> PlayThrough(FrameSource& source, const core::GroundStage& stage,
                                      core::VirtualClockRuntime& runtime, LoopbackSink& sink,
                                      double frame_period_s, double seconds) {
  double first_s = 0, last_s = 0;
  // the next frames render on a second thread while the pipeline runs on this one
  ForEachFrame(
      source,
      [&](SourceFrame& f) {
        // the preview starts with the first frame, rendered on the sink's thread as frames come
        if (f.index == 0) {
          first_s = f.frame.timestamp_s;
          sink.RenderAhead(first_s, first_s + source.Count() * frame_period_s);
        }
        // the preview's length: as asked, and within the limit whatever the timestamps say
        const double after_s = f.frame.timestamp_s - first_s;
        if (seconds > 0 && after_s >= seconds) return;
        if (after_s + frame_period_s > input::kMaxPreviewSeconds)
          throw InputError(
              input::Printable(source.Name()) + ": frame " + std::to_string(f.index) + " comes " +
              input::ShortNumber(after_s) + " s after the first; a preview is at most " +
              input::ShortNumber(input::kMaxPreviewSeconds) + " s long (give --seconds)");
        // the ground stage, then the frame reaches the runtime at its timestamp (the warning cycles
        // due before it run first: their bursts start before this frame's pose)
        core::GroundStageResult ground = stage(f.frame);
        const core::DeviceState device = ground.device;
        runtime.Publish(f.frame.timestamp_s, f.frame.points.size(), std::move(ground),
                        f.frame.has_pose);
        // the listener follows the device every frame
        sink.MoveListener(device);
        last_s = f.frame.timestamp_s;
      },
      kFramesAhead);
  // the warning cycles still under way when the last frame's period ends
  runtime.AdvanceTo(last_s + frame_period_s);
  return {first_s, last_s};
}

// The WAV and the vibration tracks beside it, all checked and opened before any work (a track
// that cannot be written fails at once, not after the WAV was replaced), committed together once
// all are written.
struct AudioFiles {
  explicit AudioFiles(const fs::path& wav)
      : csv_path(TrackPath(wav, "csv")),
        json_path(TrackPath(wav, "json")),
        hazard_csv_path(TrackPath(wav, "hazard.csv")) {
    for (const fs::path& p : {wav, csv_path, json_path, hazard_csv_path}) CheckReplaceableFile(p);
    this->wav = std::make_unique<StagedFile>(wav);
    csv = std::make_unique<StagedFile>(csv_path);
    hazard_csv = std::make_unique<StagedFile>(hazard_csv_path);
    json_track = std::make_unique<StagedFile>(json_path);
  }
  fs::path csv_path, json_path, hazard_csv_path;
  std::unique_ptr<StagedFile> wav, csv, hazard_csv, json_track;
};

// The WAV and the vibration track beside it: every file written, then each put in place.
void WriteOutputs(const AudioOptions& o, const StereoAudio& audio,
                  const std::vector<core::VibrationChange>& changes,
                  const std::vector<core::HazardPulse>& pulses, double first_s, AudioFiles& files,
                  AudioRun& run) {
  const SampleFormat format = o.format == "float" ? SampleFormat::kFloat : SampleFormat::kS16;
  WriteWav(files.wav->Stream(), audio, format);
  run.csv = files.csv_path;
  run.json_track = files.json_path;
  json track = VibrationJson(changes, first_s, run.duration_s);
  // beyond the thesis: the double pulses of the floor's end ahead (core/hazard.h)
  track["hazard_pulses"] = HazardPulsesJson(pulses, first_s);
  track["source"] = run.source, track["method"] = o.method, track["seed"] = o.seed;
  // the virtual clock's profile; absent for zero, whose track is the lockstep run's byte for byte
  if (o.timing != "zero") track["timing"] = o.timing;
  files.csv->Write(VibrationCsv(changes, first_s));
  files.hazard_csv->Write(HazardPulsesCsv(pulses, first_s));
  files.json_track->Write(track.dump(2) + "\n");
  for (StagedFile* f :
       {files.wav.get(), files.csv.get(), files.hazard_csv.get(), files.json_track.get()})
    f->Commit();
}

int Run(const AudioOptions& o) {
  // one huge-page heap (sim/process/prefault.h): 12 900 -> 5 000 page faults, median 4.55 -> 3.79 s
  UseHugePageHeap();
  const Clock::time_point start = Clock::now();
  const core::AcousticParams acoustic;                    // the radar's defaults (core/warnings.h)
  const double frame_period_s = acoustic.cycle_period_s;  // one warning cycle per frame, 5 FPS
  // everything that can be checked before the work: the output, the audio device, the source
  CheckWritable(o.out);
  AudioFiles files(o.out);
  // the audio device opens on a second thread while the scene loads and its renderer starts
  std::future<std::unique_ptr<LoopbackSink>> opening = std::async(
      std::launch::async, [&o] { return std::make_unique<LoopbackSink>(SinkParams(o)); });
  std::unique_ptr<FrameSource> source = OpenSceneOrFrames(
      o.source, {o.seed, true, MaxFrames(o.seconds, frame_period_s), false, o.sensor});
  const std::unique_ptr<LoopbackSink> sink_owner = opening.get();
  LoopbackSink& sink = *sink_owner;
  const core::PipelineParams params = PipelineParamsFor(o.method, *source);
  if (source->Count() == 0) throw InputError(o.source + ": no frames");
  // the device's runtime on the virtual clock: ground detection, then per warning cycle the CPH
  // and each warning module in turn (§3.4.3), with the newest pose (zero: the lockstep run)
  core::TactileWarning tactile;
  core::AcousticWarning acoustic_warning(&sink, acoustic);
  core::VirtualClockRuntime runtime({&tactile, &acoustic_warning}, TimingOption(o.timing),
                                    params.cph, source->NewestPose());
  AudioRun run;
  run.source = source->Name();
  const auto [first_s, last_s] =
      PlayThrough(*source, core::DetectGroundStage(params.ground, nullptr, params.hazard), runtime,
                  sink, frame_period_s, o.seconds);
  run.frames_s = Seconds(start);
  // the preview: from the first frame to the end of the last warning cycle
  const Clock::time_point audio_start = Clock::now();
  run.duration_s = last_s - first_s + frame_period_s;
  StereoAudio audio = sink.Render(first_s, first_s + run.duration_s);
  // the vibrator, heard if asked for, and as a track
  const std::vector<core::VibrationChange> changes = tactile.Changes();
  const std::vector<core::HazardPulse> pulses = tactile.HazardPulses();
  if (o.vibration_audio) {
    MixRumble(changes, first_s, audio.rate_hz, RumbleParams{}, audio.samples);
    MixHazardPulses(pulses, first_s, audio.rate_hz, HazardRumble(), audio.samples);
  }
  WriteOutputs(o, audio, changes, pulses, first_s, files, run);
  run.audio_s = Seconds(audio_start);
  run.total_s = Seconds(start);
  run.sound_events = sink.EventCount();
  run.vibration_changes = changes.size();
  run.device = sink.Info();
  PrintSummary(o, run);
  return 0;
}

}  // namespace

Command AddAudioCommand(CLI::App& app) {
  auto o = std::make_shared<AudioOptions>();
  CLI::App* cmd = app.add_subcommand(
      "audio",
      "Render a scene's acoustic warnings into a binaural WAV preview (HRTF, OpenAL Soft)");
  cmd->add_option("source", o->source, "Library scene, scene file, or frames folder")->required();
  cmd->add_option("-o,--out", o->out,
                  "The WAV file (written whole or not at all); the vibration "
                  "track goes beside it as NAME.vibration.csv and .json")
      ->required();
  AddMethodOption(cmd, o->method);
  cmd->add_option("--seconds", o->seconds, "Only the first S seconds of the scene")
      ->check(PositiveUpTo(input::kMaxAudioSeconds));
  cmd->add_option("--seed", o->seed, "Seed of the sensor noise (scenes)")->check(SeedValue());
  cmd->add_option("--sensor", o->sensor,
                  "Sensor profile (phab2pro, realistic or a profile file), instead of the scene's");
  CLI::Option* hrtf = cmd->add_option(
      "--hrtf", o->hrtf, "HRTF data set by name, e.g. default-48000 (OpenAL Soft's list)");
  cmd->add_flag("--no-hrtf", o->no_hrtf, "Plain stereo panning instead of HRTF")->excludes(hrtf);
  cmd->add_option("--rate", o->rate_hz, "Sample rate: 44100 or 48000")
      ->check(CLI::IsMember({44100, 48000}));
  cmd->add_option("--format", o->format, "Samples: s16 (16-bit PCM) or float (32-bit)")
      ->check(CLI::IsMember({"s16", "float"}));
  cmd->add_option("--timing", o->timing,
                  "The device's stage times: phab2pro (Tables 5.1/5.2, default: the preview "
                  "sounds with the phone's delay), desktop, or zero (no delay, as before)")
      ->check(CLI::IsMember(core::TimingProfileNames()));
  cmd->add_flag("--vibration-audio", o->vibration_audio,
                "Mix the vibrator into the preview as a low rumble on both channels");
  cmd->add_flag("--json", o->json, "Print the summary as one JSON object");
  return {cmd, [o] { return Run(*o); }};
}

}  // namespace vwc::sim
