// PCL's side of PCD reading, built as the module vwc_pcd_pcl (scenes/module.h): only a process
// that reads a PCD loads PCL's io library (and VTK, OpenNI and boost with it). The header has
// been checked by sim/io/pcd_reader.cpp before a file comes here.
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include <cstring>
#include <string>

#include "sim/io/pcd_reader.h"

namespace vwc::sim {

namespace {

// One scalar of type T at `data` (any alignment) as float.
template <typename T>
float As(const std::uint8_t* data) {
  T v;
  std::memcpy(&v, data, sizeof(T));
  return static_cast<float>(v);
}

// One scalar of a PCL field at `data` as float.
float ReadScalar(const std::uint8_t* data, std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8:
      return As<std::int8_t>(data);
    case pcl::PCLPointField::UINT8:
      return As<std::uint8_t>(data);
    case pcl::PCLPointField::INT16:
      return As<std::int16_t>(data);
    case pcl::PCLPointField::UINT16:
      return As<std::uint16_t>(data);
    case pcl::PCLPointField::INT32:
      return As<std::int32_t>(data);
    case pcl::PCLPointField::UINT32:
      return As<std::uint32_t>(data);
    case pcl::PCLPointField::FLOAT32:
      return As<float>(data);
    case pcl::PCLPointField::FLOAT64:
      return As<double>(data);
    default:  // sim/io/pcd_reader.cpp lets no other type through
      throw InputError("a PCD field of an unknown TYPE");
  }
}

PcdData ReadWithPcl(const std::filesystem::path& path) {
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

void WriteLabelledWithPcl(const std::filesystem::path& input,
                          const std::vector<std::uint8_t>& labels,
                          const std::filesystem::path& out) {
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

// Runs `work`; its exception becomes a status and a message (none crosses the module's edge).
template <typename Work>
PcdStatus Guarded(Work&& work, std::string* error) noexcept {
  try {
    work();
    return PcdStatus::kOk;
  } catch (const InputError& e) {
    *error = e.what();
    return PcdStatus::kBadInput;
  } catch (const std::exception& e) {
    *error = e.what();
    return PcdStatus::kFailed;
  }
}

}  // namespace

}  // namespace vwc::sim

// The module's entry points (declared in sim/io/pcd_reader.h).
extern "C" __attribute__((visibility("default"))) vwc::sim::PcdStatus vwc_read_pcd(
    const char* path, vwc::sim::PcdData* out, std::string* error) noexcept {
  return vwc::sim::Guarded([&] { *out = vwc::sim::ReadWithPcl(path); }, error);
}

extern "C" __attribute__((visibility("default"))) vwc::sim::PcdStatus vwc_write_labelled_pcd(
    const char* input, const std::vector<std::uint8_t>* labels, const char* out,
    std::string* error) noexcept {
  return vwc::sim::Guarded([&] { vwc::sim::WriteLabelledWithPcl(input, *labels, out); }, error);
}
