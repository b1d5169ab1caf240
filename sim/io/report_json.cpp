#include "sim/io/report_json.h"

#include "eval/params_json.h"

namespace vwc::sim {

using nlohmann::json;

// one implementation for every report: eval's (eval/params_json.h)
json ToJson(const core::PipelineParams& p) { return eval::ToJson(p); }

json ToJson(const core::HoughLine& l) {
  return {{"rho_px", l.rho_px}, {"theta_deg", l.theta_deg}, {"votes", l.votes}};
}

json ToJson(const core::PlaneResult& p) {
  // no plane is written as four zeros, as the frames' files have always had it
  const Eigen::Vector4f c = p.coefficients.value_or(Eigen::Vector4f::Zero());
  return {{"verdict", core::VerdictName(p.verdict)},
          {"coefficients", {c[0], c[1], c[2], c[3]}},
          {"input_points", p.input_points},
          {"inliers", p.inliers},
          {"height_m", p.height_m}};
}

json ToJson(const core::SoundEvent& e) {
  return {{"position", {e.position_gl.x(), e.position_gl.y(), e.position_gl.z()}},
          {"bin", e.bin},
          {"distance_m", e.distance_m},
          {"start_s", e.start_s},
          {"duration_s", e.duration_s},
          {"kind", e.kind == core::SoundKind::kObstacle     ? "obstacle"
                   : e.kind == core::SoundKind::kHazardDrop ? "hazard_drop"
                                                            : "hazard_step_up"}};
}

json FrameJson(const core::FrameResult& r, bool with_labels) {
  const core::GroundDetectionResult& g = r.ground;
  json lines = json::array(), accepted = json::array();
  for (const auto& l : g.line.lines) lines.push_back(ToJson(l));
  for (const auto& l : g.line.accepted) accepted.push_back(ToJson(l));
  int floor = 0, obstacle = 0;
  for (core::PointLabel l : g.labels) {
    floor += l == core::PointLabel::kFloor;
    obstacle += l == core::PointLabel::kObstacle;
  }
  json centroids = json::array();
  for (const Eigen::Vector4f& c : r.cph.centroids) centroids.push_back({c[0], c[1], c[2], c[3]});
  json out = {
      {"method", core::MethodName(g.method)},
      {"tilt_deg", g.tilt_deg},
      {"points", g.labels.size()},
      {"floor_points", floor},
      {"obstacle_points", obstacle},
      {"line",
       {{"window",
         {{"theta_min_deg", g.line.window.theta_min_deg},
          {"theta_max_deg", g.line.window.theta_max_deg},
          {"top", {g.line.window.top_min, g.line.window.top_max}},
          {"bottom", {g.line.window.bottom_min, g.line.window.bottom_max}}}},
        {"lines", lines},
        {"accepted", accepted},
        {"chosen", g.line.chosen ? ToJson(*g.line.chosen) : json(nullptr)}}},
      {"candidates", g.candidates.size()},
      {"plane", ToJson(g.plane)},
      {"cph", {{"nearest_index", r.cph.nearest_index}, {"centroids", centroids}}},
      {"heading_deg", r.device.heading_deg},
      {"hazard",
       {{"kind", core::HazardKindName(r.hazard.kind)},
        {"distance_m", r.hazard.distance_m},
        {"bearing_deg", r.hazard.bearing_deg},
        {"confidence", r.hazard.confidence},
        {"drop_m", r.hazard.drop_m}}},
      {"times_ms",
       {{"organize", g.times.organize_ms},
        {"vdisparity", g.times.vdisparity_ms},
        {"hough", g.times.hough_ms},
        {"filter", g.times.filter_ms},
        {"transform", g.times.transform_ms},
        {"ransac", g.times.ransac_ms},
        {"classify", g.times.classify_ms},
        {"ground_total", g.times.total_ms},
        {"cph", r.cph_ms},
        {"hazard", r.hazard_ms}}},
  };
  if (with_labels) {
    std::vector<int> labels(g.labels.size());
    for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = static_cast<int>(g.labels[i]);
    out["labels"] = labels;
  }
  return out;
}

}  // namespace vwc::sim
