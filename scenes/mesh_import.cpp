#include "scenes/mesh_import.h"

#include <string>

#include "scenes/module.h"
#include "scenes/scene_file.h"

namespace vwc::scenes {

TriangleMesh ImportMesh(const std::filesystem::path& path) {
  // VTK's readers, in the module vwc_mesh_vtk (scenes/mesh_import_vtk.cpp)
  static const auto import_mesh =
      ModuleFunction<decltype(&vwc_import_mesh)>("vwc_mesh_vtk", "vwc_import_mesh");
  TriangleMesh mesh;
  std::string error;
  if (!import_mesh(path.c_str(), &mesh, &error)) throw SceneError(error);
  return mesh;
}

}  // namespace vwc::scenes
