#include "eval/params_file.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "core/input/input_checks.h"
#include "core/input/input_limits.h"
#include "scenes/scene_file.h"
#include "scenes/yaml_reader.h"

namespace vwc::eval {

namespace {

using scenes::Bounds;
using scenes::YamlNode;

void ReadLine(const YamlNode& n, core::LineSearchParams& p) {
  n.AllowKeys({"scaling", "canny_low", "canny_high", "hough_votes_per_row", "hough_rho_px",
               "hough_theta_deg", "border_tolerance_bins"});
  if (const auto s = n.Optional("scaling"))
    p.scaling = *core::CountScalingFromName(s->AsChoice({"raw", "log"}));
  // Canny's thresholds on the 8-bit image's Sobel gradient (L1 norm, at most 8 x 255)
  p.canny_low = n.Double("canny_low", p.canny_low, Bounds::Between(0, 2040));
  p.canny_high = n.Double("canny_high", p.canny_high, Bounds::Between(0, 2040));
  p.hough_votes_per_row =
      n.Double("hough_votes_per_row", p.hough_votes_per_row, Bounds::Between(0, 1));
  p.hough_rho_px = n.Double("hough_rho_px", p.hough_rho_px, Bounds::Between(0.1, 16));
  p.hough_theta_deg = n.Double("hough_theta_deg", p.hough_theta_deg, Bounds::Between(0.05, 5));
  p.border_tolerance_bins =
      n.Double("border_tolerance_bins", p.border_tolerance_bins, Bounds::Between(0, 64));
  if (p.canny_low > p.canny_high) n.Fail("canny_low is above canny_high");
}

void ReadMask(const YamlNode& n, core::MaskParams& p) {
  n.AllowKeys({"half_width_bins", "all_accepted_lines"});
  p.half_width_bins = n.Int("half_width_bins", p.half_width_bins, Bounds::Between(0, 64));
  p.all_accepted_lines = n.Bool("all_accepted_lines", p.all_accepted_lines);
}

void ReadRansac(const YamlNode& n, core::RansacParams& p) {
  n.AllowKeys({"distance_threshold_m", "max_iterations", "max_points", "y_filter_m"});
  p.distance_threshold_m =
      n.Double("distance_threshold_m", p.distance_threshold_m, Bounds::Between(0.001, 0.5));
  p.max_iterations = n.Int("max_iterations", p.max_iterations, Bounds::Between(1, 100000));
  p.max_points = n.Int("max_points", p.max_points, Bounds::Between(3, 10000000));
  // the device frame's y is up: the filter lies below the device
  p.y_filter_m = n.Double("y_filter_m", p.y_filter_m, Bounds::Between(-3, 0));
}

void ReadCph(const YamlNode& n, core::PolarHistogramParams& p) {
  n.AllowKeys({"min_count"});
  p.min_count = n.Int("min_count", p.min_count, Bounds::Between(1, 10000));
}

core::PipelineParams Read(const YamlNode& root, core::PipelineParams p) {
  if (!root.IsMap()) root.Fail("expected a map of line, mask, ransac and cph");
  root.AllowKeys({"line", "mask", "ransac", "cph"});
  if (const auto n = root.Optional("line")) ReadLine(*n, p.ground.line);
  if (const auto n = root.Optional("mask")) ReadMask(*n, p.ground.mask);
  if (const auto n = root.Optional("ransac")) ReadRansac(*n, p.ground.ransac);
  if (const auto n = root.Optional("cph")) ReadCph(*n, p.cph);
  return p;
}

}  // namespace

core::PipelineParams LoadPipelineParams(const std::filesystem::path& path,
                                        core::PipelineParams base) {
  const YamlNode root = YamlNode::Load(path);
  core::PipelineParams params = Read(root, std::move(base));
  CheckSearchRecord(input::ReadBoundedFile(path, input::kMaxTextFileBytes), path);
  return params;
}

namespace {

constexpr std::string_view kRecordPrefix = "# search record: ";
constexpr std::string_view kHashPrefix = ", FNV-1a 64 ";

std::string Fnv1a64Hex(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;  // the FNV-1a 64 offset basis
  for (const char c : bytes) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

}  // namespace

std::string SearchRecordLine(const std::string& record_name, std::string_view record_bytes) {
  return std::string(kRecordPrefix) + record_name + std::string(kHashPrefix) +
         Fnv1a64Hex(record_bytes) + "\n";
}

void CheckSearchRecord(const std::string& text, const std::filesystem::path& path) {
  // the header line, if the set has one: its record's name (a plain file name) and hash
  std::size_t start = 0;
  int line = 1;
  for (; start < text.size() && text.compare(start, kRecordPrefix.size(), kRecordPrefix) != 0;
       ++line) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) return;
    start = end + 1;
  }
  if (start >= text.size()) return;
  const std::size_t end = std::min(text.find('\n', start), text.size());
  const std::string entry =
      text.substr(start + kRecordPrefix.size(), end - start - kRecordPrefix.size());
  const std::size_t comma = entry.rfind(kHashPrefix);
  if (comma == std::string::npos) return;
  const std::string name = entry.substr(0, comma), hash = entry.substr(comma + kHashPrefix.size());
  if (!input::FileNameProblem(name, input::kMaxFileNameChars).empty()) return;
  // the record beside the set, if it is there, must be the one the set names
  const std::filesystem::path record = path.parent_path() / name;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(record, ec)) return;
  const std::string actual = Fnv1a64Hex(input::ReadBoundedFile(record, input::kMaxTextFileBytes));
  if (actual != hash)
    throw scenes::SceneError(scenes::ErrorMessage(
        path, line, 1, "search record",
        name + " beside it has FNV-1a 64 " + actual + ", not the " + input::Printable(hash) +
            " this set names: the set and the record are of two searches"));
}

core::PipelineParams ParsePipelineParams(const std::string& text,
                                         const std::filesystem::path& file_name,
                                         core::PipelineParams base) {
  return Read(YamlNode::Parse(text, file_name), std::move(base));
}

std::string PipelineParamsYaml(const core::PipelineParams& params, const std::string& header) {
  const core::GroundDetectionParams& g = params.ground;
  std::ostringstream out;
  out << std::setprecision(9) << header;
  out << "line:\n"
      << "  scaling: " << core::CountScalingName(g.line.scaling) << "\n"
      << "  canny_low: " << g.line.canny_low << "\n"
      << "  canny_high: " << g.line.canny_high << "\n"
      << "  hough_votes_per_row: " << g.line.hough_votes_per_row << "\n"
      << "  hough_rho_px: " << g.line.hough_rho_px << "\n"
      << "  hough_theta_deg: " << g.line.hough_theta_deg << "\n"
      << "  border_tolerance_bins: " << g.line.border_tolerance_bins << "\n"
      << "mask:\n"
      << "  half_width_bins: " << g.mask.half_width_bins << "\n"
      << "  all_accepted_lines: " << (g.mask.all_accepted_lines ? "true" : "false") << "\n"
      << "ransac:\n"
      << "  distance_threshold_m: " << g.ransac.distance_threshold_m << "\n"
      << "  max_iterations: " << g.ransac.max_iterations << "\n"
      << "  max_points: " << g.ransac.max_points << "\n"
      << "  y_filter_m: " << g.ransac.y_filter_m << "\n"
      << "cph:\n"
      << "  min_count: " << params.cph.min_count << "\n";
  return out.str();
}

}  // namespace vwc::eval
