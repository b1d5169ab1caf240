// Geometry checks on triangle meshes shared by the scenes tests.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <optional>
#include <utility>

#include "scenes/scene.h"

namespace vwc::scenes::testing {

inline Eigen::Vector3d Vertex(const TriangleMesh& m, int i) { return m.vertices[i].cast<double>(); }

// Volume enclosed by a closed mesh (divergence theorem); positive when the normals point out.
inline double SignedVolume(const TriangleMesh& m) {
  double v = 0;
  for (const Eigen::Vector3i& t : m.triangles)
    v += Vertex(m, t[0]).dot(Vertex(m, t[1]).cross(Vertex(m, t[2]))) / 6.0;
  return v;
}

// Closed and consistently wound: every directed edge a->b is matched by as many b->a.
inline bool IsClosed(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> count;
  for (const Eigen::Vector3i& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++count[{t[k], t[(k + 1) % 3]}];
  for (const auto& [edge, n] : count) {
    const auto back = count.find({edge.second, edge.first});
    if (back == count.end() || back->second != n) return false;
  }
  return !m.triangles.empty();
}

inline Eigen::Vector3d FaceNormal(const TriangleMesh& m, const Eigen::Vector3i& t) {
  return (Vertex(m, t[1]) - Vertex(m, t[0])).cross(Vertex(m, t[2]) - Vertex(m, t[0])).normalized();
}

inline Eigen::AlignedBox3d BoundsOf(const TriangleMesh& m) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3f& v : m.vertices) box.extend(v.cast<double>());
  return box;
}

// Distance along a ray to the nearest triangle (Moller-Trumbore), if any.
inline std::optional<double> RayHit(const TriangleMesh& m, const Eigen::Vector3d& origin,
                                    const Eigen::Vector3d& dir) {
  std::optional<double> best;
  for (const Eigen::Vector3i& t : m.triangles) {
    const Eigen::Vector3d a = Vertex(m, t[0]), e1 = Vertex(m, t[1]) - a, e2 = Vertex(m, t[2]) - a;
    const Eigen::Vector3d p = dir.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-12) continue;
    const Eigen::Vector3d s = origin - a;
    const double u = s.dot(p) / det;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = dir.dot(q) / det, d = e2.dot(q) / det;
    if (u < 0 || v < 0 || u + v > 1 || d <= 0) continue;
    if (!best || d < *best) best = d;
  }
  return best;
}

}  // namespace vwc::scenes::testing
