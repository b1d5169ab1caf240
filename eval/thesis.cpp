#include "eval/thesis.h"

#include <algorithm>
#include <cstdio>

namespace vwc::eval {

namespace {

struct SceneIous {
  std::optional<double> c, v, r, steps;
};

SceneIous IousOf(const SceneReport& s) {
  SceneIous out;
  // §5.1's claims are about the thesis's three methods, by name; other methods have none
  for (const MethodResult& m : s.methods) {
    const Metrics metrics = MetricsOf(m.counts);
    const std::string_view name = core::MethodName(m.method);
    if (name == "combined") {
      out.c = metrics.floor_iou;
      out.steps = metrics.steps_obstacle_fraction;
    }
    if (name == "vdisparity") out.v = metrics.floor_iou;
    if (name == "ransac") out.r = metrics.floor_iou;
  }
  return out;
}

std::string Num(const std::optional<double>& x) {
  if (!x) return "n/a";
  char s[32];
  std::snprintf(s, sizeof(s), "%.3f", *x);
  return s;
}

std::string IouText(const SceneIous& i) {
  return "IoU combined " + Num(i.c) + ", vdisparity " + Num(i.v) + ", ransac " + Num(i.r);
}

Verdict Decide(bool known, bool holds) {
  if (!known) return Verdict::kNotRun;
  return holds ? Verdict::kHolds : Verdict::kDoesNotHold;
}

// One claim of §5.1 on its scene's IoUs.
Claim Check(const std::string& scene, const SceneIous& i, const ClaimRules& rules) {
  Claim claim;
  claim.scene = scene;
  claim.combined_iou = i.c, claim.vdisparity_iou = i.v, claim.ransac_iou = i.r;
  const bool all = i.c && i.v && i.r;
  claim.measured = IouText(i);
  if (scene == "carpet_far" || scene == "office_clutter" || scene == "cluttered_floor") {
    claim.claim = "combined >= both halves";
    claim.verdict = Decide(all, all && *i.c >= *i.v && *i.c >= *i.r);
  } else if (scene == "large_table" || scene == "low_platform") {
    claim.claim = "RANSAC alone fails; combined >= v-disparity";
    claim.verdict = Decide(all, all && *i.r < rules.fail_iou && *i.c >= *i.v);
  } else if (scene == "rolled_device") {
    claim.claim = "v-disparity alone fails; combined >= RANSAC";
    claim.verdict = Decide(all, all && *i.v < rules.fail_iou && *i.c >= *i.r);
  } else if (scene == "thin_poles") {
    claim.claim = "all three similar";
    const bool similar =
        all && std::max({*i.c, *i.v, *i.r}) - std::min({*i.c, *i.v, *i.r}) <= rules.similar_iou;
    claim.verdict = Decide(all, similar);
  } else {
    claim.claim = "steps are obstacles";
    claim.steps_obstacle_fraction = i.steps;
    claim.measured =
        "step points labelled obstacle by combined: " + Num(i.steps) + "; " + claim.measured;
    claim.verdict = Decide(i.steps.has_value(), i.steps && *i.steps >= rules.steps_obstacle);
  }
  return claim;
}

}  // namespace

const char* VerdictText(Verdict v) {
  switch (v) {
    case Verdict::kHolds:
      return "holds";
    case Verdict::kDoesNotHold:
      return "does not hold";
    default:
      return "not run";
  }
}

std::vector<std::string> ThesisScenes() {
  return {"carpet_far",    "office_clutter", "cluttered_floor", "large_table", "low_platform",
          "rolled_device", "thin_poles",     "stairs_down",     "stairs_up"};
}

std::vector<Claim> ThesisClaims(const Report& report, const ClaimRules& rules) {
  std::vector<Claim> claims;
  for (const std::string& scene : ThesisScenes()) {
    SceneIous ious;
    for (const SceneReport& s : report.scenes)
      if (s.scene == scene) ious = IousOf(s);
    claims.push_back(Check(scene, ious, rules));
  }
  return claims;
}

nlohmann::ordered_json ToJson(const std::vector<Claim>& claims, const ClaimRules& rules) {
  using json = nlohmann::ordered_json;
  auto opt = [](const std::optional<double>& x) { return x ? json(*x) : json(); };
  json list = json::array();
  for (const Claim& c : claims)
    list.push_back({{"scene", c.scene},
                    {"claim", c.claim},
                    {"verdict", VerdictText(c.verdict)},
                    {"measured", c.measured},
                    {"floor_iou",
                     {{"combined", opt(c.combined_iou)},
                      {"vdisparity", opt(c.vdisparity_iou)},
                      {"ransac", opt(c.ransac_iou)}}},
                    {"steps_obstacle_fraction", opt(c.steps_obstacle_fraction)}});
  return {{"rules",
           {{"fail_iou", rules.fail_iou},
            {"similar_iou", rules.similar_iou},
            {"steps_obstacle", rules.steps_obstacle}}},
          {"claims", list}};
}

}  // namespace vwc::eval
