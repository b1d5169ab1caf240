#include "sim/io/pcd_reader.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "core/input/input_limits.h"
#include "scenes/module.h"

namespace vwc::sim {

using input::kMaxPcdCount;
using input::kMaxPcdDataBytes;
using input::kMaxPcdFields;
using input::kMaxPcdFileBytes;
using input::kMaxPcdPoints;

namespace {

// The module's verdict as the exception the callers expect.
void ThrowIfFailed(PcdStatus status, const std::string& error) {
  if (status == PcdStatus::kBadInput) throw InputError(error);
  if (status == PcdStatus::kFailed) throw std::runtime_error(error);
}

[[noreturn]] void HeaderError(const std::filesystem::path& path, int line, const std::string& key,
                              const std::string& what, int column = 1) {
  throw InputError(input::Printable(path.string(), 256) + ":" + std::to_string(line) + ":" +
                   std::to_string(column) + ": " + input::Printable(key, 32) + ": " + what);
}

// The header keywords of PCD v0.7, in their required order.
const std::vector<std::string> kHeaderKeys = {"FIELDS", "SIZE",   "TYPE",   "COUNT",
                                              "WIDTH",  "HEIGHT", "POINTS", "DATA"};
// The header is short: a few hundred bytes, a line per keyword.
constexpr std::size_t kMaxHeaderBytes = 64 * 1024;

// A field's TYPE and SIZE as PCL reads them: I and U of 1, 2 or 4 bytes, F of 4 or 8.
bool KnownType(const std::string& type, std::size_t size) {
  if (type == "I" || type == "U") return size == 1 || size == 2 || size == 4;
  if (type == "F") return size == 4 || size == 8;
  return false;
}

// The header's text lines up to DATA, each with its keyword; never more than kMaxHeaderBytes.
struct HeaderLines {
  std::map<std::string, std::vector<std::string>> values;
  std::map<std::string, std::vector<int>> columns;  // 1-based column of each value
  std::map<std::string, int> lines;
  int last_line = 0;
  std::uint64_t body = 0;  // byte offset of the data
};

HeaderLines ReadHeaderLines(const std::filesystem::path& path, std::ifstream& in) {
  HeaderLines h;
  std::string line;
  std::uint64_t read = 0;
  while (h.values.count("DATA") == 0) {
    // one line, bounded: a binary file without newlines must not be read whole
    line.clear();
    char c = 0;
    while (in.get(c) && c != '\n' && read + line.size() < kMaxHeaderBytes) line.push_back(c);
    if (!in && line.empty()) HeaderError(path, h.last_line + 1, "DATA", "missing from the header");
    read += line.size() + 1;
    if (read > kMaxHeaderBytes) HeaderError(path, h.last_line + 1, "header", "longer than 64 KiB");
    ++h.last_line;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key, word;
    words >> key;
    // where a value starts on its line, for the messages
    const auto column = [&words, &line, &word] {
      const auto end = words.eof() ? line.size() : static_cast<std::size_t>(words.tellg());
      return static_cast<int>(end - word.size()) + 1;
    };
    if (key != "VERSION" && key != "VIEWPOINT" &&
        std::find(kHeaderKeys.begin(), kHeaderKeys.end(), key) == kHeaderKeys.end())
      HeaderError(path, h.last_line, key, "not a PCD header keyword");
    if (h.lines.count(key)) HeaderError(path, h.last_line, key, "given twice");
    std::vector<std::string>& v = h.values[key];
    while (words >> word)
      if (v.size() <= kMaxPcdFields) v.push_back(word), h.columns[key].push_back(column());
    h.lines[key] = h.last_line;
  }
  h.body = read;
  return h;
}

// Checks the text header before PCL sees the file (PCL's reader crashes or allocates without
// bound on broken headers): every keyword present once, the per-field lists of equal length,
// known types and sizes, counts within core/input/input_limits.h with no overflow, and enough data
// behind the header for what it declares. Throws InputError "FILE:LINE:COL: KEYWORD: what", COL
// the value's column where one value is wrong, else the keyword's.
void ValidatePcdHeader(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(input::Printable(path.string(), 256) + ": cannot be opened");
  HeaderLines h = ReadHeaderLines(path, in);
  auto& values = h.values;
  auto fail = [&](const std::string& key, const std::string& what) {
    HeaderError(path, h.lines.count(key) ? h.lines[key] : h.last_line, key, what);
  };
  for (const std::string& key : kHeaderKeys)
    if (values.count(key) == 0) fail(key, "missing from the header");
  const std::size_t fields = values["FIELDS"].size();
  if (fields == 0 || fields > kMaxPcdFields)
    fail("FIELDS", "expected 1 to " + std::to_string(kMaxPcdFields) + " fields");
  for (const char* key : {"SIZE", "TYPE", "COUNT"})
    if (values[key].size() != fields)
      fail(key, std::to_string(values[key].size()) + " entries for " + std::to_string(fields) +
                    " fields");
  for (const char* key : {"WIDTH", "HEIGHT", "POINTS", "DATA"})
    if (values[key].size() != 1) fail(key, "expected one value");
  // the value of `key` at `index`, a whole number in [min, max]
  auto number = [&](const std::string& key, std::size_t index, std::int64_t min, std::int64_t max) {
    try {
      return static_cast<std::uint64_t>(input::ParseInteger(values[key][index], key, min, max));
    } catch (const InputError& e) {
      const std::string what = e.what();
      HeaderError(path, h.lines[key], key, what.substr(key.size() + 2), h.columns[key][index]);
    }
  };
  // the bytes of one point: every field's size times its count (bounded, no overflow)
  std::uint64_t point_bytes = 0;
  for (std::size_t f = 0; f < fields; ++f) {
    const std::uint64_t size = number("SIZE", f, 1, 8);
    if (!KnownType(values["TYPE"][f], size))
      HeaderError(path, h.lines["TYPE"], "TYPE",
                  "field " + input::Printable(values["FIELDS"][f], 32) + ": TYPE '" +
                      input::Printable(values["TYPE"][f], 8) + "' of SIZE " + std::to_string(size) +
                      " (expected I or U of 1, 2 or 4 bytes, F of 4 or 8)",
                  h.columns["TYPE"][f]);
    point_bytes += size * number("COUNT", f, 1, kMaxPcdCount);
  }
  // the points: WIDTH x HEIGHT, each bounded first so that the product cannot wrap
  const auto max_points = static_cast<std::int64_t>(kMaxPcdPoints);
  const std::uint64_t width = number("WIDTH", 0, 0, max_points);
  const std::uint64_t height = number("HEIGHT", 0, 0, max_points);
  const std::uint64_t points = number("POINTS", 0, 0, max_points);
  if (width * height != points) fail("POINTS", "WIDTH x HEIGHT is not the number of points");
  const std::uint64_t data_bytes = points * point_bytes;
  if (data_bytes > kMaxPcdDataBytes)
    fail("POINTS", std::to_string(data_bytes) + " bytes of points, more than the limit of " +
                       std::to_string(kMaxPcdDataBytes));
  const std::string data = values["DATA"][0];
  if (data != "ascii" && data != "binary" && data != "binary_compressed")
    fail("DATA", "'" + input::Printable(data, 24) + "' is not ascii, binary or binary_compressed");
  // what follows the header must hold the points
  in.clear();
  in.seekg(0, std::ios::end);
  const auto file_bytes = static_cast<std::uint64_t>(in.tellg());
  const std::uint64_t body = file_bytes > h.body ? file_bytes - h.body : 0;
  const std::string short_body = "the file ends before its " + std::to_string(points) + " points";
  if (data == "binary" && body < data_bytes) fail("DATA", short_body);
  // ascii: at least a digit and a separator per value
  std::uint64_t values_per_point = 0;
  for (std::size_t f = 0; f < fields; ++f) values_per_point += number("COUNT", f, 1, kMaxPcdCount);
  if (data == "ascii" && points > 0 && body + 1 < 2 * points * values_per_point)
    fail("DATA", short_body);
  if (data == "binary_compressed") {
    // two sizes, then the LZF bytes: the unpacked size must be the points', the packed ones there
    std::uint32_t sizes[2] = {0, 0};
    in.seekg(static_cast<std::streamoff>(h.body));
    if (body < 8 || !in.read(reinterpret_cast<char*>(sizes), sizeof(sizes)))
      fail("DATA", "the file ends before the compressed sizes");
    if (sizes[1] != data_bytes || data_bytes == 0)
      fail("DATA", "compressed body unpacks to " + std::to_string(sizes[1]) + " bytes, the " +
                       std::to_string(points) + " points take " + std::to_string(data_bytes));
    if (sizes[0] == 0 || sizes[0] > body - 8)
      fail("DATA", "compressed body of " + std::to_string(sizes[0]) + " bytes, the file holds " +
                       std::to_string(body - 8));
  }
}

}  // namespace

namespace {

// A regular file within kMaxPcdFileBytes. Throws InputError "FILE: what is wrong".
void CheckPcdFile(const std::filesystem::path& path) {
  const std::string name = input::Printable(path.string(), 256);
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) throw InputError(name + ": no such file");
  if (!std::filesystem::is_regular_file(st)) throw InputError(name + ": not a regular file");
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec || bytes > kMaxPcdFileBytes)
    throw InputError(name + ": larger than the limit of " + std::to_string(kMaxPcdFileBytes) +
                     " bytes");
}

}  // namespace

PcdData ReadPcd(const std::filesystem::path& path) {
  CheckPcdFile(path);
  ValidatePcdHeader(path);
  // then PCL's reader, in the module vwc_pcd_pcl (sim/io/pcd_pcl.cpp)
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
  CheckPcdFile(input);
  ValidatePcdHeader(input);
  // PCL's reader and writer, in the module vwc_pcd_pcl (sim/io/pcd_pcl.cpp)
  static const auto write = scenes::ModuleFunction<decltype(&vwc_write_labelled_pcd)>(
      "vwc_pcd_pcl", "vwc_write_labelled_pcd");
  std::string error;
  ThrowIfFailed(write(input.c_str(), &labels, out.c_str(), &error), error);
}

}  // namespace vwc::sim
