// The stage timings of the thesis's Tables 5.1 and 5.2: per frame samples of the pipeline's
// stages, their medians, and the peer measurement (plain PCL RANSAC on the full cloud). `vwc
// bench` and the evaluation report measure with the same code.
#pragma once

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/pipeline.h"
#include "core/sensor_frame.h"

namespace vwc::eval {

// The rows of Tables 5.1 and 5.2, one sample per frame run, milliseconds.
struct StageSamples {
  std::vector<double> vdisparity, hough, filter, vdisparity_complete, ransac,
      ransac_transformations, cph, complete, peer;
  std::vector<double> hazard;      // beyond the thesis: core::DetectHazard (not in "complete")
  std::vector<double> cph_points;  // obstacle points the CPH bins (Table 5.2's "points")
  std::vector<double> points;      // valid points of the frame (Table 5.1's "points")

  // Records one frame's stage times, in the rows as Table 5.1 defines them. A stage that did not
  // run gives no sample (no floor line: no mask, no RANSAC; RANSAC alone: no v-disparity).
  void Add(const core::FrameResult& result);
  void Append(const StageSamples& other);
};

// Medians of StageSamples, milliseconds (points: median counts).
struct StageMedians {
  double vdisparity_ms = 0, hough_ms = 0, filter_ms = 0, vdisparity_complete_ms = 0;
  double ransac_ms = 0, ransac_transformations_ms = 0, cph_ms = 0, complete_ms = 0, peer_ms = 0;
  double hazard_ms = 0;  // beyond the thesis: where the floor ahead ends (core/hazard.h)
  double points = 0, cph_points = 0;
  int frames = 0;  // frames timed (samples of "complete")
};
StageMedians Medians(const StageSamples& samples);

// The median of a sample (0 for an empty one; the mean of the middle two for an even count).
double Median(std::vector<double> values);

// The peer: PCL's RANSAC plane segmentation of the whole cloud, no v-disparity, no checks (ms);
// core::SegmentPlanePcl, with the pipeline's vectorised inlier count (core/plane_model.h).
double PclRansacFullCloudMs(const core::SensorFrame& frame, const core::RansacParams& params);

// The speed regression (issue 24): every method's complete time (Table 5.1's row) as a ratio to
// a reference method's, measured side by side in one run, so that a slower or busier machine
// moves both alike. A ratio more than kSpeedRegressionFactor times its committed one is a
// "speed regression" note (timings are noisy: never an exit status).
struct SpeedOptions {
  std::string scene = "office_clutter";  // the scene of Table 5.1
  int frames = 20;
  int repeat = 3;                    // runs of every frame per method, interleaved
  std::string reference = "ransac";  // the plain RANSAC method: the cheapest complete one
};
constexpr double kSpeedRegressionFactor = 1.5;

struct SpeedRatios {
  SpeedOptions options;
  std::map<std::string, double> complete_ms;  // per method, the median over frames and runs
  std::map<std::string, double> ratio;        // complete_ms / the reference's
};

// Times every registered method on the frames: `repeat` rounds, each running every method over
// every frame in order with a fresh MethodState, the methods' order turned by one each round.
SpeedRatios MeasureSpeedRatios(const std::vector<core::SensorFrame>& frames,
                               const core::PipelineParams& params, const SpeedOptions& options);
nlohmann::json ToJson(const SpeedRatios& speed);
// {"scene", "frames", "repeat", "reference", "ratio": {METHOD: x}} as ToJson writes it (the
// measured times are not read). Throws input::InputError naming the field.
SpeedRatios SpeedRatiosFromJson(const nlohmann::json& json, const std::filesystem::path& file,
                                std::string_view text = {});
// One line per method: "speed: combined 2.51x ransac (committed 2.48x)", then a
// "speed regression: ..." line for each ratio beyond kSpeedRegressionFactor times its committed.
std::vector<std::string> CompareSpeed(const SpeedRatios& now, const SpeedRatios& committed);

// Peak resident memory of this process so far, megabytes (getrusage).
double PeakRssMb();

// The phone's figures beside each row (Tables 5.1, 5.2 of the thesis), as printed there.
struct PhoneFigure {
  const char* row;    // the StageMedians field's name without "_ms"
  const char* label;  // the row's name in the thesis
  const char* phone;  // the thesis's range
};
const std::vector<PhoneFigure>& PhoneFigures();

}  // namespace vwc::eval
