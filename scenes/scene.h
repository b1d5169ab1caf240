// The scene model: immutable geometry with materials and class labels, and the device trajectory.
// Coordinates are the start-of-service world W of core/frames.h: z up, metres, floor at z = 0.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "scenes/trajectory.h"

namespace vwc::scenes {

// The class label of a surface. The numeric values are written into label images: keep them.
enum class SemanticClass : std::uint8_t {
  kNone = 0,  // no surface (sky, out of range)
  kFloor = 1,
  kWall = 2,
  kFurniture = 3,
  kClutter = 4,
  kStairsUp = 5,
  kStairsDown = 6,
  kRamp = 7,
  kPerson = 8,
  kDoor = 9,
  kCeiling = 10,
  kPole = 11,
};
inline constexpr int kClassCount = 12;

std::string_view ClassName(SemanticClass c);
std::optional<SemanticClass> ClassFromName(std::string_view name);

// The floor a user may walk on: the floor itself and ramps (steps up or down are not floor).
bool IsWalkable(SemanticClass c);

// Surface response at the 850 nm of the ToF illumination.
struct Material {
  std::string name;
  double reflectivity = 0.5;  // diffuse albedo at 850 nm, 0..1 (white wall 0.8, dark carpet 0.1)
  bool specular = false;      // glass, mirror: the light does not come back, no return
};

// The built-in materials every scene may name (reflectivities at 850 nm).
const std::vector<Material>& BuiltinMaterials();

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  // counter-clockwise seen from outside

  void Append(const TriangleMesh& other);
  void Transform(const Eigen::Isometry3f& T);
  std::size_t TriangleCount() const { return triangles.size(); }
};

// A body that moves along a path at constant speed (people, §2 of the scene format).
struct Motion {
  struct Waypoint {
    double t_s = 0;
    Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  };
  std::vector<Waypoint> waypoints;  // empty: the object is static; times strictly increasing

  bool IsStatic() const { return waypoints.empty(); }
  // T_world_object at time t: translation along the path, heading along the direction of travel.
  Eigen::Isometry3d PoseAt(double t_s) const;
};

struct SceneObject {
  std::uint16_t id = 0;  // 1-based, unique in the scene; 0 means "no object" in id images
  std::string name;
  SemanticClass semantic = SemanticClass::kClutter;
  int material = 0;   // index into Scene::materials
  TriangleMesh mesh;  // world frame for static objects, body frame for moving ones
  Motion motion;
};

struct Scene {
  std::string name;
  std::string description;
  std::string source_file;  // where it was read from ("" for scenes built in code)
  double duration_s = 10.0;
  std::string sensor = "phab2pro";  // sensor profile name or path
  std::string sensor_origin;        // "FILE:LINE:COL" of the file's `sensor` field; "" if none
  std::vector<Material> materials;
  std::vector<SceneObject> objects;
  Trajectory trajectory;

  int FrameCount(double period_s = 0.2) const;  // frames at 5 FPS over the duration (§3.1)
  const SceneObject* FindObject(std::uint16_t id) const;
  std::size_t TriangleCount() const;
};

}  // namespace vwc::scenes
