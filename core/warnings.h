// The warning modules (§3.3.2, §4.3.5): the interface of Listing 3.6 plus the device pose, the
// tactile (vibration) and the acoustic (radar) warning. The acoustic module decides what plays
// when and where; an AudioSink (sim/, OpenAL Soft) decides how.
#pragma once

#include <Eigen/Core>
#include <mutex>
#include <vector>

namespace vwc::core {

// What a warning module knows besides the centroids: the time and where the device looks.
struct DeviceState {
  double time_s = 0;
  // Heading of the optical axis in the translated OpenGL world frame: the angle beta of
  // atan2(z, x) of the axis projected on the ground, degrees in [0, 360) (the CPH's convention).
  double heading_deg = 270;  // looking along -z_G
  Eigen::Matrix4d T_gl_device = Eigen::Matrix4d::Identity();  // rotation only (translation removed)
};

// Heading (CPH angle, degrees) of a camera whose optical axis is `forward_gl` in the OpenGL world.
double HeadingDeg(const Eigen::Vector3d& forward_gl);

// Listing 3.6, with the device state the modules of §3.3.2 need.
class WarningModule {
 public:
  virtual ~WarningModule() = default;
  virtual void Warn(const std::vector<Eigen::Vector4f>& centroids, const DeviceState& device) = 0;
};

// --- tactile ------------------------------------------------------------------------------

struct TactileParams {
  double sector_half_width_deg = 10.0;  // bins facing the heading, +-10 deg (issue 3 default)
  double distance_m = 1.0;              // vibrate while the nearest obstacle is within 1 m (§3.3.2)
};

struct VibrationChange {
  double time_s = 0;
  bool on = false;
};

// §3.3.2 "Vibrator Warning": on/off only, from the bins in front of the device.
class TactileWarning : public WarningModule {
 public:
  explicit TactileWarning(TactileParams params = {}) : params_(params) {}
  void Warn(const std::vector<Eigen::Vector4f>& centroids, const DeviceState& device) override;

  bool IsOn() const;
  std::vector<VibrationChange> Changes() const;  // every state change so far, in time order

 private:
  TactileParams params_;
  mutable std::mutex mutex_;
  bool on_ = false;
  std::vector<VibrationChange> changes_;
};

// Whether an obstacle among the centroids is within the tactile sector and distance.
bool TactileTriggered(const std::vector<Eigen::Vector4f>& centroids, double heading_deg,
                      const TactileParams& params);

// --- acoustic -----------------------------------------------------------------------------

// One burst of the radar: a sound source at an obstacle's centroid (§3.3.2).
struct SoundEvent {
  Eigen::Vector3f position_gl = Eigen::Vector3f::Zero();  // translated OpenGL world, metres
  int bin = 0;                                            // CPH sector k
  double distance_m = 0;                                  // ground distance to the centroid
  double start_s = 0;                                     // when the burst starts
  double duration_s = 0;                                  // how long it plays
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
  double cycle_period_s = 0.2;  // a sweep per warning cycle, at the sensor's 5 FPS (§3.1)
};

// §3.3.2 "Acoustic Warning": one event per occupied bin, played one after another in angular
// order (left to right across the heading), round robin, every warning cycle.
class AcousticWarning : public WarningModule {
 public:
  AcousticWarning(AudioSink* sink, AcousticParams params = {}) : sink_(sink), params_(params) {}
  void Warn(const std::vector<Eigen::Vector4f>& centroids, const DeviceState& device) override;

 private:
  AudioSink* sink_;
  AcousticParams params_;
};

// The radar schedule of one cycle starting at `cycle_start_s` (pure function, for tests).
std::vector<SoundEvent> RadarSchedule(const std::vector<Eigen::Vector4f>& centroids,
                                      double heading_deg, double cycle_start_s,
                                      const AcousticParams& params);

}  // namespace vwc::core
