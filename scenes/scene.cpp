#include "scenes/scene.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace vwc::scenes {

namespace {

constexpr std::array<std::string_view, kClassCount> kClassNames = {
    "none",        "floor", "wall",   "furniture", "clutter", "stairs_up",
    "stairs_down", "ramp",  "person", "door",      "ceiling", "pole"};

}  // namespace

std::string_view ClassName(SemanticClass c) {
  const auto i = static_cast<std::size_t>(c);
  return i < kClassNames.size() ? kClassNames[i] : "unknown";
}

std::optional<SemanticClass> ClassFromName(std::string_view name) {
  for (std::size_t i = 0; i < kClassNames.size(); ++i)
    if (kClassNames[i] == name) return static_cast<SemanticClass>(i);
  return std::nullopt;
}

bool IsWalkable(SemanticClass c) { return c == SemanticClass::kFloor || c == SemanticClass::kRamp; }

const std::vector<Material>& BuiltinMaterials() {
  // Diffuse reflectivity at 850 nm (near infrared), rounded from published NIR albedo tables.
  static const std::vector<Material> kMaterials = {
      {"white_wall", 0.80, false},   {"concrete", 0.35, false},    {"wood", 0.40, false},
      {"light_wood", 0.55, false},   {"grey_carpet", 0.25, false}, {"dark_carpet", 0.10, false},
      {"black_fabric", 0.05, false}, {"fabric", 0.45, false},      {"skin_clothes", 0.45, false},
      {"metal", 0.30, false},        {"plastic", 0.50, false},     {"tile", 0.45, false},
      {"linoleum", 0.35, false},     {"glass", 0.0, true},         {"mirror", 0.0, true},
  };
  return kMaterials;
}

void TriangleMesh::Append(const TriangleMesh& other) {
  const int base = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const Eigen::Vector3i& t : other.triangles)
    triangles.push_back(t + Eigen::Vector3i::Constant(base));
}

void TriangleMesh::Transform(const Eigen::Isometry3f& T) {
  for (Eigen::Vector3f& v : vertices) v = T * v;
}

Eigen::Isometry3d Motion::PoseAt(double t_s) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (waypoints.empty()) return T;
  // find the segment that holds t (clamped to the ends of the path)
  std::size_t i = 0;
  while (i + 2 < waypoints.size() && t_s > waypoints[i + 1].t_s) ++i;
  const Waypoint& a = waypoints[i];
  const Waypoint& b = waypoints.size() > 1 ? waypoints[i + 1] : waypoints[i];
  const double span = b.t_s - a.t_s;
  const double s = span > 0 ? std::clamp((t_s - a.t_s) / span, 0.0, 1.0) : 0.0;
  const Eigen::Vector2d p = a.position_m + s * (b.position_m - a.position_m);
  // heading along the direction of travel: the body's +y faces where it walks; while it waits
  // (a segment that does not move) it keeps the heading of the last move, or faces the next one
  Eigen::Vector2d dir = b.position_m - a.position_m;
  for (std::size_t j = i; dir.norm() <= 1e-9 && j-- > 0;)
    dir = waypoints[j + 1].position_m - waypoints[j].position_m;
  for (std::size_t j = i + 1; dir.norm() <= 1e-9 && j + 1 < waypoints.size(); ++j)
    dir = waypoints[j + 1].position_m - waypoints[j].position_m;
  const double heading = dir.norm() > 1e-9 ? std::atan2(-dir.x(), dir.y()) : 0.0;
  T.translation() = Eigen::Vector3d(p.x(), p.y(), 0.0);
  T.linear() = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

int Scene::FrameCount(double period_s) const {
  return std::max(1, static_cast<int>(std::floor(duration_s / period_s + 1e-9)));
}

const SceneObject* Scene::FindObject(std::uint16_t id) const {
  for (const SceneObject& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}

std::size_t Scene::TriangleCount() const {
  std::size_t n = 0;
  for (const SceneObject& o : objects) n += o.mesh.TriangleCount();
  return n;
}

}  // namespace vwc::scenes
