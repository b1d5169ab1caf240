// The thesis's results beside ours (issue 4 §5): §5.1's claims about the three methods, each
// checked against the measured pooled floor IoU and marked holds or does not hold.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eval/report.h"

namespace vwc::eval {

// What "fails", "similar" and "steps are obstacles" mean in numbers (the thesis gives none).
struct ClaimRules {
  double fail_iou = 0.5;        // a method "fails" on a scene below this pooled floor IoU
  double similar_iou = 0.05;    // "all similar": the three IoUs within this of each other
  double steps_obstacle = 0.9;  // "steps are obstacles": this fraction of step points, at least,
                                // labelled obstacle by the thesis method
};

enum class Verdict { kHolds, kDoesNotHold, kNotRun };
const char* VerdictText(Verdict v);

struct Claim {
  std::string scene;
  std::string claim;     // as §5.1 states it
  std::string measured;  // the numbers it was decided on
  Verdict verdict = Verdict::kNotRun;
  std::optional<double> combined_iou, vdisparity_iou, ransac_iou;
  std::optional<double> steps_obstacle_fraction;  // of the combined method, stairs scenes only
};

// §5.1 scene by scene (carpet_far, office_clutter, large_table, rolled_device, thin_poles,
// stairs_down, stairs_up); a claim whose scene or methods the report lacks is not run.
std::vector<Claim> ThesisClaims(const Report& report, const ClaimRules& rules = {});

// The scenes §5.1 speaks about, in its order (`vwc eval --thesis` runs these).
std::vector<std::string> ThesisScenes();

nlohmann::ordered_json ToJson(const std::vector<Claim>& claims, const ClaimRules& rules);

}  // namespace vwc::eval
