// Triangle meshes from files, for the scene format's `mesh` objects: Wavefront OBJ and PLY
// (ASCII or binary), read with VTK; polygons are split into triangles.
#pragma once

#include <filesystem>

#include "scenes/scene.h"

namespace vwc::scenes {

// Reads an .obj or .ply file into a mesh in the file's own coordinates. Throws SceneError with a
// message that starts with the file name ("PATH: what is wrong").
TriangleMesh ImportMesh(const std::filesystem::path& path);

}  // namespace vwc::scenes
