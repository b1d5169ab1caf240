#include "sim/pcd_reader.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include <cstring>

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

}  // namespace

PcdData ReadPcd(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path))
    throw InputError(path.string() + ": no such file");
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
