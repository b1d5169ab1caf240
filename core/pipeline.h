// One frame through the device pipeline: ground detection, then the Conservative Polar
// Histogram (§3.4: what the Ground Detection worker and the Warning worker do in turn).
#pragma once

#include "core/ground_detection.h"
#include "core/hazard.h"
#include "core/polar_histogram.h"
#include "core/warnings.h"

namespace vwc::core {

struct PipelineParams {
  GroundDetectionParams ground;
  PolarHistogramParams cph;
  HazardParams hazard;  // beyond the thesis: where the floor ahead ends (core/hazard.h)
};

struct FrameResult {
  GroundDetectionResult ground;
  PolarHistogram cph;
  DeviceState device;
  Hazard hazard;               // the floor's end ahead (core/hazard.h)
  FloorProfile floor_profile;  // the floor profile the hazard was read from
  double cph_ms = 0;
  double hazard_ms = 0;
};

// Where the device looks at time_s (heading from the optical axis, translation removed).
DeviceState DeviceStateOf(double time_s, const Eigen::Matrix3d& R_gl_camera);
// The same at the frame's timestamp.
DeviceState DeviceStateOf(const SensorFrame& frame, const Eigen::Matrix3d& R_gl_camera);

// Ground detection and the CPH of one frame: the same stage code for batch and runtime. A
// caller that runs a sequence keeps one `state` per (sequence, method) and passes it with each
// frame in order (core/method.h); null: the frame alone.
FrameResult RunPipeline(const SensorFrame& frame, const PipelineParams& params = {},
                        MethodState* state = nullptr);

}  // namespace vwc::core
