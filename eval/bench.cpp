#include "eval/bench.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "core/input/json_file.h"

namespace vwc::eval {

using Clock = std::chrono::steady_clock;

void StageSamples::Add(const core::FrameResult& r) {
  const core::StageTimes& t = r.ground.times;
  // the rows as Table 5.1 defines them, for the stages the method ran (without a floor line there
  // is no mask and no RANSAC, Fig. 3.1): "complete" includes the transformations
  if (t.vdisparity_row) {
    vdisparity.push_back(t.vdisparity_ms);
    hough.push_back(t.hough_ms);
    vdisparity_complete.push_back(t.organize_ms + t.vdisparity_ms + t.hough_ms + t.filter_ms);
  }
  if (t.filter_row) filter.push_back(t.filter_ms);
  if (t.ransac_row) {
    ransac.push_back(t.ransac_ms);
    ransac_transformations.push_back(t.transform_ms + t.ransac_ms + t.classify_ms);
  }
  cph.push_back(r.cph_ms);
  complete.push_back(t.total_ms + r.cph_ms);
  hazard.push_back(r.hazard_ms);
  // the sizes the thesis reports beside its times (Tables 5.1, 5.2)
  std::size_t valid = 0;
  for (core::PointLabel l : r.ground.labels) valid += l != core::PointLabel::kNoReturn;
  points.push_back(static_cast<double>(valid));
  cph_points.push_back(static_cast<double>(r.ground.obstacles_gl.size()));
}

void StageSamples::Append(const StageSamples& o) {
  auto append = [](std::vector<double>& a, const std::vector<double>& b) {
    a.insert(a.end(), b.begin(), b.end());
  };
  append(vdisparity, o.vdisparity), append(hough, o.hough), append(filter, o.filter);
  append(vdisparity_complete, o.vdisparity_complete), append(ransac, o.ransac);
  append(ransac_transformations, o.ransac_transformations), append(cph, o.cph);
  append(complete, o.complete), append(peer, o.peer), append(cph_points, o.cph_points);
  append(points, o.points), append(hazard, o.hazard);
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

StageMedians Medians(const StageSamples& s) {
  StageMedians m;
  m.vdisparity_ms = Median(s.vdisparity);
  m.hough_ms = Median(s.hough);
  m.filter_ms = Median(s.filter);
  m.vdisparity_complete_ms = Median(s.vdisparity_complete);
  m.ransac_ms = Median(s.ransac);
  m.ransac_transformations_ms = Median(s.ransac_transformations);
  m.cph_ms = Median(s.cph);
  m.complete_ms = Median(s.complete);
  m.peer_ms = Median(s.peer);
  m.hazard_ms = Median(s.hazard);
  m.points = Median(s.points);
  m.cph_points = Median(s.cph_points);
  m.frames = static_cast<int>(s.complete.size());
  return m;
}

double PclRansacFullCloudMs(const core::SensorFrame& frame, const core::RansacParams& params) {
  const auto start = Clock::now();
  std::vector<Eigen::Vector3f> cloud;
  cloud.reserve(frame.points.size());
  for (const core::PointXYZC& p : frame.points) cloud.emplace_back(p.x_m, p.y_m, p.z_m);
  core::SegmentPlanePcl(cloud, params.distance_threshold_m, params.max_iterations);
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // kilobytes on Linux
}

const std::vector<PhoneFigure>& PhoneFigures() {
  // Table 5.1 (4 scenes, 11.9k-13.6k valid points) and Table 5.2 (CPH) of the thesis
  static const std::vector<PhoneFigure> figures = {
      {"vdisparity", "v-disparity", "2.6-2.9"},
      {"hough", "Hough", "24.5-25.1"},
      {"filter", "filter", "4.2-4.4"},
      {"vdisparity_complete", "v-disparity complete", "69-72"},
      {"ransac", "RANSAC", "8.7-9.6"},
      {"ransac_transformations", "RANSAC + transformations", "55-60"},
      {"cph", "CPH (Table 5.2)", "9.5-18.8"},
      {"complete", "complete", "142-143"},
  };
  return figures;
}

// --- the speed regression (issue 24) --------------------------------------------------------

namespace {

std::string Ratio(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2fx", x);
  return text;
}

}  // namespace

SpeedRatios MeasureSpeedRatios(const std::vector<core::SensorFrame>& frames,
                               const core::PipelineParams& params, const SpeedOptions& o) {
  std::map<std::string, std::vector<double>> samples;
  const std::vector<core::Method> methods = core::AllMethods();
  for (int round = 0; round < o.repeat; ++round)
    for (std::size_t k = 0; k < methods.size(); ++k) {
      // the methods' order turns each round, so that none always runs first
      const core::Method method = methods[(k + round) % methods.size()];
      core::PipelineParams p = params;
      p.ground.method = method;
      core::MethodState state;  // each run walks the scene from its start
      std::vector<double>& complete = samples[std::string(core::MethodName(method))];
      for (const core::SensorFrame& f : frames) {
        const core::FrameResult r = core::RunPipeline(f, p, &state);
        complete.push_back(r.ground.times.total_ms + r.cph_ms);
      }
    }
  // the medians, and each as a ratio to the reference's
  SpeedRatios speed{o, {}, {}};
  for (const auto& [method, ms] : samples) speed.complete_ms[method] = Median(ms);
  const double reference_ms = speed.complete_ms[o.reference];
  for (const auto& [method, ms] : speed.complete_ms)
    speed.ratio[method] = reference_ms > 0 ? ms / reference_ms : 0.0;
  return speed;
}

nlohmann::json ToJson(const SpeedRatios& s) {
  return {{"scene", s.options.scene},   {"frames", s.options.frames},
          {"repeat", s.options.repeat}, {"reference", s.options.reference},
          {"ratio", s.ratio},           {"complete_ms", s.complete_ms}};
}

SpeedRatios SpeedRatiosFromJson(const nlohmann::json& j, const std::filesystem::path& file,
                                std::string_view text) {
  const input::JsonIn top{j, file, text};
  SpeedRatios s;
  s.options.scene = top.At("scene").String();
  s.options.frames = static_cast<int>(top.At("frames").Integer(1, 100'000));
  s.options.repeat = static_cast<int>(top.At("repeat").Integer(1, 1'000));
  s.options.reference = top.At("reference").String();
  if (!core::MethodFromName(s.options.reference)) top.At("reference").Fail("unknown method");
  const input::JsonIn ratio = top.At("ratio");
  if (!ratio.value.is_object()) ratio.Fail("expected an object of methods");
  for (const auto& [method, x] : ratio.value.items()) {
    if (!core::MethodFromName(method)) ratio.At(method.c_str()).Fail("unknown method");
    s.ratio[method] = ratio.At(method.c_str()).Number(1e6);
    if (!(s.ratio[method] > 0)) ratio.At(method.c_str()).Fail("expected a positive ratio");
  }
  return s;
}

std::vector<std::string> CompareSpeed(const SpeedRatios& now, const SpeedRatios& committed) {
  std::vector<std::string> lines, regressions;
  for (const auto& [method, was] : committed.ratio) {
    const auto is = now.ratio.find(method);
    if (is == now.ratio.end()) continue;
    const std::string what = method + " " + Ratio(is->second) + " " + now.options.reference;
    lines.push_back("speed: " + what + " (committed " + Ratio(was) + ")");
    if (is->second > kSpeedRegressionFactor * was)
      regressions.push_back("speed regression: " + what + ", more than " +
                            Ratio(kSpeedRegressionFactor) + " the committed " + Ratio(was) +
                            " (a note: timings are noisy; vwc bench --method " + method +
                            " shows the stages)");
  }
  lines.insert(lines.end(), regressions.begin(), regressions.end());
  return lines;
}

}  // namespace vwc::eval
