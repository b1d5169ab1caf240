// report.html: one self-contained page of an evaluation report (issue 4 §3): the tables, per
// scene IoU bars by method and IoU over time as inline SVG, the §5.1 claims and Tables 5.1/5.2,
// and the worst frames: overlay and v-disparity pictures (PNG files beside the page) with the
// CPH against the true one (Fig. 5.12 style, inline SVG).
#pragma once

#include <string>

#include "eval/report.h"

namespace vwc::eval {

std::string ReportHtml(const Report& report);

// The CPH of a frame against the true one, seen from above with the heading up (inline SVG).
std::string CphSvg(const WorstFrame& frame, int size_px = 260);

}  // namespace vwc::eval
