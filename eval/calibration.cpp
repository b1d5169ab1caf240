#include "eval/calibration.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "renderer/sensor_profile.h"
#include "renderer/simulator.h"

namespace vwc::eval {

namespace {

constexpr double kThesisK = 0.1478;      // §3.1, fitted on the Phab 2 Pro
constexpr double kThesisDDeg = 163.223;  // §3.1

std::string HoughLines(double k, double d_deg) {
  // the file's layout: values, then comments from column 25
  char k_text[64], d_text[64], text[300];
  std::snprintf(k_text, sizeof(k_text), "hough_k: %.6g", k);
  std::snprintf(d_text, sizeof(d_text), "hough_d_deg: %.7g", d_deg);
  std::snprintf(text, sizeof(text),
                "%-23s # Eq. 3.1 slope, fitted by `vwc calibrate` (§3.1; thesis: 0.1478)\n"
                "%-23s # Eq. 3.1 offset, deg, fitted likewise (thesis: 163.223)\n",
                k_text, d_text);
  return text;
}

bool StartsWith(const std::string& line, const char* key) { return line.rfind(key, 0) == 0; }

}  // namespace

bool CalibrationOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (frames < 0) return fail("frames must not be negative");
  if (!(theta_min_deg >= 0 && theta_min_deg < theta_max_deg && theta_max_deg <= 180))
    return fail("need 0 <= theta_min_deg < theta_max_deg <= 180");
  return true;
}

LinearFit FitLine(const std::vector<double>& x, const std::vector<double>& y) {
  LinearFit fit;
  const std::size_t n = std::min(x.size(), y.size());
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mx += x[i], my += y[i];
  if (n < 2) return fit;
  mx /= n, my /= n;
  // the normal equations of least squares, centred
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (!(sxx > 0)) return fit;
  fit.samples = static_cast<int>(n);
  fit.k = sxy / sxx;
  fit.d_deg = my - fit.k * mx;
  // R^2 = 1 - SS_res / SS_tot (1 when every y is the same and fitted exactly)
  const double ss_res = syy - fit.k * sxy;
  fit.r2 = syy > 0 ? 1.0 - ss_res / syy : 1.0;
  return fit;
}

std::string CalibrationResult::BriefReport() const {
  char text[200];
  std::snprintf(text, sizeof(text),
                "k = %.4f, d = %.3f deg, R^2 = %.4f (%d frames, %d without a line; thesis: k = "
                "%.4f, d = %.3f deg)",
                fit.k, fit.d_deg, fit.r2, fit.samples, frames_without_line, kThesisK, kThesisDDeg);
  return text;
}

nlohmann::json CalibrationResult::ToJson(bool with_samples) const {
  nlohmann::json j = {{"k", fit.k},
                      {"d", fit.d_deg},
                      {"r2", fit.r2},
                      {"thesis", {{"k", kThesisK}, {"d", kThesisDDeg}}}};
  if (!with_samples) return j;
  j["frames_without_line"] = frames_without_line;
  j["samples"] = nlohmann::json::array();
  for (const CalibrationSample& s : samples)
    j["samples"].push_back({{"frame", s.frame},
                            {"tilt_deg", s.tilt_deg},
                            {"theta_deg", s.theta_deg},
                            {"votes", s.votes}});
  return j;
}

std::optional<core::HoughLine> StrongestFloorLine(const core::SensorFrame& frame,
                                                  const CalibrationOptions& o) {
  // the v-disparity map of the frame (§2.7.1)
  const core::VDisparityMap map = core::ComputeVDisparity(core::OrganizeFrame(frame), o.vdisparity);
  // Canny + Hough over the plausible angles: a window of k = 0 centred on them
  core::LineSearchParams line = o.line;
  line.mode = core::WindowMode::kThesis;
  line.k = 0;
  line.d_deg = 0.5 * (o.theta_min_deg + o.theta_max_deg);
  line.window_deg = 0.5 * (o.theta_max_deg - o.theta_min_deg);
  const core::LineSearchResult r =
      core::FindFloorLine(map, core::TiltDeg(frame.gravity_camera), frame.intrinsics,
                          frame.display_rotation, line, o.vdisparity);
  // the strongest line inside them, whatever its border crossings (lines come strongest first)
  for (const core::HoughLine& l : r.lines)
    if (l.theta_deg >= o.theta_min_deg && l.theta_deg <= o.theta_max_deg) return l;
  return std::nullopt;
}

CalibrationResult Calibrate(const scenes::Scene& scene, const CalibrationOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("calibration options: " + why);
  renderer::Simulator sim(scene, renderer::LoadSensorProfile(scene, ""), {o.seed, o.noise, 0.2});
  const int frames = o.frames > 0 ? std::min(o.frames, sim.FrameCount()) : sim.FrameCount();
  CalibrationResult result;
  std::vector<double> tilts, thetas;
  for (int i = 0; i < frames; ++i) {
    // the tilt from gravity, as the device measures it, and the strongest line (§3.1)
    const renderer::SimFrame f = sim.Frame(i);
    const double tilt_deg = core::TiltDeg(f.frame.gravity_camera);
    const std::optional<core::HoughLine> line = StrongestFloorLine(f.frame, o);
    if (!line) {
      ++result.frames_without_line;
      continue;
    }
    result.samples.push_back({i, tilt_deg, line->theta_deg, line->votes});
    tilts.push_back(tilt_deg);
    thetas.push_back(line->theta_deg);
  }
  // Eq. 3.1 by linear regression
  result.fit = FitLine(tilts, thetas);
  return result;
}

std::filesystem::path Phab2ProProfileFile() {
  return std::filesystem::path(VWC_PROFILE_DIR) / "phab2pro.yaml";
}

std::string WithHoughCalibration(const std::string& yaml_text, double k, double d_deg) {
  std::istringstream in(yaml_text);
  std::string out, line;
  bool placed = false;
  while (std::getline(in, line)) {
    // the old values go; the new ones take the place of the first of them
    if (StartsWith(line, "hough_k:") || StartsWith(line, "hough_d_deg:")) {
      if (!placed) out += HoughLines(k, d_deg);
      placed = true;
      continue;
    }
    out += line + "\n";
    if (!placed && StartsWith(line, "max_range_m:")) {
      out += HoughLines(k, d_deg);
      placed = true;
    }
  }
  if (!placed) out += HoughLines(k, d_deg);
  return out;
}

}  // namespace vwc::eval
