#include "eval/params_json.h"

namespace vwc::eval {

using nlohmann::json;

json ToJson(const core::PipelineParams& p) {
  const core::GroundDetectionParams& g = p.ground;
  return {
      {"method", core::MethodName(g.method)},
      {"vdisparity",
       {{"focal_baseline_m", g.vdisparity.focal_baseline_m},
        {"min_depth_m", g.vdisparity.min_depth_m},
        {"bins", g.vdisparity.bins}}},
      {"line",
       {{"mode", g.line.mode == core::WindowMode::kThesis ? "thesis" : "geometric"},
        {"scaling", core::CountScalingName(g.line.scaling)},
        {"k", g.line.k},
        {"d_deg", g.line.d_deg},
        {"window_deg", g.line.window_deg},
        {"min_height_m", g.line.min_height_m},
        {"max_height_m", g.line.max_height_m},
        {"border_tolerance_bins", g.line.border_tolerance_bins},
        {"geometric_margin_deg", g.line.geometric_margin_deg},
        {"canny_low", g.line.canny_low},
        {"canny_high", g.line.canny_high},
        {"hough_votes_per_row", g.line.hough_votes_per_row},
        {"hough_rho_px", g.line.hough_rho_px},
        {"hough_theta_deg", g.line.hough_theta_deg}}},
      {"mask",
       {{"half_width_bins", g.mask.half_width_bins},
        {"all_accepted_lines", g.mask.all_accepted_lines}}},
      {"ransac",
       {{"distance_threshold_m", g.ransac.distance_threshold_m},
        {"max_iterations", g.ransac.max_iterations},
        {"max_points", g.ransac.max_points},
        {"min_inlier_fraction", g.ransac.min_inlier_fraction},
        {"min_height_m", g.ransac.min_height_m},
        {"max_height_m", g.ransac.max_height_m},
        {"height_tolerance_m", g.ransac.height_tolerance_m},
        {"y_filter_m", g.ransac.y_filter_m}}},
      {"classify", {{"floor_band_m", g.classify.floor_band_m}}},
      {"adaptive",
       {{"min_height_m", g.adaptive.min_height_m},
        {"max_height_m", g.adaptive.max_height_m},
        {"bin_m", g.adaptive.bin_m},
        {"max_points", g.adaptive.max_points},
        {"large_fraction", g.adaptive.large_fraction},
        {"peak_window_m", g.adaptive.peak_window_m},
        {"fit_band_m", g.adaptive.fit_band_m},
        {"max_normal_deg", g.adaptive.max_normal_deg},
        {"max_fit_tilt_deg", g.adaptive.max_fit_tilt_deg},
        {"height_gate_m", g.adaptive.height_gate_m},
        {"window_height_ratio", g.adaptive.window_height_ratio},
        {"track_gate_m", g.adaptive.track_gate_m},
        {"min_track_fraction", g.adaptive.min_track_fraction},
        {"min_spread_m", g.adaptive.min_spread_m},
        {"min_tracked_spread_m", g.adaptive.min_tracked_spread_m},
        {"max_candidates", g.adaptive.max_candidates},
        {"min_fit_points", g.adaptive.min_fit_points},
        {"max_coast_frames", g.adaptive.max_coast_frames}}},
      {"cph",
       {{"angle_bins", p.cph.angle_bins},
        {"disparity_bins", p.cph.disparity_bins},
        {"focal_baseline_m", p.cph.focal_baseline_m},
        {"min_count", p.cph.min_count},
        {"obstacle_height", p.cph.obstacle_height}}},
  };
}

json ToJson(const core::TimingProfile& p) {
  return {{"name", p.name},
          {"frame_period_s", p.frame_period_s},
          {"ground_fixed_s", p.ground_fixed_s},
          {"ground_per_point_s", p.ground_per_point_s},
          {"cph_fixed_s", p.cph_fixed_s},
          {"cph_per_point_s", p.cph_per_point_s},
          {"poll_interval_s", p.poll_interval_s}};
}

json ToJson(const core::TactileParams& p) {
  return {{"sector_half_width_deg", p.sector_half_width_deg}, {"distance_m", p.distance_m}};
}

json ToJson(const core::Intrinsics& K) {
  return {{"width_px", K.width_px},
          {"height_px", K.height_px},
          {"fx_px", K.fx_px},
          {"fy_px", K.fy_px},
          {"cx_px", K.cx_px},
          {"cy_px", K.cy_px},
          {"k1", K.k1},
          {"k2", K.k2},
          {"p1", K.p1},
          {"p2", K.p2},
          {"k3", K.k3}};
}

json ToJson(const renderer::SensorProfile& s) {
  const renderer::ToFNoiseParams& n = s.noise;
  const renderer::PoseNoiseParams& p = s.pose;
  return {
      {"name", s.name},
      {"intrinsics", ToJson(s.intrinsics)},
      {"min_range_m", s.min_range_m},
      {"max_range_m", s.max_range_m},
      {"hough_k", s.hough_k},
      {"hough_d_deg", s.hough_d_deg},
      {"noise",
       {{"axial_noise", n.axial_noise},
        {"read_noise", n.read_noise},
        {"dropout", n.dropout},
        {"flying_pixels", n.flying_pixels},
        {"mixed_pixels", n.mixed_pixels},
        {"multipath", n.multipath},
        {"saturation", n.saturation},
        {"phase_wrapping", n.phase_wrapping},
        {"ambient_light", n.ambient_light},
        {"range_limits", n.range_limits},
        {"specular_holes", n.specular_holes},
        {"sigma_floor_m", n.sigma_floor_m},
        {"sigma_ref_m", n.sigma_ref_m},
        {"sigma_ref_amplitude", n.sigma_ref_amplitude},
        {"read_noise_amplitude", n.read_noise_amplitude},
        {"ambient_klux", n.ambient_klux},
        {"ambient_amplitude_per_klux", n.ambient_amplitude_per_klux},
        {"saturation_amplitude", n.saturation_amplitude},
        {"modulation_frequency_hz", n.modulation_frequency_hz},
        {"unambiguous_range_m", n.unambiguous_range_m},
        {"dropout_amplitude", n.dropout_amplitude},
        {"dropout_softness", n.dropout_softness},
        {"flying_threshold_m", n.flying_threshold_m},
        {"flying_probability", n.flying_probability},
        {"confidence_amplitude", n.confidence_amplitude},
        {"illumination_falloff", n.illumination_falloff},
        {"multipath_block_px", n.multipath_block_px}}},
      {"motion", {{"enabled", s.motion.enabled}, {"exposure_s", s.motion.exposure_s}}},
      {"pose",
       {{"enabled", p.enabled},
        {"gravity_noise_deg", p.gravity_noise_deg},
        {"gravity_bias_deg", p.gravity_bias_deg},
        {"gravity_bias_time_s", p.gravity_bias_time_s},
        {"heading_noise_deg", p.heading_noise_deg},
        {"heading_bias_deg", p.heading_bias_deg},
        {"heading_bias_time_s", p.heading_bias_time_s},
        {"latency_s", p.latency_s}}},
  };
}

}  // namespace vwc::eval
