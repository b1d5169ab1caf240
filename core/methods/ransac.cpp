// `ransac` (§5.1 "RANSAC only"): RANSAC with the thesis's plane checks on the whole cloud, no
// v-disparity.
#include "core/method_registry.h"

namespace vwc::core {

namespace {

GroundDetectionResult DetectRansac(const SensorFrame& frame, const GroundDetectionParams& params,
                                   MethodState& /*stateless*/) {
  // step 1: organize, every valid point an obstacle for now
  GroundDetectionResult r = BeginDetection(frame, params.method);
  // every valid point is a candidate (no v-disparity, no mask)
  r.candidates = AllValid(r.labels);
  // steps 6-7: RANSAC on the candidates, the whole cloud classified by the plane
  FitAndClassify(frame, params, r);
  return r;
}

}  // namespace

const GroundMethod& RansacMethod() {
  static const GroundMethod method{
      .name = "ransac",
      .description = "RANSAC with the same plane checks on the whole cloud (§5.1)",
      .parameter_groups = {"ransac", "classify"},
      .state = "",
      .vdisparity_image = false,
      .detect = DetectRansac,
  };
  return method;
}

}  // namespace vwc::core
