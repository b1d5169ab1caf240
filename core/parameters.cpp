#include "core/parameters.h"

// The tables name only what each parameter sets (designated initializers); the rest keep their
// defaults, which -Wextra's missing-field-initializers would flag one by one.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

#include <charconv>
#include <cstdio>
#include <limits>
#include <sstream>

namespace vwc::core {

std::string_view ParamTypeName(ParamType type) {
  switch (type) {
    case ParamType::kBool:
      return "bool";
    case ParamType::kInt:
      return "int";
    case ParamType::kReal:
      return "real";
    case ParamType::kChoice:
      return "choice";
  }
  return "real";
}

namespace {

// A number as a message shows it: six significant digits (scenes/yaml_reader.cpp's format).
std::string MessageNumber(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

std::string Joined(const std::vector<std::string>& names, std::string_view last_sep) {
  std::string text;
  for (std::size_t i = 0; i < names.size(); ++i)
    text += (i == 0 ? "" : i + 1 == names.size() ? std::string(last_sep) : ", ") + names[i];
  return text;
}

}  // namespace

std::string ShortestNumber(double value) {
  char text[32];
  const auto [end, ec] = std::to_chars(text, text + sizeof text, value);
  return ec == std::errc() ? std::string(text, end) : MessageNumber(value);
}

std::string ValueProblem(const ParamInfo& info, double value) {
  // a number at all, then a whole one where the type needs it, then the range
  if (!std::isfinite(value)) return "expected a finite number, got " + MessageNumber(value);
  const bool whole = value == std::floor(value);
  if (info.type == ParamType::kBool && value != 0 && value != 1)
    return "expected 0 or 1 (false or true), got " + MessageNumber(value);
  if (info.type == ParamType::kChoice && (!whole || value < 0 || value >= info.choices.size()))
    return "expected " + Joined(info.choices, " or ") + " (0 to " +
           std::to_string(info.choices.size() - 1) + "), got " + MessageNumber(value);
  if (info.type == ParamType::kInt && !whole)
    return "expected a whole number, got " + MessageNumber(value);
  const bool low = info.min_exclusive ? value <= info.min : value < info.min;
  if (!low && value <= info.max) return "";
  const std::string got = ", got " + MessageNumber(value);
  if (info.min_exclusive)
    return "must be > " + MessageNumber(info.min) + " and <= " + MessageNumber(info.max) + got;
  return "must be between " + MessageNumber(info.min) + " and " + MessageNumber(info.max) + got;
}

std::string ParseValue(const ParamInfo& info, std::string_view text, double& value) {
  // a bool's and a choice's names, else a number
  if (info.type == ParamType::kBool && (text == "true" || text == "false")) {
    value = text == "true";
    return "";
  }
  for (std::size_t i = 0; i < info.choices.size(); ++i)
    if (text == info.choices[i]) {
      value = static_cast<double>(i);
      return "";
    }
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
    const std::string expected = info.type == ParamType::kChoice ? Joined(info.choices, " or ")
                                 : info.type == ParamType::kBool ? "true or false"
                                                                 : "a number";
    return "expected " + expected + ", got '" + std::string(text.substr(0, 40)) + "'";
  }
  return ValueProblem(info, value);
}

std::string FormatValue(const ParamInfo& info, double value) {
  if (info.type == ParamType::kBool) return value != 0 ? "true" : "false";
  if (info.type == ParamType::kInt) return std::to_string(std::llround(value));
  if (info.type == ParamType::kChoice) {
    const auto i = static_cast<std::size_t>(std::lround(value));
    return i < info.choices.size() ? info.choices[i] : ShortestNumber(value);
  }
  return ShortestNumber(value);
}

std::string FormatRange(const ParamInfo& info) {
  if (info.type == ParamType::kChoice) return "{" + Joined(info.choices, ", ") + "}";
  if (info.type == ParamType::kBool) return "{false, true}";
  return (info.min_exclusive ? "(" : "[") + ShortestNumber(info.min) + ", " +
         ShortestNumber(info.max) + "]";
}

namespace {

using PP = PipelineParams;
using Kind = ParamSearch::Kind;

ParamSearch Uniform(double lo, double hi, bool round = false) {
  return {Kind::kUniform, lo, hi, {}, round, "", ""};
}
ParamSearch Choice(std::vector<double> choices) { return {Kind::kChoice, 0, 0, choices}; }

// ground.vdisparity: PIPELINE.md step 2, the thesis's constants. The open parameters come in
// the order of tune's search (eval/tune.h) and of a params file.
void AddVDisparity(std::vector<Param<PP>>& t) {
  t.push_back(VWC_PARAM(PP, ground.vdisparity.focal_baseline_m, "vdisparity.focal_baseline_m",
                        {.unit = "m",
                         .min = 0.05,
                         .max = 1,
                         .source = "Eq. 4.4, §4.4.1",
                         .comment = "f*B: d = 1 at z = 0.2 m"}));
  t.push_back(VWC_PARAM(PP, ground.vdisparity.min_depth_m, "vdisparity.min_depth_m",
                        {.unit = "m",
                         .min = 0,
                         .max = 1,
                         .source = "§4.4.1 (saturation)",
                         .comment = "closer readings are skipped"}));
  t.push_back(VWC_PARAM(PP, ground.vdisparity.bins, "vdisparity.bins",
                        {.unit = "bins",
                         .min = 2,
                         .max = 256,
                         .source = "§4.4.1",
                         .comment = "disparity bins of the v-disparity image",
                         .window = false}));
}

// ground.line, its open parameters: the 8-bit image, Canny, Hough (PIPELINE.md step 3).
void AddLineOpen(std::vector<Param<PP>>& t) {
  t.push_back(VWC_PARAM(PP, ground.line.scaling, "line.scaling",
                        {.source = "PIPELINE.md step 3 (open); vwc tune: log finds sparse floors",
                         .comment = "counts to the 8-bit image Canny sees",
                         .file = true,
                         .search = Choice({0, 1}),
                         .choices = {"raw", "log"}}));
  ParamSearch canny_low = Uniform(5, 60, true);
  canny_low.keeps_ratio = "line.canny_high";
  t.push_back(VWC_PARAM(PP, ground.line.canny_low, "line.canny_low",
                        {.min = 0,
                         .max = 2040,
                         .source = "open (PIPELINE.md step 3); vwc tune trial 11, search seed 1",
                         .comment = "Canny low threshold on the Sobel L1 gradient (<= 8 x 255)",
                         .file = true,
                         .search = canny_low}));
  t.push_back(VWC_PARAM(PP, ground.line.canny_high, "line.canny_high",
                        {.min = 0,
                         .max = 2040,
                         .source = "open (PIPELINE.md step 3); vwc tune trial 11, search seed 1",
                         .comment = "Canny high threshold, 2-4 x the low one (Canny 1986)",
                         .file = true,
                         .search = {Kind::kFactorOf, 2, 4, {}, true, "line.canny_low", ""}}));
  t.push_back(VWC_PARAM(PP, ground.line.hough_votes_per_row, "line.hough_votes_per_row",
                        {.min = 0,
                         .max = 1,
                         .source = "open; vwc tune trial 11: 0.20917",
                         .comment = "minimum Hough votes as a fraction of the image rows",
                         .file = true,
                         .search = Uniform(0.05, 0.25)}));
  t.push_back(VWC_PARAM(PP, ground.line.hough_rho_px, "line.hough_rho_px",
                        {.unit = "px",
                         .min = 0.1,
                         .max = 16,
                         .source = "open (OpenCV's 1 px)",
                         .comment = "Hough accumulator resolution in rho",
                         .file = true,
                         .search = Choice({0.5, 1.0, 2.0})}));
  t.push_back(VWC_PARAM(PP, ground.line.hough_theta_deg, "line.hough_theta_deg",
                        {.unit = "deg",
                         .min = 0.05,
                         .max = 5,
                         .source = "open",
                         .comment = "Hough accumulator resolution in theta",
                         .file = true,
                         .search = Choice({0.1, 0.25, 0.5})}));
  t.push_back(VWC_PARAM(PP, ground.line.border_tolerance_bins, "line.border_tolerance_bins",
                        {.unit = "bins",
                         .min = 0,
                         .max = 64,
                         .source = "open (noise, rounding)",
                         .comment = "slack on the border crossings of the thesis window",
                         .file = true,
                         .search = Uniform(2, 12, true)}));
}

// ground.line, the thesis's window (§3.1).
void AddLineWindow(std::vector<Param<PP>>& t) {
  t.push_back(VWC_PARAM(PP, ground.line.mode, "line.mode",
                        {.source = "§3.1 (thesis); geometric: ours",
                         .comment = "the line window: Eq. 3.1 or from intrinsics and heights",
                         .window = false,
                         .choices = {"thesis", "geometric"}}));
  t.push_back(VWC_PARAM(PP, ground.line.k, "line.k",
                        {.unit = "deg/deg",
                         .min = -1,
                         .max = 1,
                         .source = "Eq. 3.1, §3.1 (Phab 2 Pro); per camera: sensor.hough_k",
                         .comment = "Eq. 3.1 slope"}));
  t.push_back(VWC_PARAM(PP, ground.line.d_deg, "line.d_deg",
                        {.unit = "deg",
                         .min = 0,
                         .max = 180,
                         .source = "Eq. 3.1, §3.1; per camera: sensor.hough_d_deg",
                         .comment = "Eq. 3.1 offset"}));
  t.push_back(VWC_PARAM(PP, ground.line.window_deg, "line.window_deg",
                        {.unit = "deg",
                         .min = 0,
                         .max = 10,
                         .source = "§3.1",
                         .comment = "accepted deviation from Eq. 3.1"}));
  t.push_back(VWC_PARAM(PP, ground.line.min_height_m, "line.min_height_m",
                        {.unit = "m",
                         .min = 0.3,
                         .max = 2.5,
                         .source = "§3.1",
                         .comment = "floor at least this far below the device"}));
  t.push_back(VWC_PARAM(PP, ground.line.max_height_m, "line.max_height_m",
                        {.unit = "m",
                         .min = 0.3,
                         .max = 2.5,
                         .source = "§3.1",
                         .comment = "floor at most this far below the device"}));
  t.push_back(VWC_PARAM(PP, ground.line.geometric_margin_deg, "line.geometric_margin_deg",
                        {.unit = "deg",
                         .min = 0,
                         .max = 5,
                         .source = "ours (geometric window)",
                         .comment = "slack on the geometric window"}));
}

// ground.mask and ground.ransac's open parameters: PIPELINE.md steps 5-6.
void AddMaskRansac(std::vector<Param<PP>>& t) {
  t.push_back(VWC_PARAM(PP, ground.mask.half_width_bins, "mask.half_width_bins",
                        {.unit = "bins",
                         .min = 0,
                         .max = 64,
                         .source = "Listing 4.3",
                         .comment = "a candidate lies within +- this of the line",
                         .file = true,
                         .search = Choice({1, 2, 3, 4})}));
  t.push_back(VWC_PARAM(PP, ground.mask.all_accepted_lines, "mask.all_accepted_lines",
                        {.source = "PIPELINE.md step 5 (\"accepted line(s)\")",
                         .comment = "mask every accepted line (false: the strongest)",
                         .file = true,
                         .search = Choice({1, 0})}));
  t.push_back(VWC_PARAM(PP, ground.ransac.distance_threshold_m, "ransac.distance_threshold_m",
                        {.unit = "m",
                         .min = 0.001,
                         .max = 0.5,
                         .source = "open (PCL SACSegmentation, §4.3.3)",
                         .comment = "RANSAC inlier distance",
                         .file = true,
                         .search = Uniform(0.01, 0.06)}));
  t.push_back(VWC_PARAM(PP, ground.ransac.max_iterations, "ransac.max_iterations",
                        {.min = 1,
                         .max = 100000,
                         .source = "open (PCL's default: 50)",
                         .comment = "RANSAC iterations",
                         .file = true,
                         .search = Choice({100, 200, 400})}));
  t.push_back(VWC_PARAM(PP, ground.ransac.max_points, "ransac.max_points",
                        {.min = 3,
                         .max = 10000000,
                         .source = "ours: caps RANSAC's cost",
                         .comment = "deterministic stride sample of the input",
                         .file = true,
                         .search = Choice({1500, 3000, 6000})}));
  t.push_back(VWC_PARAM(PP, ground.ransac.y_filter_m, "ransac.y_filter_m",
                        {.unit = "m",
                         .min = -3,
                         .max = 0,
                         .source = "§4.3.3 (value open)",
                         .comment = "candidates above this (device frame, y up) dropped",
                         .file = true,
                         .search = Uniform(-0.8, -0.3)}));
}

// ground.ransac, the thesis's plane checks (§3.1, §3.2.2), and ground.classify.
void AddPlaneChecks(std::vector<Param<PP>>& t) {
  t.push_back(VWC_PARAM(PP, ground.ransac.min_inlier_fraction, "ransac.min_inlier_fraction",
                        {.min = 0,
                         .max = 1,
                         .source = "§3.2.2 (30 %)",
                         .comment = "the plane's share of its input"}));
  t.push_back(VWC_PARAM(PP, ground.ransac.min_height_m, "ransac.min_height_m",
                        {.unit = "m",
                         .min = 0.3,
                         .max = 2.5,
                         .source = "§3.1",
                         .comment = "plane at least this far below the device"}));
  t.push_back(VWC_PARAM(PP, ground.ransac.max_height_m, "ransac.max_height_m",
                        {.unit = "m",
                         .min = 0.3,
                         .max = 2.5,
                         .source = "§3.1",
                         .comment = "plane at most this far below the device"}));
  t.push_back(VWC_PARAM(PP, ground.ransac.height_tolerance_m, "ransac.height_tolerance_m",
                        {.unit = "m",
                         .min = 0,
                         .max = 0.05,
                         .source = "ours (float rounding)",
                         .comment = "rounding at the 0.8 and 1.3 m bounds"}));
  t.push_back(VWC_PARAM(PP, ground.classify.floor_band_m, "classify.floor_band_m",
                        {.unit = "m",
                         .min = 0.005,
                         .max = 0.3,
                         .source = "§3.2.2 (7 cm)",
                         .comment = "points this close to the plane are floor"}));
}

// ground.adaptive: our method (core/adaptive_ground.h), every value ours.
void AddAdaptive(std::vector<Param<PP>>& t) {
  const std::string ours = "ours (core/adaptive_ground.h)";
  auto info = [&](std::string unit, double lo, double hi, std::string comment) {
    return ParamInfo{
        .unit = unit, .min = lo, .max = hi, .source = ours, .comment = comment, .file = true};
  };
  t.push_back(VWC_PARAM(PP, ground.adaptive.min_height_m, "adaptive.min_height_m",
                        info("m", 0.1, 2.5, "lowest floor below the device")));
  t.push_back(VWC_PARAM(PP, ground.adaptive.max_height_m, "adaptive.max_height_m",
                        info("m", 0.3, 3, "highest floor below the device")));
  t.push_back(VWC_PARAM(PP, ground.adaptive.bin_m, "adaptive.bin_m",
                        info("m", 0.005, 0.1, "height histogram bin")));
  t.push_back(VWC_PARAM(PP, ground.adaptive.max_points, "adaptive.max_points",
                        info("", 100, 40000, "stride sample of the histogram and fits")));
  t.push_back(VWC_PARAM(PP, ground.adaptive.large_fraction, "adaptive.large_fraction",
                        info("", 0, 0.5, "a large level plane's share of the sample")));
  t.push_back(VWC_PARAM(PP, ground.adaptive.peak_window_m, "adaptive.peak_window_m",
                        info("m", 0.005, 0.2, "a level plane's support: +- this")));
  t.push_back(VWC_PARAM(PP, ground.adaptive.fit_band_m, "adaptive.fit_band_m",
                        info("m", 0.01, 0.5, "band of the gravity-constrained fit")));
  t.push_back(VWC_PARAM(PP, ground.adaptive.max_normal_deg, "adaptive.max_normal_deg",
                        info("deg", 0, 45, "an accepted normal's angle to gravity")));
  t.push_back(VWC_PARAM(PP, ground.adaptive.max_fit_tilt_deg, "adaptive.max_fit_tilt_deg",
                        info("deg", 0, 45, "a geometry-only plane's tilt, a tracked turn")));
  t.push_back(VWC_PARAM(PP, ground.adaptive.height_gate_m, "adaptive.height_gate_m",
                        info("m", 0, 0.5, "a line-search plane's gate on the height")));
  t.push_back(VWC_PARAM(PP, ground.adaptive.window_height_ratio, "adaptive.window_height_ratio",
                        info("", 1, 2, "line window heights h / r .. h * r")));
  t.push_back(VWC_PARAM(PP, ground.adaptive.track_gate_m, "adaptive.track_gate_m",
                        info("m", 0, 0.5, "the tracked plane's gate")));
  t.push_back(VWC_PARAM(PP, ground.adaptive.min_track_fraction, "adaptive.min_track_fraction",
                        info("", 0, 0.5, "support the tracked plane needs")));
  t.push_back(VWC_PARAM(PP, ground.adaptive.min_spread_m, "adaptive.min_spread_m",
                        info("m", 0, 1, "a level plane's spread without a fit")));
  t.push_back(VWC_PARAM(PP, ground.adaptive.min_tracked_spread_m, "adaptive.min_tracked_spread_m",
                        info("m", 0, 1, "the tracked floor's spread")));
  t.push_back(VWC_PARAM(PP, ground.adaptive.max_candidates, "adaptive.max_candidates",
                        info("", 1, 10, "level planes tried per frame")));
  t.push_back(VWC_PARAM(PP, ground.adaptive.min_fit_points, "adaptive.min_fit_points",
                        info("", 3, 1000, "points near the height for a fit")));
  t.push_back(VWC_PARAM(PP, ground.adaptive.max_coast_frames, "adaptive.max_coast_frames",
                        info("frames", 0, 50, "frames a tracked plane coasts unseen")));
}

// cph: the Conservative Polar Histogram (§3.3.1, §4.4.2).
void AddCph(std::vector<Param<PP>>& t) {
  t.push_back(VWC_PARAM(PP, cph.min_count, "cph.min_count",
                        {.min = 1,
                         .max = 10000,
                         .source = "§3.3.1 (no number given)",
                         .comment = "cells below this count are cleared (outliers)",
                         .file = true,
                         .search = Choice({1, 2, 3, 4, 5, 6})}));
  t.push_back(VWC_PARAM(PP, cph.angle_bins, "cph.angle_bins",
                        {.unit = "bins",
                         .min = 4,
                         .max = 360,
                         .source = "§3.3.1 (5 deg sectors)",
                         .comment = "sectors around the device; a multiple of 4",
                         .window = false}));
  t.push_back(VWC_PARAM(PP, cph.disparity_bins, "cph.disparity_bins",
                        {.unit = "bins",
                         .min = 2,
                         .max = 256,
                         .source = "§4.4.2",
                         .comment = "pseudo-disparity bins per sector",
                         .window = false}));
  t.push_back(VWC_PARAM(PP, cph.focal_baseline_m, "cph.focal_baseline_m",
                        {.unit = "m",
                         .min = 0.05,
                         .max = 1,
                         .source = "Eq. 3.3, Eq. 4.4",
                         .comment = "f*B of the pseudo-disparity"}));
  t.push_back(VWC_PARAM(PP, cph.obstacle_height, "cph.obstacle_height",
                        {.unit = "m",
                         .min = 0,
                         .max = 3,
                         .source = "Eq. 3.6",
                         .comment = "every centroid's Y",
                         .window = false}));
}

// hazard: the floor's end ahead (core/hazard.h), beyond the thesis (§5.1, §6.2): the floor
// profile, drops and gaps.
void AddHazard(std::vector<Param<PP>>& t) {
  const std::string ours = "ours (core/hazard.h)";
  auto info = [&](std::string unit, double lo, double hi, std::string comment,
                  bool exclusive = false, std::string source = "") {
    return ParamInfo{.unit = unit,
                     .min = lo,
                     .max = hi,
                     .min_exclusive = exclusive,
                     .source = source.empty() ? ours : source,
                     .comment = comment,
                     .file = true};
  };
  t.push_back(
      VWC_PARAM(PP, hazard.range_m, "hazard.range_m",
                info("m", 0, 10, "how far ahead the floor is followed", true, "issue 14 (3 m)")));
  t.push_back(VWC_PARAM(PP, hazard.sector_half_width_deg, "hazard.sector_half_width_deg",
                        info("deg", 0, 90, "the sector followed: the heading +- this", true,
                             "§3.3.2 (the tactile sector)")));
  t.push_back(VWC_PARAM(PP, hazard.bin_m, "hazard.bin_m",
                        info("m", 0, 1, "ground-distance bins of the floor profile", true)));
  t.push_back(VWC_PARAM(PP, hazard.max_slant_range_m, "hazard.max_slant_range_m",
                        info("m", 0, 100, "no floor expected beyond the sensor's range", true,
                             "the Phab 2 Pro profile's max_range_m")));
  t.push_back(VWC_PARAM(
      PP, hazard.floor_band_m, "hazard.floor_band_m",
      info("m", 0, 0.5, "a return this close to the plane is floor", true, "§3.2.2 (7 cm)")));
  t.push_back(VWC_PARAM(PP, hazard.ray_stride_px, "hazard.ray_stride_px",
                        info("px", 1, 64, "the expected grid: every n-th pixel")));
  t.push_back(VWC_PARAM(PP, hazard.min_expected_px, "hazard.min_expected_px",
                        info("px", 0, 1e6, "a bin is judged from this many expected pixels")));
  t.push_back(VWC_PARAM(PP, hazard.min_unhidden_fraction, "hazard.min_unhidden_fraction",
                        info("", 0, 1, "... of which this share is not hidden")));
  t.push_back(VWC_PARAM(PP, hazard.floor_fraction, "hazard.floor_fraction",
                        info("", 0, 1, "a bin is floor from this share of floor pixels")));
  t.push_back(VWC_PARAM(PP, hazard.gap_return_ratio, "hazard.gap_return_ratio",
                        info("", 0, 1, "a gap: returns under this share of the predicted")));
  t.push_back(VWC_PARAM(PP, hazard.min_predicted_returns, "hazard.min_predicted_returns",
                        info("px", 0, 1e6, "... where at least this many were predicted")));
  t.push_back(VWC_PARAM(PP, hazard.resume_min_px, "hazard.resume_min_px",
                        info("px", 0, 1e6, "... and fewer floor returns farther out")));
}

// hazard, the stairs up: level surfaces above the plane.
void AddHazardSteps(std::vector<Param<PP>>& t) {
  const std::string ours = "ours (core/hazard.h)";
  auto info = [&](std::string unit, double lo, double hi, std::string comment,
                  bool exclusive = false) {
    return ParamInfo{.unit = unit,
                     .min = lo,
                     .max = hi,
                     .min_exclusive = exclusive,
                     .source = ours,
                     .comment = comment,
                     .file = true};
  };
  t.push_back(VWC_PARAM(PP, hazard.min_step_m, "hazard.min_step_m",
                        info("m", 0, 1, "a level surface at least this above the plane")));
  t.push_back(VWC_PARAM(PP, hazard.max_step_m, "hazard.max_step_m",
                        info("m", 0, 1, "steps of at most this between levels", true)));
  t.push_back(VWC_PARAM(PP, hazard.rise_tolerance_m, "hazard.rise_tolerance_m",
                        info("m", 0, 0.5, "the steps of a flight rise alike to within this")));
  t.push_back(VWC_PARAM(PP, hazard.min_going_m, "hazard.min_going_m",
                        info("m", 0, 2, "a tread begins at least this beyond the last")));
  t.push_back(VWC_PARAM(PP, hazard.max_going_m, "hazard.max_going_m",
                        info("m", 0, 2, "... and at most this", true)));
  t.push_back(VWC_PARAM(PP, hazard.level_bin_m, "hazard.level_bin_m",
                        info("m", 0, 0.5, "height bins of the level search", true)));
  t.push_back(VWC_PARAM(PP, hazard.riser_bin_m, "hazard.riser_bin_m",
                        info("m", 0, 1, "ground-distance columns of the riser search", true)));
  t.push_back(VWC_PARAM(PP, hazard.min_level_depth_m, "hazard.min_level_depth_m",
                        info("m", 0, 3, "a level surface runs at least this far")));
  t.push_back(VWC_PARAM(PP, hazard.min_level_points, "hazard.min_level_points",
                        info("", 1, 100000, "... and holds this many returns")));
  t.push_back(VWC_PARAM(PP, hazard.min_confidence, "hazard.min_confidence",
                        info("", 0, 1, "a hazard is reported from this confidence on")));
  t.push_back(VWC_PARAM(PP, hazard.max_plane_points, "hazard.max_plane_points",
                        info("", 3, 1000000,
                             "floor points of a plane fitted for a method "
                             "without one")));
}

}  // namespace

const std::vector<Param<PipelineParams>>& PipelineParamTable() {
  static const std::vector<Param<PP>> table = [] {
    std::vector<Param<PP>> t;
    AddVDisparity(t);
    AddLineOpen(t);
    AddLineWindow(t);
    AddMaskRansac(t);
    AddPlaneChecks(t);
    AddAdaptive(t);
    AddCph(t);
    AddHazard(t);
    AddHazardSteps(t);
    return t;
  }();
  return table;
}

const std::vector<JointSearch>& PipelineJointSearches() {
  // both Canny thresholds at once, their ratio kept (tune's fifteenth dimension)
  static const std::vector<JointSearch> joint = {
      {{{"line.canny_low", 5, 60}, {"line.canny_high", 10, 240}}, 0.5, 2.5, true}};
  return joint;
}

const std::vector<Param<TactileParams>>& TactileParamTable() {
  using TP = TactileParams;
  auto info = [](std::string unit, double lo, double hi, std::string source, std::string comment,
                 bool exclusive) {
    return ParamInfo{.unit = unit,
                     .min = lo,
                     .max = hi,
                     .min_exclusive = exclusive,
                     .source = source,
                     .comment = comment,
                     .window = false};
  };
  static const std::vector<Param<TP>> table = {
      VWC_PARAM(TP, sector_half_width_deg, "tactile.sector_half_width_deg",
                info("deg", 0, 180, "issue 3", "bins facing the heading, +- this", false)),
      VWC_PARAM(TP, distance_m, "tactile.distance_m",
                info("m", 0, 10, "§3.3.2 (1 m)", "vibrate while an obstacle is this near", true)),
      VWC_PARAM(TP, hazard_pulse_s, "tactile.hazard_pulse_s",
                info("s", 0, 1, "ours", "each pulse of a hazard's double pulse", true)),
      VWC_PARAM(TP, hazard_gap_s, "tactile.hazard_gap_s",
                info("s", 0, 1, "ours", "the pause between the two pulses", false)),
      VWC_PARAM(TP, hazard_repeat_s, "tactile.hazard_repeat_s",
                info("s", 0, 10, "ours", "the pattern again after this", true)),
  };
  return table;
}

const std::vector<Param<AcousticParams>>& AcousticParamTable() {
  using AP = AcousticParams;
  auto info = [](std::string unit, double hi, std::string source, std::string comment) {
    return ParamInfo{.unit = unit,
                     .min = 0,
                     .max = hi,
                     .min_exclusive = true,
                     .source = source,
                     .comment = comment,
                     .window = false};
  };
  static const std::vector<Param<AP>> table = {
      VWC_PARAM(AP, burst_s, "acoustic.burst_s",
                info("s", 1, "§3.3.2 (short, broadband)", "a burst per obstacle")),
      VWC_PARAM(AP, slot_s, "acoustic.slot_s",
                info("s", 1, "§3.3.2", "spacing of the bursts in the sweep")),
      VWC_PARAM(AP, cycle_period_s, "acoustic.cycle_period_s",
                info("s", 10, "§3.1 (5 FPS)", "one warning cycle")),
      VWC_PARAM(AP, hazard_tone_s, "acoustic.hazard_tone_s",
                info("s", 2, "ours", "the hazard tone")),
      VWC_PARAM(AP, hazard_repeat_s, "acoustic.hazard_repeat_s",
                info("s", 10, "ours", "the hazard tone again after this")),
  };
  return table;
}

}  // namespace vwc::core
