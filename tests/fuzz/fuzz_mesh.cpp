// libFuzzer target: the OBJ and PLY readers (scenes/mesh_import.h). The first byte picks the
// format (even: OBJ, odd: PLY); the rest is the file.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "scenes/mesh_import.h"
#include "scenes/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const vwc::scenes::TriangleMesh m =
        vwc::scenes::ParseMesh(bytes, data[0] % 2 ? "f.ply" : "f.obj");
    // every index the reader returns must name a vertex
    for (const Eigen::Vector3i& t : m.triangles)
      for (int k = 0; k < 3; ++k)
        if (t[k] < 0 || t[k] >= static_cast<int>(m.vertices.size())) __builtin_trap();
  } catch (const vwc::scenes::SceneError&) {
  }
  return 0;
}
