// `vwc soak`: the device's threaded runtime (core/runtime.h: the Point Cloud Provider, the Ground
// Detection worker and the Warning worker, §3.4) walked through a long stretch of simulated time
// with the sound, for a leak (issue 13): a scene played over and over, its radar bursts rendered
// by an OpenAL Soft loopback device, one device a lap; the process's resident memory sampled
// every N frames into a CSV. A measurement, not a test (scripts/soak.sh reads the slope).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "core/input/input_checks.h"
#include "core/runtime.h"
#include "core/warnings.h"
#include "sim/audio/audio_sink.h"
#include "sim/cli/cli.h"
#include "sim/io/atomic_output.h"
#include "sim/io/frame_source.h"
#include "sim/io/pcd_reader.h"
#include "sim/process/prefault.h"

namespace vwc::sim {

namespace {

using Clock = std::chrono::steady_clock;

struct SoakOptions {
  std::string scene = "office_clutter";
  int frames = 18'000;     // an hour of simulated time at the sensor's 5 FPS (§3.1)
  int sample_every = 300;  // frames between RSS samples: one simulated minute
  std::string csv;         // the samples; empty: stdout only
  std::uint64_t seed = 1;
};

// The resident set of this process now, MB (/proc/self/statm: pages).
double RssMb() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  statm >> pages_total >> pages_resident;
  return pages_resident * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1 << 20);
}

// The acoustic module's sink for one lap at a time: the bursts go to the lap's loopback device,
// swapped between laps while the Warning worker waits for the next frame.
class LapSink : public core::AudioSink {
 public:
  void Play(const core::SoundEvent& event, const core::DeviceState& device) override {
    const std::lock_guard lock(mutex_);
    if (sink_) sink_->Play(event, device);
  }
  void Use(LoopbackSink* sink) {
    const std::lock_guard lock(mutex_);
    sink_ = sink;
  }

 private:
  std::mutex mutex_;
  LoopbackSink* sink_ = nullptr;
};

struct Sample {
  int frames = 0;
  double simulated_s = 0, wall_s = 0, rss_mb = 0;
};

std::string Csv(const std::vector<Sample>& samples) {
  std::ostringstream out;
  out << "frames,simulated_s,wall_s,rss_mb\n";
  for (const Sample& s : samples) {
    char line[128];
    std::snprintf(line, sizeof line, "%d,%.1f,%.2f,%.2f\n", s.frames, s.simulated_s, s.wall_s,
                  s.rss_mb);
    out << line;
  }
  return out.str();
}

int Run(const SoakOptions& o) {
  // the heap of `vwc audio` and `sim`, whose threads this runs (sim/process/prefault.h): without it
  // glibc gives the threads of each lap arenas of their own, and RSS climbs to a plateau 3 MB
  // higher
  UseHugePageHeap();
  const Clock::time_point start = Clock::now();
  // the samples' file checked and opened before the soak, not after it
  std::unique_ptr<StagedFile> csv;
  if (!o.csv.empty()) csv = std::make_unique<StagedFile>(o.csv);
  const core::AcousticParams acoustic;                    // the radar's defaults (core/warnings.h)
  const double frame_period_s = acoustic.cycle_period_s;  // 5 FPS (§3.1)
  // the first lap's source gives the method's parameters and the lap's length
  std::unique_ptr<FrameSource> source = OpenScene(o.scene, {o.seed, true, 0, false, {}});
  if (source->Count() == 0) throw InputError(o.scene + ": no frames");
  const core::PipelineParams params =
      PipelineParamsFor(std::string(core::MethodName(core::DefaultMethod())), *source);
  const double lap_s = source->Count() * frame_period_s;
  // the threaded runtime of §3.4, polled at a fortieth of the frame period so that a frame is
  // published as soon as the previous one was warned about (simulated time, not the wall clock)
  core::PointCloudProvider provider;
  core::GroundDetectionWorker ground(provider, core::DetectGroundStage(params.ground));
  core::TactileWarning tactile;
  LapSink lap_sink;
  core::AcousticWarning acoustic_warning(&lap_sink, acoustic);
  core::WarningWorkerParams worker;
  worker.poll_interval_s = frame_period_s / 40;
  worker.cph = params.cph;
  core::WarningWorker warning(ground, {&tactile, &acoustic_warning}, worker);

  std::vector<Sample> samples;
  int done = 0;
  for (int lap = 0; done < o.frames; ++lap) {
    if (lap > 0) source = OpenScene(o.scene, {o.seed + lap, true, 0, false, {}});
    // the lap's sound device; the lap's audio rendered at its end and dropped
    LoopbackSink sink;
    lap_sink.Use(&sink);
    const double offset_s = lap * lap_s;
    ForEachFrame(*source, [&](SourceFrame& f) {
      if (done >= o.frames) return;
      // the frames go on in simulated time lap after lap
      f.frame.timestamp_s += offset_s;
      const std::uint64_t sequence = provider.Publish(std::move(f.frame));
      if (!warning.WaitForSequence(sequence, std::chrono::seconds(60)))
        throw std::runtime_error("soak: the Warning worker did not answer frame " +
                                 std::to_string(done + 1) + " within 60 s");
      ++done;
      if (done % o.sample_every == 0 || done == 1)
        samples.push_back({done, done * frame_period_s,
                           std::chrono::duration<double>(Clock::now() - start).count(), RssMb()});
    });
    lap_sink.Use(nullptr);
    sink.Render(offset_s, offset_s + lap_s);
  }
  warning.Stop();
  ground.Stop();
  if (ground.FailedFrames() > 0)
    std::fprintf(stderr, "vwc soak: %llu frames failed in the ground stage\n",
                 static_cast<unsigned long long>(ground.FailedFrames()));
  if (csv) {
    csv->Write(Csv(samples));
    csv->Commit();
  }
  std::printf(
      "vwc soak: %s, %d frames (%.0f s simulated) in %.0f s, RSS %.1f -> %.1f MB over %zu "
      "samples\n",
      input::Shown(o.scene).c_str(), done, done * frame_period_s,
      std::chrono::duration<double>(Clock::now() - start).count(), samples.front().rss_mb,
      samples.back().rss_mb, samples.size());
  return 0;
}

}  // namespace

Command AddSoakCommand(CLI::App& app) {
  auto o = std::make_shared<SoakOptions>();
  CLI::App* cmd = app.add_subcommand(
      "soak", "The threaded runtime with sound through many frames; resident memory sampled");
  cmd->add_option("--scene", o->scene, "Library scene or scene file, played lap after lap");
  cmd->add_option("--frames", o->frames, "Frames in all (18000: an hour at 5 FPS)")
      ->check(CountUpTo(kMaxCount));
  cmd->add_option("--sample-every", o->sample_every, "Frames between RSS samples")
      ->check(CountUpTo(kMaxCount));
  cmd->add_option("--csv", o->csv, "The samples as CSV (frames,simulated_s,wall_s,rss_mb)");
  cmd->add_option("--seed", o->seed, "Seed of the sensor noise of the first lap")
      ->check(SeedValue());
  return {cmd, [o] { return Run(*o); }};
}

}  // namespace vwc::sim
