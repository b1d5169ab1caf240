#include "eval/params_file.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string_view>
#include <vector>

#include "core/parameters.h"
#include "renderer/param_yaml.h"

#include "core/input/input_checks.h"
#include "core/input/input_limits.h"
#include "scenes/scene_file.h"
#include "scenes/yaml_reader.h"

namespace vwc::eval {

namespace {

using scenes::YamlNode;

// A params file holds the open parameters only (core::ParamInfo::file).
bool Open(const core::ParamInfo& info) { return info.file; }

// The sections of a params file: the groups of the open parameters, in the registry's order.
std::vector<std::string> Sections() {
  std::vector<std::string> sections;
  for (const core::Param<core::PipelineParams>& p : core::PipelineParamTable()) {
    const std::string group = p.info.name.substr(0, p.info.name.find('.'));
    if (Open(p.info) && std::find(sections.begin(), sections.end(), group) == sections.end())
      sections.push_back(group);
  }
  return sections;
}

core::PipelineParams Read(const YamlNode& root, core::PipelineParams p) {
  const std::vector<std::string> sections = Sections();
  if (!root.IsMap()) {
    std::string listed;
    for (const std::string& s : sections) listed += (listed.empty() ? "" : ", ") + s;
    root.Fail("expected a map of " + listed);
  }
  root.AllowKeys(std::vector<std::string_view>(sections.begin(), sections.end()));
  for (const std::string& section : sections)
    if (const auto n = root.Optional(section))
      renderer::ReadMap(*n, core::PipelineParamTable(), section + ".", Open, p);
  // Canny's hysteresis needs the low threshold at most the high one
  if (const auto n = root.Optional("line"); n && p.ground.line.canny_low > p.ground.line.canny_high)
    n->Fail("canny_low is above canny_high");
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

core::PipelineParams ApplyParamSettings(const std::vector<std::string>& settings,
                                        core::PipelineParams base) {
  for (const std::string& setting : settings) {
    // NAME=VALUE, NAME an open parameter of the registry
    const std::size_t eq = setting.find('=');
    const std::string name = setting.substr(0, eq);
    const auto* p = core::FindParam(core::PipelineParamTable(), name);
    auto fail = [&name](const std::string& what) {
      throw input::InputError("--set: " + input::Printable(name) + ": " + what);
    };
    if (eq == std::string::npos) fail("expected NAME=VALUE");
    if (!p) fail("unknown parameter (vwc params lists them)");
    if (!Open(p->info)) fail("not an open parameter (a thesis constant, issue 11 §1)");
    double value = 0;
    if (const std::string why = core::ParseValue(p->info, setting.substr(eq + 1), value);
        !why.empty())
      fail(why);
    p->set(base, value);
  }
  return base;
}

std::string PipelineParamsYaml(const core::PipelineParams& params, const std::string& header) {
  std::string out = header;
  // each section, then its parameters, each value in the fewest digits that read back to it
  for (const std::string& section : Sections()) {
    out += section + ":\n";
    for (const core::Param<core::PipelineParams>& p : core::PipelineParamTable())
      if (Open(p.info) && p.info.name.starts_with(section + "."))
        out += "  " + p.info.name.substr(section.size() + 1) + ": " +
               core::FormatValue(p.info, p.get(params)) + "\n";
  }
  return out;
}

}  // namespace vwc::eval
