// `vdisparity` (§5.1 "v-disparity only"): the disparity mask of the floor line alone decides
// floor; no plane is fitted.
#include "core/method_registry.h"

namespace vwc::core {

namespace {

GroundDetectionResult DetectVDisparity(const SensorFrame& frame,
                                       const GroundDetectionParams& params,
                                       MethodState& /*stateless*/) {
  // step 1: organize, every valid point an obstacle for now
  GroundDetectionResult r = BeginDetection(frame, params.method);
  // steps 2-5: v-disparity, the floor line, the mask's candidates; no line, no floor (Fig. 3.1)
  if (!FindLineCandidates(frame, params, r)) return r;
  // the candidates are the floor: accepted, without a plane
  for (std::int32_t i : r.candidates) r.labels[i] = PointLabel::kFloor;
  r.plane.verdict = PlaneVerdict::kAccepted;
  r.plane.input_points = static_cast<int>(r.candidates.size());
  return r;
}

}  // namespace

const GroundMethod& VDisparityMethod() {
  static const GroundMethod method{
      .name = "vdisparity",
      .description = "the v-disparity mask alone decides floor, no plane is fitted (§5.1)",
      .parameter_groups = {"vdisparity", "line", "mask"},
      .state = "",
      .vdisparity_image = true,
      .detect = DetectVDisparity,
  };
  return method;
}

}  // namespace vwc::core
