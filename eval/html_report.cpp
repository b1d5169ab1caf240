#include "eval/html_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/units.h"
#include "eval/bench.h"
#include "eval/thesis.h"

namespace vwc::eval {

namespace {

using core::kDegToRad;

std::string Fmt(const char* format, double x) {
  char s[64];
  std::snprintf(s, sizeof(s), format, x);
  return s;
}

std::string Opt(const std::optional<double>& x, const char* format = "%.3f") {
  return x ? Fmt(format, *x) : "&ndash;";
}

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

// A method's colour: the palette in the registry's order (core/method.h), repeating after eight.
const char* MethodColour(core::Method m) {
  static const char* const kPalette[] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a",
                                         "#66a61e", "#e6ab02", "#a6761d", "#666666"};
  return kPalette[m.Index() % std::size(kPalette)];
}

std::string Name(core::Method m) { return std::string(core::MethodName(m)); }

const char* kStyle = R"(<style>
body{font-family:sans-serif;margin:2em;max-width:1300px;color:#222}
table{border-collapse:collapse;margin:0.5em 0 1.5em}
th,td{border:1px solid #ccc;padding:3px 7px;text-align:right;font-size:13px}
th{background:#f0f0f0} td.l,th.l{text-align:left}
.holds{color:#1a7f37;font-weight:bold} .fails{color:#c62828;font-weight:bold} .na{color:#888}
.frames{display:flex;flex-wrap:wrap;gap:14px} .frame{border:1px solid #ddd;padding:6px}
.frame img{image-rendering:pixelated;vertical-align:top} pre{background:#f7f7f7;padding:1em;font-size:12px}
.legend span{display:inline-block;width:12px;height:12px;margin:0 4px 0 12px}
</style>)";

std::string Legend(const std::vector<core::Method>& methods) {
  std::string out = "<p class=\"legend\">";
  for (core::Method m : methods)
    out += std::string("<span style=\"background:") + MethodColour(m) + "\"></span>" + Name(m);
  return out + "</p>\n";
}

// --- tables ------------------------------------------------------------------------------------

std::string MetricCells(const Counts& c) {
  const Metrics m = MetricsOf(c);
  std::string row;
  for (const std::optional<double>& x : {m.floor_iou, m.floor_precision, m.floor_recall, m.floor_f1,
                                         m.obstacle_recall, m.obstacle_recall_2m, m.cph_error_m})
    row += "<td>" + Opt(x) + "</td>";
  for (std::int64_t x : {m.missed_warnings, m.false_warnings, m.warning_frames_gt})
    row += "<td>" + std::to_string(x) + "</td>";
  return row + "<td>" + Fmt("%.2f", m.ms_per_frame) + "</td>";
}

const char* kMetricHeader =
    "<th>floor IoU</th><th>precision</th><th>recall</th><th>F1</th><th>obstacle recall</th>"
    "<th>obstacle recall &le; 2 m</th><th>CPH error (m)</th><th>missed warnings</th>"
    "<th>false warnings</th><th>warning frames (truth)</th><th>ms / frame</th>";

std::string SummaryTable(const Report& r) {
  std::string out =
      "<h2>Summary (pooled over every scene)</h2>\n<table><tr><th class=l>method</th>" +
      std::string(kMetricHeader) + "</tr>\n";
  const std::vector<Counts> pooled = SummaryCounts(r);
  for (std::size_t m = 0; m < r.methods.size(); ++m)
    out += "<tr><td class=l>" + Name(r.methods[m]) + "</td>" + MetricCells(pooled[m]) + "</tr>\n";
  return out + "</table>\n";
}

std::string SceneTable(const Report& r) {
  std::string out =
      "<h2>Per scene</h2>\n<table><tr><th class=l>scene</th><th>frames</th>"
      "<th class=l>method</th>" +
      std::string(kMetricHeader) + "</tr>\n";
  for (const SceneReport& s : r.scenes)
    for (const MethodResult& m : s.methods)
      out += "<tr><td class=l>" + Escape(s.scene) + "</td><td>" + std::to_string(s.Frames()) +
             "</td><td class=l>" + Name(m.method) + "</td>" + MetricCells(m.counts) + "</tr>\n";
  return out + "</table>\n";
}

// The warning timing of one method's counts.
std::string TimingCells(const Counts& c) {
  const TimingFigures f = FiguresOf(c.timing);
  std::string row;
  for (const std::optional<double>& x : {f.approach_p50_s, f.approach_p95_s, f.approach_max_s})
    row += "<td>" + Opt(x) + "</td>";
  for (std::int64_t x : {c.timing.approaches, c.timing.early_warnings})
    row += "<td>" + std::to_string(x) + "</td>";
  for (const std::optional<double>& x : {f.latency_p50_s, f.distance_min_m, f.distance_p5_m})
    row += "<td>" + Opt(x) + "</td>";
  for (std::int64_t x : {c.timing.episodes, c.timing.missed_episodes, c.timing.missed_warnings,
                         c.timing.frames_dropped})
    row += "<td>" + std::to_string(x) + "</td>";
  return row;
}

// The hazards of one method's counts.
std::string HazardCells(const Counts& c) {
  const HazardFigures f = FiguresOf(c.hazard);
  std::string row;
  for (const std::optional<double>& x : {f.recall, f.false_rate}) row += "<td>" + Opt(x) + "</td>";
  row += "<td>" + std::to_string(c.hazard.approaches_warned) + " / " +
         std::to_string(c.hazard.approaches) + "</td><td>" + std::to_string(c.hazard.goal_met) +
         " / " + std::to_string(c.hazard.goal_approaches) + "</td>";
  for (const std::optional<double>& x :
       {f.first_warning_median_m, f.first_warning_min_m, f.distance_error_m})
    row += "<td>" + Opt(x) + "</td>";
  return row;
}

// Drop-offs and stairs (issue 14): summary rows, then the scenes with a hazard or a false alarm.
std::string HazardTable(const Report& r) {
  std::string out =
      "<h2>Drop-offs and stairs</h2>\n<p>Where the walkable floor ahead ends within the "
      "detector's range in the tactile sector, from the scene's geometry, against "
      "core::DetectHazard on the device's own data. An approach is a run of frames with a true "
      "hazard; the first warning is the true distance to the edge when the device first "
      "reports it; the goal counts drops of at least 0.15 m approached from beyond 1.5 m and "
      "first reported 1.5 m or more before the edge. See the protocol's \"hazards\".</p>\n"
      "<table><tr><th class=l>scene</th><th class=l>method</th><th>recall (frames)</th><th>false "
      "rate (frames)</th><th>approaches warned</th><th>goal met</th><th>first warning median "
      "(m)</th><th>min (m)</th><th>distance error (m)</th></tr>\n";
  const std::vector<Counts> pooled = SummaryCounts(r);
  for (std::size_t m = 0; m < r.methods.size(); ++m)
    out += "<tr><td class=l>summary</td><td class=l>" + Name(r.methods[m]) + "</td>" +
           HazardCells(pooled[m]) + "</tr>\n";
  for (const SceneReport& s : r.scenes)
    for (const MethodResult& m : s.methods) {
      if (m.counts.hazard.frames_gt == 0 && m.counts.hazard.false_frames == 0) continue;
      out += "<tr><td class=l>" + Escape(s.scene) + "</td><td class=l>" + Name(m.method) + "</td>" +
             HazardCells(m.counts) + "</tr>\n";
    }
  return out + "</table>\n";
}

// The device's warning timing (issue 10 §2): summary rows, then per scene.
std::string TimingTable(const Report& r) {
  const char* header =
      "<th>approach latency p50 (s)</th><th>p95 (s)</th><th>max (s)</th><th>approaches</th>"
      "<th>early warnings</th><th>every episode's latency p50 (s)</th><th>distance at warning min "
      "(m)</th><th>p5 (m)</th><th>episodes</th><th>missed episodes</th><th>missed warnings "
      "(timed)</th><th>frames dropped</th>";
  std::string out =
      "<h2>Warning timing (virtual clock, profile " + Escape(r.timing_profile) +
      ")</h2>\n<p>From the moment the true nearest obstacle in the tactile sector comes within "
      "1 m to vibration on, with the device's stage times (params.timing); the distance is the "
      "true one when the vibration starts. The approach latency counts only the episodes "
      "entered from beyond 1.5 m after a second without vibration; a vibration from a frame taken "
      "before the true crossing is an early warning, not a latency. See the protocol's "
      "\"timing\".</p>\n<table><tr>"
      "<th class=l>scene</th><th class=l>method</th>" +
      std::string(header) + "</tr>\n";
  const std::vector<Counts> pooled = SummaryCounts(r);
  for (std::size_t m = 0; m < r.methods.size(); ++m)
    out += "<tr><td class=l>summary</td><td class=l>" + Name(r.methods[m]) + "</td>" +
           TimingCells(pooled[m]) + "</tr>\n";
  for (const SceneReport& s : r.scenes)
    for (const MethodResult& m : s.methods)
      out += "<tr><td class=l>" + Escape(s.scene) + "</td><td class=l>" + Name(m.method) + "</td>" +
             TimingCells(m.counts) + "</tr>\n";
  return out + "</table>\n";
}

// --- charts ------------------------------------------------------------------------------------

// Per scene floor IoU, one bar per method.
std::string IouBars(const Report& r) {
  const int group = 14 * static_cast<int>(r.methods.size()) + 18, height = 220, top = 10, left = 40,
            plot = 160;
  const int width = left + group * static_cast<int>(r.scenes.size()) + 10;
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) +
                    "\" height=\"" + std::to_string(height + 60) + "\" font-size=\"10\">\n";
  for (double y : {0.0, 0.25, 0.5, 0.75, 0.9, 1.0}) {
    const double py = top + plot * (1 - y);
    svg += "<line x1=\"" + std::to_string(left) + "\" x2=\"" + std::to_string(width) + "\" y1=\"" +
           Fmt("%.1f", py) + "\" y2=\"" + Fmt("%.1f", py) + "\" stroke=\"" +
           (y == 0.9 ? "#c62828" : "#ddd") + "\"/><text x=\"4\" y=\"" + Fmt("%.1f", py + 3) +
           "\">" + Fmt("%.2f", y) + "</text>\n";
  }
  for (std::size_t s = 0; s < r.scenes.size(); ++s) {
    const int x0 = left + static_cast<int>(s) * group + 9;
    for (std::size_t m = 0; m < r.scenes[s].methods.size(); ++m) {
      const MethodResult& mr = r.scenes[s].methods[m];
      const double iou = MetricsOf(mr.counts).floor_iou.value_or(0);
      svg += "<rect x=\"" + std::to_string(x0 + 14 * static_cast<int>(m)) + "\" y=\"" +
             Fmt("%.1f", top + plot * (1 - iou)) + "\" width=\"12\" height=\"" +
             Fmt("%.1f", plot * iou) + "\" fill=\"" + MethodColour(mr.method) + "\"><title>" +
             Escape(r.scenes[s].scene) + " " + Name(mr.method) + ": " + Fmt("%.3f", iou) +
             "</title></rect>\n";
    }
    svg += "<text transform=\"translate(" + std::to_string(x0) + "," +
           std::to_string(top + plot + 12) + ") rotate(30)\">" + Escape(r.scenes[s].scene) +
           "</text>\n";
  }
  return svg + "</svg>\n";
}

// Floor IoU over the frames of one scene's first seed, one line per method.
std::string IouOverTime(const SceneReport& s, const std::vector<core::Method>& methods) {
  if (s.series.empty()) return "";
  const SeedSeries& series = s.series.front();
  const int width = 300, height = 120, pad = 22;
  std::size_t frames = 1;
  for (const auto& v : series.floor_iou) frames = std::max(frames, v.size());
  std::string svg =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) +
      "\" height=\"" + std::to_string(height) + "\" font-size=\"10\">" + "<rect x=\"" +
      std::to_string(pad) + "\" y=\"4\" width=\"" + std::to_string(width - pad - 4) +
      "\" height=\"" + std::to_string(height - pad - 4) + "\" fill=\"none\" stroke=\"#ccc\"/>" +
      "<text x=\"2\" y=\"12\">1</text><text x=\"2\" y=\"" + std::to_string(height - pad) +
      "\">0</text><text x=\"" + std::to_string(pad) + "\" y=\"" + std::to_string(height - 6) +
      "\">" + Escape(s.scene) + ", seed " + std::to_string(series.seed) + ", frames 0-" +
      std::to_string(frames - 1) + "</text>\n";
  const double sx = static_cast<double>(width - pad - 4) / std::max<std::size_t>(1, frames - 1);
  const double sy = height - pad - 8;
  for (std::size_t m = 0; m < series.floor_iou.size() && m < methods.size(); ++m) {
    // a gap where the IoU is undefined
    std::string path;
    bool pen = false;
    for (std::size_t i = 0; i < series.floor_iou[m].size(); ++i) {
      const std::optional<double>& y = series.floor_iou[m][i];
      if (!y) {
        pen = false;
        continue;
      }
      path +=
          (pen ? " L" : " M") + Fmt("%.1f", pad + sx * i) + "," + Fmt("%.1f", 8 + sy * (1 - *y));
      pen = true;
    }
    svg += "<path d=\"" + path + "\" fill=\"none\" stroke-width=\"1.3\" stroke=\"" +
           MethodColour(methods[m]) + "\"/>\n";
  }
  return svg + "</svg>\n";
}

std::string Charts(const Report& r) {
  std::string out = "<h2>Floor IoU per scene</h2>\n" + Legend(r.methods) + IouBars(r) +
                    "<h2>Floor IoU over time</h2>\n" + Legend(r.methods) +
                    "<div class=\"frames\">\n";
  for (const SceneReport& s : r.scenes) out += IouOverTime(s, r.methods);
  return out + "</div>\n";
}

// --- the sensor against real frames ------------------------------------------------------------

// A number of the validation JSON, or a dash for null.
std::string JsonNumber(const nlohmann::json& x, const char* format) {
  return x.is_number() ? Fmt(format, x.get<double>()) : "&ndash;";
}
std::string JsonVerdict(const nlohmann::json& x) {
  return x.is_boolean() ? (x.get<bool>() ? "yes" : "<b>no</b>") : "&ndash;";
}
std::string JsonBand(const nlohmann::json& b, const char* format) {
  return b.is_array() ? JsonNumber(b[0], format) + "&ndash;" + JsonNumber(b[1], format) : "&ndash;";
}

// The sensitivity report: per effect switched off, per method the change in pooled floor IoU
// and in the missed / false warnings (eval/sensor_ablation.h).
std::string SensorAblationTable(const Report& r) {
  if (r.sensor_ablation.is_null()) return "";
  std::string out =
      "<h2>Sensor sensitivity</h2>\n<p>vwc eval --ablate-sensor: the sweep again with one effect "
      "of the sensor profile off at a time. Per method: the pooled floor IoU with the effect off "
      "minus the IoU with every effect on (positive: the effect hurts the method), and the change "
      "in missed and false warning frames (lockstep) and in missed warnings with the device's "
      "timing.</p>\n<table><tr><th class=l>effect off</th>";
  for (const core::Method m : r.methods)
    out +=
        "<th>" + Escape(std::string(core::MethodName(m))) +
        " &Delta;IoU</th><th>&Delta;missed</th><th>&Delta;false</th><th>&Delta;timed missed</th>";
  out += "</tr>\n";
  for (const nlohmann::json& row : r.sensor_ablation.at("effects")) {
    out += "<tr><td class=l>" + Escape(row.at("effect").get<std::string>()) + "</td>";
    for (const core::Method m : r.methods) {
      const std::string key(core::MethodName(m));
      if (!row.at("active").get<bool>() || !row.at("methods").contains(key)) {
        out += "<td colspan=4>not active in the profile</td>";
        continue;
      }
      const nlohmann::json& f = row.at("methods").at(key);
      out += "<td>" + JsonNumber(f.at("delta_floor_iou"), "%+.3f") + "</td><td>" +
             std::to_string(f.at("delta_missed_warnings").get<std::int64_t>()) + "</td><td>" +
             std::to_string(f.at("delta_false_warnings").get<std::int64_t>()) + "</td><td>" +
             std::to_string(f.at("delta_timed_missed_warnings").get<std::int64_t>()) + "</td>";
    }
    out += "</tr>\n";
  }
  return out + "</table>\n";
}

std::string SensorValidationTables(const Report& r) {
  if (r.sensor_validation.empty()) return "";
  std::string out =
      "<h2>The simulated sensor against real frames</h2>\n<p>vwc validate-sensor "
      "(eval/sensor_validation.h): the std of perpendicular residuals to a plane fitted in "
      "15 x 15 windows (sigma) and the valid fraction of the fitted plane's pixels (valid), "
      "measured by the same estimator on the real frame and on simulated frames of a matching "
      "scene. The real frames are vendor-filtered (Tango confidence filter, libfreenect2's "
      "filters), so they bound the phone from below rather than equal it. Bands: the wall's sigma "
      "within 2x the Tango frame's; the floor's sigma within sqrt(L) = 2x the Kinect v2's, and "
      "its valid fraction between the Kinect's at 2r and at r (a phone with L = 4 times less "
      "light); the datasheet: sigma &le; 1 % of distance.</p>\n";
  for (const nlohmann::json& v : r.sensor_validation) {
    out += "<p>Sensor <b>" + Escape(v.at("sensor").get<std::string>()) + "</b>, seed " +
           std::to_string(v.at("seed").get<std::uint64_t>()) + ", " +
           std::to_string(v.at("frames").get<int>()) +
           " simulated frames per case; the Kinect v2 floor fitted at " +
           Fmt("%.3f", v.at("kinect_height_m").get<double>()) + " m, tilt " +
           Fmt("%.1f", v.at("kinect_tilt_deg").get<double>()) + "&deg;.</p>\n";
    out +=
        "<table><tr><th class=l>case</th><th>r (m)</th><th>real &sigma; (mm)</th><th>sim "
        "&sigma; (mm)</th><th>&sigma; band</th><th>inside</th><th>&le; 1 %</th><th>real "
        "valid</th><th>sim valid</th><th>valid band</th><th>inside</th></tr>\n";
    for (const nlohmann::json& c : v.at("cases"))
      out += "<tr><td class=l>" + Escape(c.at("name").get<std::string>()) + "</td><td>" +
             JsonNumber(c.at("distance_m"), "%.2f") + "</td><td>" +
             JsonNumber(c.at("real_sigma_mm"), "%.2f") + "</td><td>" +
             JsonNumber(c.at("sim_sigma_mm"), "%.2f") + "</td><td>" +
             JsonBand(c.at("sigma_band_mm"), "%.2f") + "</td><td>" +
             JsonVerdict(c.at("sigma_inside")) + "</td><td>" +
             JsonVerdict(c.at("sim_within_datasheet")) + "</td><td>" +
             JsonNumber(c.at("real_valid"), "%.3f") + "</td><td>" +
             JsonNumber(c.at("sim_valid"), "%.3f") + "</td><td>" +
             JsonBand(c.at("valid_band"), "%.2f") + "</td><td>" +
             JsonVerdict(c.at("valid_inside")) + "</td></tr>\n";
    out += "</table>\n";
  }
  return out;
}

// --- the thesis --------------------------------------------------------------------------------

std::string ClaimsTable(const Report& r) {
  std::string out =
      "<h2>§5.1 of the thesis, claim by claim</h2>\n<p>Pooled floor IoU per scene. A method "
      "<i>fails</i> below IoU " +
      Fmt("%.2f", ClaimRules{}.fail_iou) +
      "; <i>similar</i> means "
      "within " +
      Fmt("%.2f", ClaimRules{}.similar_iou) +
      "; <i>steps are obstacles</i> means at "
      "least " +
      Fmt("%.0f", 100 * ClaimRules{}.steps_obstacle) +
      " % of the step points are "
      "labelled obstacle by the combined method. The scenes are not tuned until a claim holds.</p>"
      "\n<table><tr><th class=l>scene</th><th class=l>claim (§5.1)</th><th>combined</th>"
      "<th>vdisparity</th><th>ransac</th><th>steps as obstacle</th><th class=l>verdict</th></tr>\n";
  for (const Claim& c : ThesisClaims(r)) {
    const char* css = c.verdict == Verdict::kHolds         ? "holds"
                      : c.verdict == Verdict::kDoesNotHold ? "fails"
                                                           : "na";
    out += "<tr><td class=l>" + c.scene + "</td><td class=l>" + Escape(c.claim) + "</td><td>" +
           Opt(c.combined_iou) + "</td><td>" + Opt(c.vdisparity_iou) + "</td><td>" +
           Opt(c.ransac_iou) + "</td><td>" + Opt(c.steps_obstacle_fraction) +
           "</td><td class=\"l " + css + "\">" + VerdictText(c.verdict) + "</td></tr>\n";
  }
  return out + "</table>\n";
}

double StageMs(const StageMedians& m, const std::string& row) {
  if (row == "vdisparity") return m.vdisparity_ms;
  if (row == "hough") return m.hough_ms;
  if (row == "filter") return m.filter_ms;
  if (row == "vdisparity_complete") return m.vdisparity_complete_ms;
  if (row == "ransac") return m.ransac_ms;
  if (row == "ransac_transformations") return m.ransac_transformations_ms;
  if (row == "cph") return m.cph_ms;
  return m.complete_ms;
}

std::string StageTables(const Report& r) {
  std::string out =
      "<h2>Tables 5.1 and 5.2: time per stage</h2>\n<p>Medians per frame of the combined method "
      "(milliseconds), measured in this run by the code of <code>vwc bench</code> (eval/bench.h) "
      "with " +
      std::to_string(r.run.jobs) +
      " job(s) in parallel; the phone's figures as the "
      "thesis prints them. Timing: differs from run to run.</p>\n<table><tr><th class=l>stage</th>";
  for (const SceneReport& s : r.scenes) out += "<th>" + Escape(s.scene) + "</th>";
  out += "<th>phone (Lenovo Phab 2 Pro)</th></tr>\n<tr><td class=l>valid points</td>";
  for (const SceneReport& s : r.scenes) out += "<td>" + Fmt("%.0f", s.stages.points) + "</td>";
  out += "<td>11.9k-13.6k</td></tr>\n";
  for (const PhoneFigure& f : PhoneFigures()) {
    out += "<tr><td class=l>" + std::string(f.label) + "</td>";
    for (const SceneReport& s : r.scenes)
      out += "<td>" + Fmt("%.3f", StageMs(s.stages, f.row)) + "</td>";
    out += "<td>" + std::string(f.phone) + "</td></tr>\n";
  }
  out += "<tr><td class=l>FPS (complete)</td>";
  for (const SceneReport& s : r.scenes)
    out +=
        "<td>" + Fmt("%.0f", s.stages.complete_ms > 0 ? 1000 / s.stages.complete_ms : 0) + "</td>";
  out += "<td>&asymp; 7</td></tr>\n<tr><td class=l>CPH input points (Table 5.2)</td>";
  for (const SceneReport& s : r.scenes) out += "<td>" + Fmt("%.0f", s.stages.cph_points) + "</td>";
  out += "<td>2.7k-16.4k</td></tr>\n<tr><td class=l>CPH FPS (Table 5.2)</td>";
  for (const SceneReport& s : r.scenes)
    out += "<td>" + Fmt("%.0f", s.stages.cph_ms > 0 ? 1000 / s.stages.cph_ms : 0) + "</td>";
  return out + "<td>53-105</td></tr>\n</table>\n";
}

// --- worst frames ------------------------------------------------------------------------------

std::string WorstFrames(const Report& r) {
  std::string out =
      "<h2>Worst frames</h2>\n<p>Per scene and method the frame with the lowest floor IoU: the "
      "labelled image (floor green, obstacles red, no return dark, §5.1), the v-disparity map "
      "(Hough lines grey, the accepted window's border-crossing bounds blue, the chosen line "
      "green), and the CPH seen "
      "from above with the heading up (red: the pipeline's nearest obstacle per 5&deg; sector; "
      "blue: the true one; grey rings every metre; the tactile sector shaded).</p>\n";
  for (const SceneReport& s : r.scenes) {
    out += "<h3>" + Escape(s.scene) + "</h3>\n<div class=\"frames\">\n";
    for (const MethodResult& m : s.methods) {
      if (!m.worst) continue;
      const WorstFrame& w = *m.worst;
      out += "<div class=\"frame\"><b>" + Name(m.method) + "</b>: seed " + std::to_string(w.seed) +
             ", frame " + std::to_string(w.frame) + ", IoU " + Fmt("%.3f", w.floor_iou) + "<br>\n";
      if (!w.overlay_png.empty())
        out += "<img src=\"" + Escape(w.overlay_png) + "\" alt=\"overlay\">\n";
      if (!w.vdisparity_png.empty())
        out += "<img src=\"" + Escape(w.vdisparity_png) + "\" alt=\"v-disparity\">\n";
      out += CphSvg(w) + "</div>\n";
    }
    out += "</div>\n";
  }
  return out;
}

// --- real recordings ---------------------------------------------------------------------------

std::string RealCells(const RealScore& s) {
  const Metrics m = MetricsOf(s.counts);
  return "<td>" + Opt(m.floor_iou) + "</td><td>" + Opt(m.floor_precision) + "</td><td>" +
         Opt(m.floor_recall) + "</td><td>" + Fmt("%.1f", s.counts.pipeline_ms) + "</td>";
}

std::string RealSection(const Report& r) {
  if (r.real.empty()) return "";
  std::string out =
      "<h2>Real recordings</h2>\n<p>vwc eval --real (eval/real/README.md): depth frames of other "
      "cameras, each method against the floor plane of the manifest; truth = valid points within "
      "7 cm of it. The methods run with the geometric Hough window, as for any camera without a "
      "calibration. The last row of each recording, <b>" +
      std::string(kPeerLabel) +
      "</b>, is a plain PCL RANSAC plane over the whole cloud with its normal within 15&deg; of "
      "gravity (core's RANSAC threshold and iterations): a point of comparison, not one of the "
      "device's methods. Error view: correct floor green, false floor magenta, missed floor "
      "yellow, other points grey, no return dark.</p>\n<table><tr><th class=l>recording</th>"
      "<th class=l>method</th><th>floor IoU</th><th>precision</th><th>recall</th><th>ms</th>"
      "<th class=l>plane</th></tr>\n";
  for (const RealResult& x : r.real) {
    for (std::size_t m = 0; m < r.methods.size() && m < x.methods.size(); ++m) {
      const RealScore& s = x.methods[m];
      const std::string plane = s.plane_height_m > 0
                                    ? s.verdict + ", " + Fmt("%.2f", s.plane_height_m) + " m"
                                    : s.verdict;
      out += "<tr><td class=l>" + Escape(x.recording) + "</td><td class=l>" + Name(r.methods[m]) +
             "</td>" + RealCells(s) + "<td class=l>" + Escape(plane) + "</td></tr>\n";
    }
    out += "<tr><td class=l>" + Escape(x.recording) + "</td><td class=l><i>" +
           std::string(kPeerLabel) + "</i></td>" + RealCells(x.peer) + "<td class=l></td></tr>\n";
  }
  out += "</table>\n";
  for (const RealResult& x : r.real) {
    out += "<h3>" + Escape(x.recording) + "</h3>\n<div class=\"frames\">\n";
    auto picture = [&](const std::string& name, const RealScore& s) {
      if (s.overlay_png.empty()) return;
      out += "<div class=\"frame\"><b>" + name + "</b>: IoU " + Opt(MetricsOf(s.counts).floor_iou) +
             "<br>\n<img src=\"" + Escape(s.overlay_png) +
             "\" alt=\"error view\" style=\"max-width:320px\"></div>\n";
    };
    for (std::size_t m = 0; m < r.methods.size() && m < x.methods.size(); ++m)
      picture(Name(r.methods[m]), x.methods[m]);
    picture("<i>" + std::string(kPeerLabel) + "</i>", x.peer);
    out += "</div>\n";
  }
  return out;
}

std::string Header(const Report& r) {
  std::string methods;
  for (core::Method m : r.methods) methods += (methods.empty() ? "" : ", ") + Name(m);
  return "<h1>Virtual White Cane: evaluation report</h1>\n<p>" + std::to_string(r.scenes.size()) +
         " scene(s); methods " + methods + "; " +
         (r.frames_limit > 0 ? "first " + std::to_string(r.frames_limit) + " frames"
                             : std::string("every frame")) +
         " of each scene; seed " + std::to_string(r.seed) + " (" + std::to_string(r.seeds) +
         " seed(s)). Run: " + Fmt("%.1f", r.run.wall_s) + " s wall, peak resident memory " +
         Fmt("%.0f", r.run.peak_rss_mb) + " MB, " + std::to_string(r.run.jobs) + " job(s), shard " +
         Escape(r.run.shard) + ".</p>\n";
}

std::string Protocol(const Report& r) {
  std::string out = "<h2>Protocol</h2>\n<ul>\n";
  const nlohmann::ordered_json protocol = ProtocolJson(r.protocol);
  for (const auto& [key, value] : protocol.items())
    out += "<li><b>" + key +
           "</b>: " + Escape(value.is_string() ? value.get<std::string>() : value.dump()) +
           "</li>\n";
  return out + "</ul>\n";
}

}  // namespace

std::string CphSvg(const WorstFrame& w, int size_px) {
  const double c = size_px / 2.0, range_m = 4.5, scale = (size_px / 2.0 - 8) / range_m;
  const double heading = std::isfinite(w.heading_deg) ? w.heading_deg : 270.0;
  const int bins = static_cast<int>(std::max(w.cph_m.size(), w.true_m.size()));
  const double sector_deg = bins > 0 ? 360.0 / bins : 5.0;
  // a point at angle beta and ground range r, the heading up and its right to the right
  auto at = [&](double beta_deg, double r_m) {
    const double rel = (beta_deg - heading) * kDegToRad;
    const double rr = std::min(r_m, range_m);
    return Fmt("%.1f", c + scale * rr * std::sin(rel)) + "," +
           Fmt("%.1f", c - scale * rr * std::cos(rel));
  };
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(size_px) +
                    "\" height=\"" + std::to_string(size_px) + "\" font-size=\"9\">\n";
  // the tactile sector (+-10 deg, 1 m) and the range rings
  svg += "<path d=\"M" + Fmt("%.1f", c) + "," + Fmt("%.1f", c) + " L" + at(heading - 10, 1.0) +
         " L" + at(heading + 10, 1.0) + " Z\" fill=\"#fde7c6\"/>\n";
  for (int ring = 1; ring <= 4; ++ring)
    svg += "<circle cx=\"" + Fmt("%.1f", c) + "\" cy=\"" + Fmt("%.1f", c) + "\" r=\"" +
           Fmt("%.1f", ring * scale) + "\" fill=\"none\" stroke=\"#ccc\"/><text x=\"" +
           Fmt("%.1f", c + 2) + "\" y=\"" + Fmt("%.1f", c - ring * scale - 1) + "\">" +
           std::to_string(ring) + " m</text>\n";
  // per sector: the true nearest obstacle (blue) and the CPH's (red), at the sector's centre
  auto dots = [&](const std::vector<double>& d, const char* colour, double radius) {
    std::string out;
    for (int k = 0; k < static_cast<int>(d.size()); ++k) {
      if (!std::isfinite(d[k])) continue;
      const std::string p = at(k * sector_deg + sector_deg / 2, d[k]);
      const std::size_t comma = p.find(',');
      out += "<circle cx=\"" + p.substr(0, comma) + "\" cy=\"" + p.substr(comma + 1) + "\" r=\"" +
             Fmt("%.1f", radius) + "\" fill=\"" + colour + "\"><title>sector " + std::to_string(k) +
             ": " + Fmt("%.2f", d[k]) + " m</title></circle>\n";
    }
    return out;
  };
  svg += dots(w.true_m, "#1f5fbf", 3.2) + dots(w.cph_m, "#d62728", 2.2);
  svg += "<circle cx=\"" + Fmt("%.1f", c) + "\" cy=\"" + Fmt("%.1f", c) +
         "\" r=\"3\" fill=\"#000\"/>\n";
  return svg + "</svg>\n";
}

std::string ReportHtml(const Report& r) {
  return "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>vwc eval report</title>" +
         std::string(kStyle) + "</head><body>\n" + Header(r) + SummaryTable(r) + ClaimsTable(r) +
         Charts(r) + SceneTable(r) + TimingTable(r) + HazardTable(r) + StageTables(r) +
         WorstFrames(r) + RealSection(r) + SensorValidationTables(r) + SensorAblationTable(r) +
         Protocol(r) + "<h2>Parameters</h2>\n<pre>" + Escape(r.params.dump(2)) +
         "</pre>\n</body></html>\n";
}

}  // namespace vwc::eval
