#include "sim/pcd_reader.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "scenes/module.h"

namespace vwc::sim {

namespace {

// The module's verdict as the exception the callers expect.
void ThrowIfFailed(PcdStatus status, const std::string& error) {
  if (status == PcdStatus::kBadInput) throw InputError(error);
  if (status == PcdStatus::kFailed) throw std::runtime_error(error);
}

[[noreturn]] void HeaderError(const std::filesystem::path& path, int line, const std::string& key,
                              const std::string& what) {
  throw InputError(path.string() + ":" + std::to_string(line) + ": " + key + ": " + what);
}

// The header keywords of PCD v0.7, in their required order.
const std::vector<std::string> kHeaderKeys = {"FIELDS", "SIZE",   "TYPE",   "COUNT",
                                              "WIDTH",  "HEIGHT", "POINTS", "DATA"};

// Checks the text header before PCL sees the file (PCL's reader crashes on some broken headers):
// every keyword present, the per-field lists of equal length, sizes and counts sane, and enough
// data behind a binary header. Throws InputError "FILE:LINE: KEYWORD: what is wrong".
void ValidatePcdHeader(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::map<std::string, std::vector<std::string>> values;
  std::map<std::string, int> lines;
  std::string line;
  int n = 0;
  auto fail = [&](int at, const std::string& key, const std::string& what) {
    HeaderError(path, at, key, what);
  };
  while (values.count("DATA") == 0 && std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key, word;
    words >> key;
    if (key != "VERSION" && key != "VIEWPOINT" &&
        std::find(kHeaderKeys.begin(), kHeaderKeys.end(), key) == kHeaderKeys.end())
      fail(n, key.substr(0, 32), "not a PCD header keyword");
    while (words >> word) values[key].push_back(word);
    lines[key] = n;
  }
  for (const std::string& key : kHeaderKeys)
    if (values.count(key) == 0) fail(n, key, "missing from the header");
  const std::size_t fields = values["FIELDS"].size();
  for (const char* key : {"SIZE", "TYPE", "COUNT"})
    if (values[key].size() != fields)
      fail(lines[key], key,
           std::to_string(values[key].size()) + " entries for " + std::to_string(fields) +
               " fields");
  auto number = [&](const std::string& key, const std::string& text) {
    try {
      std::size_t used = 0;
      const long v = std::stol(text, &used);
      if (used == text.size() && v >= 0) return static_cast<std::size_t>(v);
    } catch (const std::exception&) {
    }
    HeaderError(path, lines[key], key, "'" + text + "' is not a non-negative integer");
  };
  std::size_t point_bytes = 0;
  for (std::size_t f = 0; f < fields; ++f) {
    const std::size_t size = number("SIZE", values["SIZE"][f]);
    if (size != 1 && size != 2 && size != 4 && size != 8)
      fail(lines["SIZE"], "SIZE", "field size must be 1, 2, 4 or 8");
    point_bytes += size * number("COUNT", values["COUNT"][f]);
  }
  const std::size_t width = number("WIDTH", values["WIDTH"].at(0));
  const std::size_t height = number("HEIGHT", values["HEIGHT"].at(0));
  const std::size_t points = number("POINTS", values["POINTS"].at(0));
  if (width * height != points)
    fail(lines["POINTS"], "POINTS", "WIDTH x HEIGHT is not the number of points");
  const std::string data = values["DATA"].at(0);
  if (data != "ascii" && data != "binary" && data != "binary_compressed")
    fail(lines["DATA"], "DATA", "'" + data + "' is not ascii, binary or binary_compressed");
  if (data == "binary") {
    const std::streamoff body = static_cast<std::streamoff>(in.tellg());
    in.seekg(0, std::ios::end);
    if (static_cast<std::size_t>(in.tellg() - body) < points * point_bytes)
      fail(lines["DATA"], "DATA", "the file ends before its " + std::to_string(points) + " points");
  }
}

}  // namespace

PcdData ReadPcd(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path.string() + ": no such file");
  ValidatePcdHeader(path);
  // then PCL's reader, in the module vwc_pcd_pcl (sim/pcd_pcl.cpp)
  static const auto read =
      scenes::ModuleFunction<decltype(&vwc_read_pcd)>("vwc_pcd_pcl", "vwc_read_pcd");
  PcdData out;
  std::string error;
  ThrowIfFailed(read(path.c_str(), &out, &error), error);
  return out;
}

}  // namespace vwc::sim

namespace vwc::sim {

void WriteLabelledPcd(const std::filesystem::path& input, const std::vector<std::uint8_t>& labels,
                      const std::filesystem::path& out) {
  ValidatePcdHeader(input);
  // PCL's reader and writer, in the module vwc_pcd_pcl (sim/pcd_pcl.cpp)
  static const auto write = scenes::ModuleFunction<decltype(&vwc_write_labelled_pcd)>(
      "vwc_pcd_pcl", "vwc_write_labelled_pcd");
  std::string error;
  ThrowIfFailed(write(input.c_str(), &labels, out.c_str(), &error), error);
}

}  // namespace vwc::sim
