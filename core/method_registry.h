// The method registry: every ground method registered once, with its name, a one-line
// description, the parameter groups it reads, what it keeps between frames, and its Detect.
// Commands, reports, the window and the tuner list and dispatch through it (DetectGround,
// core/ground_detection.h). Adding a method: docs/add-a-method.md.
#pragma once

#include <string_view>
#include <vector>

#include "core/ground_detection.h"
#include "core/method.h"

namespace vwc::core {

// One frame of a method: the labels and the plane (and the stage pictures it makes) of
// `frame`, with `params.method` its own handle; `state` is this sequence's (MethodState). The
// dispatch (DetectGround) adds the obstacle cloud and the total time.
using DetectFunction = GroundDetectionResult (*)(const SensorFrame& frame,
                                                 const GroundDetectionParams& params,
                                                 MethodState& state);

struct GroundMethod {
  std::string_view name;                           // as reports, params files and --method spell it
  std::string_view description;                    // one line, for `vwc methods`
  std::vector<std::string_view> parameter_groups;  // the GroundDetectionParams groups it reads
  std::string_view state;                          // what it keeps between frames; empty: stateless
  bool vdisparity_image = true;  // it computes the v-disparity map (the pictures of run, eval)
  DetectFunction detect = nullptr;
};

// The registered methods, in the order of every report and listing.
const std::vector<const GroundMethod*>& RegisteredMethods();
// A method's entry.
const GroundMethod& MethodInfo(Method m);

}  // namespace vwc::core
