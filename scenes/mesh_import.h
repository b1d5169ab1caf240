// Triangle meshes from files, for the scene format's `mesh` objects: Wavefront OBJ and PLY
// (ASCII or binary), read with VTK; polygons are split into triangles.
#pragma once

#include <filesystem>
#include <string>

#include "scenes/scene.h"

namespace vwc::scenes {

// Reads an .obj or .ply file into a mesh in the file's own coordinates. Throws SceneError with a
// message that starts with the file name ("PATH: what is wrong").
TriangleMesh ImportMesh(const std::filesystem::path& path);

}  // namespace vwc::scenes

// The mesh module's entry point, defined in scenes/mesh_import_vtk.cpp and looked up by name at
// run time (scenes/module.h): the mesh, or false and the message. Declared once here, so that the
// module and its caller agree on its type.
extern "C" bool vwc_import_mesh(const char* path, vwc::scenes::TriangleMesh* mesh,
                                std::string* error) noexcept;
