// `adaptive`: a floor detector of our own, beyond the thesis (issue 11; §6.2 lists much of it as
// future work). It keeps the thesis's stages (organize, v-disparity, Canny + Hough, the disparity
// mask, PCL RANSAC, the 7 cm classification) and changes what they are told:
//   1. the holding height is estimated (the lowest large gravity-level plane) or tracked, and
//      not gated to 0.8-1.3 m (§3.1): any height from 0.3 to 2.5 m;
//   2. the organized image is turned by the roll that gravity gives before the v-disparity, so
//      that a rolled device's floor line is straight again (§5.1 "device rolled");
//   3. the line search's window follows the estimated height (the geometric window, §3.1's
//      border crossings for that height), its RANSAC plane must agree with gravity and height;
//   4. when the line search fails, a gravity-constrained plane fit on the points near the
//      estimated height;
//   5. a FloorTracker carries the plane from frame to frame with the device pose: the prior of
//      the next frame, the plane of a hard frame, dropped when the floor really changes.
// Only what the device has is used: the cloud, gravity and the pose.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "core/sensor_frame.h"

namespace vwc::core {

struct GroundDetectionParams;
struct GroundDetectionResult;

struct AdaptiveParams {
  double min_height_m = 0.25;    // lowest floor considered below the device: the 0.3 m
                                 //   holding height less a margin for noise and pose error
  double max_height_m = 2.6;     // highest: the 2.5 m plus the same margin
  double bin_m = 0.02;           // height histogram bin: about the 7 cm band / 3 (§3.2.2), wider
                                 //   than the ToF noise at 4 m (renderer/profiles, sigma ~1 cm)
  int max_points = 3000;         // stride sample for the height histogram and the fits, as the
                                 //   thesis methods' RansacParams::max_points
  double large_fraction = 0.03;  // a "large" level plane holds >= 3 % of the sample: office1's
                                 //   floor band is 5.5 % of its points (recordings.json); the
                                 //   background of a wall spread over 2 m is < 1 % per 4 cm
  double peak_window_m = 0.04;   // a level plane's support: points within +-4 cm of its height
                                 //   (the 3 cm RANSAC threshold plus one bin of rounding)
  double fit_band_m = 0.12;      // points within 12 cm of the estimated height go to the gravity-
                             //   constrained fit: a 1.5 deg gravity error at 4 m (Tango's order)
  double max_normal_deg = 10;   // an accepted plane's normal within 10 deg of gravity (a 1:6 ramp
                                //   is still floor; a wall or a stair riser is not)
  double max_fit_tilt_deg = 3;  // a plane that only geometry confirms (no v-disparity line), and a
                                //   tracked floor's turn from its last normal: twice Tango's
                                //   ~1.5 deg gravity error; a plane through a floor strip and a
                                //   stair's tread or riser tilts more (stairs_up)
  double height_gate_m = 0.08;  // a line-search plane within 8 cm of the estimated height: one
                                //   stair riser (15-18 cm) is twice that
  double window_height_ratio = 1.15;  // line search window: heights h/1.15 .. h*1.15 (the
                                      //   thesis's 0.8-1.3 m is 1.05 m * / 1.24)
  double track_gate_m = 0.06;  // the tracked plane holds while a level plane within 6 cm of it
                               //   has support (under half a stair riser, over the noise)
  double min_track_fraction = 0.01;  // support the tracked plane needs to be "seen" (1 %: the
                                     //   floor of a hard frame; under large_fraction on purpose)
  double min_spread_m = 0.1;  // a level plane without a RANSAC fit must spread >= 0.1 m (std)
                              //   both ways on the ground: a 0.35 m deep patch; a wall base or a
                              //   28 cm stair tread (§5.1 stairs) is narrower
  double min_tracked_spread_m = 0.03;  // the tracked floor's: a 10 cm strip before a step
                                       //   (stairs_up), over a wall base's ToF noise (~1 cm)
  int max_candidates = 3;           // level planes tried per frame, lowest first (floor, a landing,
                                    //   a desk): bounds the cost of a cluttered frame
  std::size_t min_fit_points = 30;  // fewer points near the tracked height: the frame tells
                                    //   nothing about the floor (hard), the tracked plane stands
  int max_coast_frames = 5;         // a tracked plane unseen for 5 frames (1 s at 5 FPS, §3.1) is
                                    //   dropped: no stale plane
};

// The floor plane carried from frame to frame (one per scene run and method). The plane is kept
// in the OpenGL world frame without translation (core/frames.h), so that the device pose moves
// it into each new frame; without a pose it is kept in the device's gravity frame.
class FloorTracker {
 public:
  // The tracked plane in this frame's gravity frame (n.q + d = 0, y up, device at the origin).
  std::optional<Eigen::Vector4f> Predict(const SensorFrame& frame) const;
  // This frame's floor, seen (found in the cloud) or coasted (the prior, kept), or none; a plane
  // coasted for more than max_coast_frames in a row is dropped.
  void Update(const SensorFrame& frame, const std::optional<Eigen::Vector4f>& plane, bool seen,
              int max_coast_frames);
  void Reset() { has_plane_ = false, coasted_ = 0; }
  bool HasPlane() const { return has_plane_; }
  int CoastedFrames() const { return coasted_; }

 private:
  bool has_plane_ = false;
  Eigen::Vector4d plane_gl_ = Eigen::Vector4d::Zero();  // n.p + d = 0, p in G (pose translated)
  int coasted_ = 0;                                     // frames kept without support
};

// Ground detection by the adaptive method (registered as `adaptive`, core/method_registry.h):
// the labels and the plane; `tracker` is read and updated. DetectGround adds the obstacle cloud.
GroundDetectionResult DetectGroundAdaptive(const SensorFrame& frame,
                                           const GroundDetectionParams& params,
                                           FloorTracker& tracker);

}  // namespace vwc::core
