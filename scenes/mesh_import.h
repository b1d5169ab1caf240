// Triangle meshes from files, for the scene format's `mesh` objects: Wavefront OBJ and PLY
// (ascii or binary, either byte order), read by our own checked readers (VTK's crashed on broken
// files, issue 13); polygons are split into triangle fans. Every vertex must be finite and every
// index in range; the limits are core/input/input_limits.h.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "scenes/scene.h"

namespace vwc::scenes {

// Reads an .obj or .ply file into a mesh in the file's own coordinates. Throws SceneError with a
// message that starts with the file name ("PATH: what is wrong").
TriangleMesh ImportMesh(const std::filesystem::path& path);
// The same from the file's bytes; `name` gives the format (its extension) and the messages' file.
TriangleMesh ParseMesh(std::string_view bytes, const std::filesystem::path& name);

}  // namespace vwc::scenes
