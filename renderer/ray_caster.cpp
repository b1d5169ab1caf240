#include "renderer/ray_caster.h"

#include <cmath>
#include <limits>
#include <vector>

namespace vwc::renderer {

namespace {

// The depth range the GL renderer clips to, so that both renderers see the same hits.
constexpr double kNearM = 0.05;
constexpr double kFarM = 50.0;
// Below this |det| a ray is parallel to the triangle's plane (Möller-Trumbore).
constexpr double kParallelEps = 1e-12;

struct Triangle {
  Eigen::Vector3d v0, e1, e2;  // first vertex and the two edges from it, world frame
  Eigen::Vector3d normal;      // unit face normal
};

struct WorldObject {
  std::uint16_t id = 0;
  std::vector<Triangle> triangles;
  Eigen::AlignedBox3d bounds;
};

struct Ray {
  Eigen::Vector3d origin;     // camera centre, world frame
  Eigen::Vector3d direction;  // PixelRay in the world frame: unit length along the optical axis
};

// One object's triangles in the world frame at time t, with their bounding box.
WorldObject ToWorld(const scenes::SceneObject& object, double t_s) {
  WorldObject world;
  world.id = object.id;
  // static meshes are already in the world frame; moving ones are placed at t
  const Eigen::Isometry3d T_world_object = object.motion.PoseAt(t_s);
  const auto vertex = [&](int i) -> Eigen::Vector3d {
    return T_world_object * object.mesh.vertices[i].cast<double>();
  };
  for (const Eigen::Vector3i& tri : object.mesh.triangles) {
    Triangle t;
    t.v0 = vertex(tri[0]);
    t.e1 = vertex(tri[1]) - t.v0;
    t.e2 = vertex(tri[2]) - t.v0;
    const Eigen::Vector3d n = t.e1.cross(t.e2);
    // degenerate triangles cover no area and are never hit
    if (n.norm() == 0.0) continue;
    t.normal = n.normalized();
    world.bounds.extend(t.v0).extend(t.v0 + t.e1).extend(t.v0 + t.e2);
    world.triangles.push_back(t);
  }
  return world;
}

// Slab test: does the ray meet the box at a parameter in [t_min, t_max]?
bool HitsBox(const Ray& ray, const Eigen::AlignedBox3d& box, double t_min, double t_max) {
  for (int axis = 0; axis < 3; ++axis) {
    const double inv = 1.0 / ray.direction[axis];
    double t0 = (box.min()[axis] - ray.origin[axis]) * inv;
    double t1 = (box.max()[axis] - ray.origin[axis]) * inv;
    if (t0 > t1) std::swap(t0, t1);
    t_min = std::max(t_min, t0);
    t_max = std::min(t_max, t1);
    if (t_min > t_max) return false;
  }
  return true;
}

// Möller-Trumbore: the ray parameter of the hit, or infinity for a miss.
double Intersect(const Ray& ray, const Triangle& tri) {
  constexpr double kMiss = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d p = ray.direction.cross(tri.e2);
  const double det = tri.e1.dot(p);
  if (std::abs(det) < kParallelEps) return kMiss;
  const double inv_det = 1.0 / det;
  // barycentric u
  const Eigen::Vector3d s = ray.origin - tri.v0;
  const double u = s.dot(p) * inv_det;
  if (u < 0.0 || u > 1.0) return kMiss;
  // barycentric v
  const Eigen::Vector3d q = s.cross(tri.e1);
  const double v = ray.direction.dot(q) * inv_det;
  if (v < 0.0 || u + v > 1.0) return kMiss;
  // distance along the ray
  return tri.e2.dot(q) * inv_det;
}

struct Hit {
  double t = kFarM;  // ray parameter = depth along the optical axis (direction has z_C = 1)
  const Triangle* triangle = nullptr;
  std::uint16_t id = 0;
};

// The nearest hit in (near, far) over all objects.
Hit CastRay(const Ray& ray, const std::vector<WorldObject>& objects) {
  Hit hit;
  for (const WorldObject& object : objects) {
    if (!HitsBox(ray, object.bounds, kNearM, hit.t)) continue;
    for (const Triangle& tri : object.triangles) {
      const double t = Intersect(ray, tri);
      if (t > kNearM && t < hit.t) hit = {t, &tri, object.id};
    }
  }
  return hit;
}

}  // namespace

DepthImage RayCast(const scenes::Scene& scene, const core::Intrinsics& intrinsics,
                   const Eigen::Isometry3d& T_world_camera, double t_s) {
  // the scene's triangles in the world frame at time t
  std::vector<WorldObject> objects;
  for (const scenes::SceneObject& object : scene.objects) objects.push_back(ToWorld(object, t_s));
  DepthImage image(intrinsics.width_px, intrinsics.height_px);
  for (int v = 0; v < image.height_px; ++v) {
    for (int u = 0; u < image.width_px; ++u) {
      // the distorted pixel's ray, turned into the world
      const Eigen::Vector3d ray_camera = core::PixelRay(intrinsics, Eigen::Vector2d(u, v));
      const Ray ray{T_world_camera.translation(), T_world_camera.linear() * ray_camera};
      const Hit hit = CastRay(ray, objects);
      if (hit.triangle == nullptr) continue;
      // depth, |cos| between the ray and the face normal, and the object
      const std::size_t i = image.Index(u, v);
      image.z_m[i] = static_cast<float>(hit.t);
      image.cos_incidence[i] = static_cast<float>(
          std::abs(hit.triangle->normal.dot(ray.direction)) / ray.direction.norm());
      image.object_id[i] = hit.id;
    }
  }
  return image;
}

}  // namespace vwc::renderer
