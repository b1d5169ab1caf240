// The thesis's calibration of Eq. 3.1 (§3.1): in an empty room, record the angle of the
// strongest Hough line of the v-disparity map against the device tilt, and fit
// angle = k * tilt + d by linear least squares.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/ground_detection.h"
#include "scenes/scene.h"

namespace vwc::eval {

struct CalibrationOptions {
  std::uint64_t seed = 1;
  // Noisy like the phone the thesis calibrated on (§3.1); off: the clean returns.
  bool noise = true;
  int frames = 0;  // the first N frames of the sweep; 0: all
  // The plausible floor-line angles (no Eq. 3.1 window: that is what is being fitted): normals
  // between 120 and 178 deg, which excludes the vertical lines walls draw (theta near 180).
  double theta_min_deg = 120.0;
  double theta_max_deg = 178.0;
  core::VDisparityParams vdisparity;
  core::LineSearchParams line;  // Canny thresholds and Hough resolution, votes

  bool IsValid(std::string* error) const;
};

struct CalibrationSample {
  int frame = 0;
  double tilt_deg = 0;
  double theta_deg = 0;  // the strongest Hough line's angle
  int votes = 0;
};

struct LinearFit {
  double k = 0;      // slope, deg per deg of tilt
  double d_deg = 0;  // offset
  double r2 = 0;     // coefficient of determination
  int samples = 0;
};
// Least squares fit of y = k x + d. Needs two distinct x; otherwise samples < 2 and k = d = 0.
LinearFit FitLine(const std::vector<double>& x, const std::vector<double>& y);

struct CalibrationResult {
  std::vector<CalibrationSample> samples;
  int frames_without_line = 0;  // frames whose v-disparity map held no plausible line
  LinearFit fit;

  std::string BriefReport() const;  // "k = 0.1502, d = 163.11 deg, R^2 = 0.998 (96 frames)"
  // {"k", "d", "r2", "thesis": {"k": 0.1478, "d": 163.223}} and the samples behind them.
  nlohmann::json ToJson(bool with_samples) const;
};

// The strongest Hough line of one frame's v-disparity map inside the plausible angles.
std::optional<core::HoughLine> StrongestFloorLine(const core::SensorFrame& frame,
                                                  const CalibrationOptions& options);

// Renders the scene (the empty-room tilt sweep) through its sensor and fits Eq. 3.1.
CalibrationResult Calibrate(const scenes::Scene& scene, const CalibrationOptions& options);

// Where the built-in phab2pro profile's values are written out: renderer/profiles/phab2pro.yaml.
std::filesystem::path Phab2ProProfileFile();

// The profile YAML text with hough_k and hough_d_deg set (replaced where present, else added
// after max_range_m or at the end), every other line kept.
std::string WithHoughCalibration(const std::string& yaml_text, double k, double d_deg);

}  // namespace vwc::eval
