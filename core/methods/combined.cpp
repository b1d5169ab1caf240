// `combined`, the thesis's method (§3.2, Fig. 3.1, PIPELINE.md steps 1-8): the v-disparity
// floor line's candidates refined by RANSAC.
#include "core/method_registry.h"

namespace vwc::core {

namespace {

GroundDetectionResult DetectCombined(const SensorFrame& frame, const GroundDetectionParams& params,
                                     MethodState& /*stateless*/) {
  // step 1: organize, every valid point an obstacle for now
  GroundDetectionResult r = BeginDetection(frame, params.method);
  // steps 2-5: v-disparity, the floor line, the mask's candidates; no line, no floor (Fig. 3.1)
  if (!FindLineCandidates(frame, params, r)) return r;
  // steps 6-7: RANSAC on the candidates, the whole cloud classified by the plane
  FitAndClassify(frame, params, r);
  return r;
}

}  // namespace

const GroundMethod& CombinedMethod() {
  static const GroundMethod method{
      .name = "combined",
      .description = "the thesis: v-disparity floor-line candidates refined by RANSAC (§3.2)",
      .parameter_groups = {"vdisparity", "line", "mask", "ransac", "classify"},
      .state = "",
      .vdisparity_image = true,
      .detect = DetectCombined,
  };
  return method;
}

}  // namespace vwc::core
