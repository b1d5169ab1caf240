// The pipeline parameters the thesis leaves open, as a file: what `vwc tune` writes and
// `vwc eval --params FILE` (and `vwc run`, `vwc bench`) read. Only the open parameters of the
// registry (core/parameters.h, ParamInfo::file; `vwc params` marks them) may appear, one section
// per group: line, mask, ransac, adaptive, cph, hazard. The thesis's own constants (f*B, 256
// bins, the +-1 deg window, 0.8-1.3 m, 30 %, 7 cm, 5 deg) are not parameters of a file
// (issue 11 §1). A value out of its range is refused with core::ValueProblem's message.
//
//   line:   {scaling: raw|log, canny_low, canny_high, hough_votes_per_row, hough_rho_px,
//            hough_theta_deg, border_tolerance_bins}
//   mask:   {half_width_bins, all_accepted_lines}
//   ransac: {distance_threshold_m, max_iterations, max_points, y_filter_m}
//   adaptive: {min_height_m, ...}   cph: {min_count}   hazard: {range_m, ...}
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/pipeline.h"

namespace vwc::eval {

// `base` with the file's values. Throws scenes::SceneError "FILE:LINE:COL: field: what" on a
// missing or unreadable file, an unknown key, or a value out of its range, and when the file is a
// tuned set whose search record beside it is another search's (CheckSearchRecord).
core::PipelineParams LoadPipelineParams(const std::filesystem::path& path,
                                        core::PipelineParams base = {});
// The same from text (its errors name `file_name`).
core::PipelineParams ParsePipelineParams(const std::string& text,
                                         const std::filesystem::path& file_name,
                                         core::PipelineParams base = {});

// The open parameters of `params` in the file's format, after `header` (comment lines).
std::string PipelineParamsYaml(const core::PipelineParams& params, const std::string& header);

// `base` with the settings NAME=VALUE of `vwc eval --set` (open parameters only, as in a file;
// VALUE as core::ParseValue reads it). Throws input::InputError "--set: NAME: what", the message
// a params file gives after its FILE:LINE:COL.
core::PipelineParams ApplyParamSettings(const std::vector<std::string>& settings,
                                        core::PipelineParams base);

// The header line of a chosen set that names its search record (`vwc tune`: tuned.search.json
// beside tuned.yaml) by the FNV-1a 64 hash of the record's bytes:
//   # search record: tuned.search.json, FNV-1a 64 0123456789abcdef
std::string SearchRecordLine(const std::string& record_name, std::string_view record_bytes);
// Throws scenes::SceneError "FILE:LINE:1: search record: ..." when the set's text names a record
// that lies beside it with other bytes (a set and a record of two searches, as a kill between
// tune's two renames leaves them). A set naming no record, or whose record is absent, passes.
void CheckSearchRecord(const std::string& text, const std::filesystem::path& path);

}  // namespace vwc::eval
