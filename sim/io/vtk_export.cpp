#include "sim/io/vtk_export.h"

#include <sstream>
#include <stdexcept>

#include "core/frames.h"
#include "scenes/module.h"

namespace vwc::sim {

namespace {

constexpr const char* kModule = "vwc_vtk_io";

// The module's entry points (sim/io/vtk_export_vtk.cpp); each returns an empty string on success,
// else the reason.
using WriteCloudFn = const char* (*)(const char* path, const float* xyz, std::size_t n,
                                     const std::uint8_t* labels, const std::uint8_t* truth);
using ReadCloudFn = const char* (*)(const char* path, VtkCloud* out);
using WriteMeshFn = const char* (*)(const char* path, const float* xyz, std::size_t vertices,
                                    const int* triangles, std::size_t count,
                                    const std::uint16_t* object_id, const std::uint8_t* semantic);

void Check(const char* error, const std::filesystem::path& path) {
  if (error != nullptr && *error != '\0')
    throw std::runtime_error(path.string() + ": " + std::string(error));
}

}  // namespace

std::vector<Eigen::Vector3f> WorldPoints(const core::SensorFrame& frame) {
  const Eigen::Matrix3d R =
      frame.T_world_device.topLeftCorner<3, 3>() * core::RotationDeviceCamera();
  const Eigen::Vector3d t = frame.T_world_device.topRightCorner<3, 1>();
  std::vector<Eigen::Vector3f> out;
  out.reserve(frame.points.size());
  for (const core::PointXYZC& p : frame.points)
    out.push_back((R * Eigen::Vector3d(p.x_m, p.y_m, p.z_m) + t).cast<float>());
  return out;
}

void WriteCloudVtp(const std::filesystem::path& path, const VtkCloud& cloud) {
  if (cloud.labels.size() != cloud.points_world.size() ||
      (!cloud.truth.empty() && cloud.truth.size() != cloud.points_world.size()))
    throw std::invalid_argument("WriteCloudVtp: one label (and truth) per point");
  const auto write = scenes::ModuleFunction<WriteCloudFn>(kModule, "vwc_write_cloud_vtp");
  Check(write(path.c_str(), cloud.points_world.empty() ? nullptr : cloud.points_world[0].data(),
              cloud.points_world.size(), cloud.labels.data(),
              cloud.truth.empty() ? nullptr : cloud.truth.data()),
        path);
}

VtkCloud ReadCloudVtp(const std::filesystem::path& path) {
  VtkCloud out;
  Check(scenes::ModuleFunction<ReadCloudFn>(kModule, "vwc_read_cloud_vtp")(path.c_str(), &out),
        path);
  return out;
}

void WriteSceneVtp(const std::filesystem::path& path, const scenes::Scene& scene) {
  // the static meshes (moving bodies have no single place) in one triangle list
  std::vector<float> xyz;
  std::vector<int> triangles;
  std::vector<std::uint16_t> object_id;
  std::vector<std::uint8_t> semantic;
  for (const scenes::SceneObject& o : scene.objects) {
    if (!o.motion.IsStatic()) continue;
    const int base = static_cast<int>(xyz.size() / 3);
    for (const Eigen::Vector3f& v : o.mesh.vertices) xyz.insert(xyz.end(), {v.x(), v.y(), v.z()});
    for (const Eigen::Vector3i& t : o.mesh.triangles) {
      triangles.insert(triangles.end(), {base + t.x(), base + t.y(), base + t.z()});
      object_id.push_back(o.id);
      semantic.push_back(static_cast<std::uint8_t>(o.semantic));
    }
  }
  const auto write = scenes::ModuleFunction<WriteMeshFn>(kModule, "vwc_write_mesh_vtp");
  Check(write(path.c_str(), xyz.data(), xyz.size() / 3, triangles.data(), object_id.size(),
              object_id.data(), semantic.data()),
        path);
}

std::string PvdText(const std::vector<PvdEntry>& entries) {
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "  <Collection>\n";
  for (const PvdEntry& e : entries)
    s << "    <DataSet timestep=\"" << e.time_s << "\" group=\"\" part=\"" << e.part << "\" file=\""
      << e.file << "\"/>\n";
  s << "  </Collection>\n</VTKFile>\n";
  return s.str();
}

}  // namespace vwc::sim
