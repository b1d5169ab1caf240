// The VTK side of mesh import, built as the module vwc_mesh_vtk (scenes/module.h): only a process
// that reads a mesh loads VTK.
#include <vtkAlgorithm.h>
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkOBJReader.h>
#include <vtkPLYReader.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkTriangleFilter.h>

#include <algorithm>
#include <cctype>
#include <string>

#include "scenes/mesh_import.h"
#include "scenes/scene.h"
#include "scenes/scene_file.h"

namespace vwc::scenes {

namespace {

// Collects VTK's error messages instead of letting them go to the console.
struct ErrorLog {
  std::string message;

  static void OnError(vtkObject*, unsigned long, void* client_data, void* call_data) {
    auto* log = static_cast<ErrorLog*>(client_data);
    if (!log->message.empty() || call_data == nullptr) return;
    // keep only VTK's own words, after "vtkOBJReader (0x...): ", on one line
    std::string text = static_cast<const char*>(call_data);
    const std::size_t at = text.rfind("): ");
    if (at != std::string::npos) text = text.substr(at + 3);
    std::replace(text.begin(), text.end(), '\n', ' ');
    while (!text.empty() && text.back() == ' ') text.pop_back();
    log->message = text;
  }
  void Watch(vtkObject* object) {
    vtkNew<vtkCallbackCommand> callback;
    callback->SetCallback(&ErrorLog::OnError);
    callback->SetClientData(this);
    object->AddObserver(vtkCommand::ErrorEvent, callback);
    object->AddObserver(vtkCommand::WarningEvent, callback);
  }
};

[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& what) {
  throw SceneError(path.string() + ": " + what);
}

// The reader for the file's extension.
vtkSmartPointer<vtkAlgorithm> MakeReader(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".obj") {
    auto reader = vtkSmartPointer<vtkOBJReader>::New();
    reader->SetFileName(path.string().c_str());
    return reader;
  }
  if (ext == ".ply") {
    auto reader = vtkSmartPointer<vtkPLYReader>::New();
    reader->SetFileName(path.string().c_str());
    return reader;
  }
  Fail(path, "unsupported mesh format '" + ext + "' (expected .obj or .ply)");
}

// Copies VTK's triangles into a TriangleMesh, keeping their winding.
TriangleMesh ToMesh(vtkPolyData* poly) {
  TriangleMesh mesh;
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    const double* p = poly->GetPoint(i);
    mesh.vertices.emplace_back(static_cast<float>(p[0]), static_cast<float>(p[1]),
                               static_cast<float>(p[2]));
  }
  vtkCellArray* polys = poly->GetPolys();
  vtkNew<vtkIdList> ids;
  for (polys->InitTraversal(); polys->GetNextCell(ids);)
    if (ids->GetNumberOfIds() == 3)
      mesh.triangles.emplace_back(static_cast<int>(ids->GetId(0)), static_cast<int>(ids->GetId(1)),
                                  static_cast<int>(ids->GetId(2)));
  return mesh;
}

// An .obj or .ply file as a mesh in its own coordinates; throws SceneError "PATH: what is wrong".
TriangleMesh ImportMeshWithVtk(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) Fail(path, "mesh file not found");
  // read, then split polygons (and strips) into triangles
  vtkSmartPointer<vtkAlgorithm> reader = MakeReader(path);
  vtkNew<vtkTriangleFilter> triangles;
  triangles->SetInputConnection(reader->GetOutputPort());
  triangles->PassVertsOff();
  triangles->PassLinesOff();
  ErrorLog log;
  log.Watch(reader);
  log.Watch(triangles);
  triangles->Update();
  if (!log.message.empty()) Fail(path, "cannot read the mesh: " + log.message);
  TriangleMesh mesh = ToMesh(triangles->GetOutput());
  if (mesh.triangles.empty()) Fail(path, "the file holds no triangles");
  return mesh;
}

}  // namespace

}  // namespace vwc::scenes

// The module's entry point (declared in scenes/mesh_import.h).
extern "C" __attribute__((visibility("default"))) bool vwc_import_mesh(
    const char* path, vwc::scenes::TriangleMesh* mesh, std::string* error) noexcept {
  try {
    *mesh = vwc::scenes::ImportMeshWithVtk(path);
    return true;
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
}
