#include "sim/pcd_reader.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

namespace vwc::sim {

namespace {

// One scalar of a PCL field at `data` as float.
float ReadScalar(const std::uint8_t* data, std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8: { std::int8_t v; std::memcpy(&v, data, 1); return v; }
    case pcl::PCLPointField::UINT8: { std::uint8_t v; std::memcpy(&v, data, 1); return v; }
    case pcl::PCLPointField::INT16: { std::int16_t v; std::memcpy(&v, data, 2); return v; }
    case pcl::PCLPointField::UINT16: { std::uint16_t v; std::memcpy(&v, data, 2); return v; }
    case pcl::PCLPointField::INT32: { std::int32_t v; std::memcpy(&v, data, 4); return static_cast<float>(v); }
    case pcl::PCLPointField::UINT32: { std::uint32_t v; std::memcpy(&v, data, 4); return static_cast<float>(v); }
    case pcl::PCLPointField::FLOAT32: { float v; std::memcpy(&v, data, 4); return v; }
    case pcl::PCLPointField::FLOAT64: { double v; std::memcpy(&v, data, 8); return static_cast<float>(v); }
    default: return 0.0f;
  }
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
      fail(lines[key], key, std::to_string(values[key].size()) + " entries for " +
                                std::to_string(fields) + " fields");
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
  if (!std::filesystem::is_regular_file(path))
    throw InputError(path.string() + ": no such file");
  ValidatePcdHeader(path);
  // PCL prints its own complaints; ours is the one message the user sees
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  pcl::PCLPointCloud2 cloud;
  pcl::PCDReader reader;
  if (reader.read(path.string(), cloud) < 0)
    throw InputError(path.string() + ": not a readable PCD file (bad header or truncated data)");
  PcdData out;
  out.width = cloud.width;
  out.height = cloud.height;
  out.points = static_cast<std::size_t>(cloud.width) * cloud.height;
  if (cloud.data.size() < out.points * cloud.point_step)
    throw InputError(path.string() + ": data shorter than its header says");
  // every scalar field (COUNT 1) becomes a column
  for (const pcl::PCLPointField& f : cloud.fields) {
    if (f.count != 1 || f.name == "_") continue;
    std::vector<float>& column = out.columns[f.name];
    column.resize(out.points);
    for (std::size_t i = 0; i < out.points; ++i)
      column[i] = ReadScalar(cloud.data.data() + i * cloud.point_step + f.offset, f.datatype);
  }
  return out;
}

}  // namespace vwc::sim

namespace vwc::sim {

void WriteLabelledPcd(const std::filesystem::path& input, const std::vector<std::uint8_t>& labels,
                      const std::filesystem::path& out) {
  ValidatePcdHeader(input);
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  pcl::PCLPointCloud2 in;
  if (pcl::PCDReader().read(input.string(), in) < 0)
    throw InputError(input.string() + ": not a readable PCD file");
  const std::size_t n = static_cast<std::size_t>(in.width) * in.height;
  if (labels.size() != n) throw InputError(input.string() + ": label count differs from points");
  // the same fields, then the label, one byte more per point
  pcl::PCLPointCloud2 labelled = in;
  pcl::PCLPointField field;
  field.name = "label";
  field.offset = in.point_step;
  field.datatype = pcl::PCLPointField::UINT8;
  field.count = 1;
  labelled.fields.push_back(field);
  labelled.point_step = in.point_step + 1;
  labelled.row_step = labelled.point_step * in.width;
  labelled.data.resize(n * labelled.point_step);
  for (std::size_t i = 0; i < n; ++i) {
    std::memcpy(labelled.data.data() + i * labelled.point_step, in.data.data() + i * in.point_step,
                in.point_step);
    labelled.data[i * labelled.point_step + in.point_step] = labels[i];
  }
  if (pcl::PCDWriter().writeBinary(out.string(), labelled) < 0)
    throw std::runtime_error(out.string() + ": cannot write");
}

}  // namespace vwc::sim
