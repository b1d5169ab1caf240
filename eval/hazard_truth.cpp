#include "eval/hazard_truth.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/units.h"

namespace vwc::eval {

namespace {

using core::kDegToRad;
constexpr float kNoFloor = std::numeric_limits<float>::quiet_NaN();

// Surfaces one can stand on: the floor, ramps, and the treads of stairs.
bool CarriesFeet(scenes::SemanticClass c) {
  return scenes::IsWalkable(c) || c == scenes::SemanticClass::kStairsUp ||
         c == scenes::SemanticClass::kStairsDown;
}

}  // namespace

HazardMap::HazardMap(const scenes::Scene& scene, const HazardTruthParams& params)
    : params_(params) {
  // 1. the floor plan's extent, with a margin of one cell
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const scenes::SceneObject& o : scene.objects)
    for (const Eigen::Vector3f& v : o.mesh.vertices)
      lo = lo.cwiseMin(v.head<2>().cast<double>()), hi = hi.cwiseMax(v.head<2>().cast<double>());
  if (lo.x() > hi.x()) lo = hi = Eigen::Vector2d::Zero();
  origin_m_ = lo - Eigen::Vector2d::Constant(params.cell_m);
  HoldCellsInReach(static_cast<int>(std::ceil((hi.x() - origin_m_.x()) / params.cell_m)) + 2,
                   static_cast<int>(std::ceil((hi.y() - origin_m_.y()) / params.cell_m)) + 2);
  support_m_.assign(static_cast<std::size_t>(width_) * height_, kNoFloor);
  blocked_.assign(support_m_.size(), 0);
  // 2. floor to stand on, and solids in the way (moving people are not part of the floor plan)
  for (const scenes::SceneObject& o : scene.objects) {
    if (!o.motion.IsStatic()) continue;
    if (CarriesFeet(o.semantic))
      RasterizeSupport(o.mesh);
    else
      RasterizeBlocking(o.mesh);
  }
}

// The cells of the floor plan's grid within reach of the device's extent (all without one).
void HazardMap::HoldCellsInReach(int plan_width, int plan_height) {
  x0_ = y0_ = 0, width_ = plan_width, height_ = plan_height;
  if (params_.device_positions_m.empty()) return;
  Eigen::Vector2d lo = params_.device_positions_m.front(), hi = lo;
  for (const Eigen::Vector2d& p : params_.device_positions_m)
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  // the device's extent widened by the reach, in cells (one more each side), within the plan
  const Eigen::Vector2d a = (lo - origin_m_) / params_.cell_m -
                            Eigen::Vector2d::Constant(params_.reach_m / params_.cell_m + 1);
  const Eigen::Vector2d b = (hi - origin_m_) / params_.cell_m +
                            Eigen::Vector2d::Constant(params_.reach_m / params_.cell_m + 2);
  const auto clamp = [](double v, int n) {
    return static_cast<int>(std::clamp(v, 0.0, static_cast<double>(n)));
  };
  x0_ = clamp(std::floor(a.x()), plan_width), y0_ = clamp(std::floor(a.y()), plan_height);
  width_ = clamp(std::ceil(b.x()), plan_width) - x0_;
  height_ = clamp(std::ceil(b.y()), plan_height) - y0_;
}

std::optional<std::size_t> HazardMap::Cell(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d c = (p - origin_m_) / params_.cell_m;
  if (!(c.x() >= x0_ && c.y() >= y0_ && c.x() < x0_ + width_ && c.y() < y0_ + height_))
    return std::nullopt;
  return static_cast<std::size_t>(static_cast<int>(c.y()) - y0_) * width_ +
         (static_cast<int>(c.x()) - x0_);
}

// Upward faces below knee height: the highest one over each cell centre.
void HazardMap::RasterizeSupport(const scenes::TriangleMesh& mesh) {
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>(),
                          b = mesh.vertices[t[1]].cast<double>(),
                          c = mesh.vertices[t[2]].cast<double>();
    const Eigen::Vector3d normal = (b - a).cross(c - a);
    if (!(normal.z() > 0.7 * normal.norm())) continue;  // not facing up (walls, risers, undersides)
    // the cells whose centres the triangle covers, with the height there (barycentric)
    const double area = normal.z();
    const Eigen::Vector2d lo = a.head<2>().cwiseMin(b.head<2>()).cwiseMin(c.head<2>());
    const Eigen::Vector2d hi = a.head<2>().cwiseMax(b.head<2>()).cwiseMax(c.head<2>());
    // (the cells held: the map's window of the floor plan's grid)
    const int x0 = std::max(x0_, static_cast<int>((lo.x() - origin_m_.x()) / params_.cell_m));
    const int y0 = std::max(y0_, static_cast<int>((lo.y() - origin_m_.y()) / params_.cell_m));
    const int x1 =
        std::min(x0_ + width_ - 1, static_cast<int>((hi.x() - origin_m_.x()) / params_.cell_m));
    const int y1 =
        std::min(y0_ + height_ - 1, static_cast<int>((hi.y() - origin_m_.y()) / params_.cell_m));
    const auto edge = [](const Eigen::Vector3d& p, const Eigen::Vector3d& q,
                         const Eigen::Vector2d& r) {
      return (q.x() - p.x()) * (r.y() - p.y()) - (q.y() - p.y()) * (r.x() - p.x());
    };
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d r = origin_m_ + params_.cell_m * Eigen::Vector2d(x + 0.5, y + 0.5);
        const double wa = edge(b, c, r) / area, wb = edge(c, a, r) / area,
                     wc = edge(a, b, r) / area;
        if (wa < -1e-9 || wb < -1e-9 || wc < -1e-9) continue;
        const double z = wa * a.z() + wb * b.z() + wc * c.z();
        if (z > params_.max_support_m) continue;
        float& s = support_m_[static_cast<std::size_t>(y - y0_) * width_ + (x - x0_)];
        if (std::isnan(s) || z > s) s = static_cast<float>(z);
      }
  }
}

// Where a solid cuts a body height: the cells along the cut, sampled every half cell.
void HazardMap::RasterizeBlocking(const scenes::TriangleMesh& mesh) {
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (double z : params_.body_heights_m) {
      // the triangle's crossing of the plane at z: the points where its edges cross it
      std::vector<Eigen::Vector2d> cut;
      for (int e = 0; e < 3; ++e) {
        const Eigen::Vector3d p = mesh.vertices[t[e]].cast<double>();
        const Eigen::Vector3d q = mesh.vertices[t[(e + 1) % 3]].cast<double>();
        if ((p.z() - z) * (q.z() - z) > 0 || p.z() == q.z()) continue;
        const double s = (z - p.z()) / (q.z() - p.z());
        cut.push_back((p + s * (q - p)).head<2>());
      }
      if (cut.size() < 2) continue;
      const double length = (cut[1] - cut[0]).norm();
      const int samples = 1 + static_cast<int>(length / (0.5 * params_.cell_m));
      for (int i = 0; i <= samples; ++i)
        if (auto cell = Cell(cut[0] + (cut[1] - cut[0]) * (static_cast<double>(i) / samples)))
          blocked_[*cell] = 1;
    }
}

std::optional<double> HazardMap::SupportAt(const Eigen::Vector2d& p) const {
  const std::optional<std::size_t> cell = Cell(p);
  if (!cell || std::isnan(support_m_[*cell])) return std::nullopt;
  return support_m_[*cell];
}

bool HazardMap::BlockedAt(const Eigen::Vector2d& p) const {
  const std::optional<std::size_t> cell = Cell(p);
  return cell && blocked_[*cell];
}

TrueHazard HazardMap::Ahead(const Eigen::Vector2d& position_m, double heading_deg,
                            std::optional<double> range_m,
                            std::optional<double> half_width_deg) const {
  const double range = range_m.value_or(params_.range_m);
  const double half = half_width_deg.value_or(params_.sector_half_width_deg);
  if (!std::isfinite(heading_deg)) return {};
  // the heading in the world: G = (x_W, z_W, -y_W), so the CPH angle beta points along
  // (cos beta, -sin beta) on the floor (core/frames.h)
  const double beta = heading_deg * kDegToRad;
  TrueHazard nearest;
  nearest.distance_m = std::numeric_limits<double>::infinity();
  const int rays = 1 + static_cast<int>(std::round(2 * half / params_.ray_step_deg));
  for (int r = 0; r < rays; ++r) {
    // a ray of the fan, `bearing` to the right of the heading (negative = left)
    const double bearing = rays == 1 ? 0.0 : -half + 2 * half * r / (rays - 1);
    const double angle = beta + bearing * kDegToRad;  // beta grows clockwise seen from above
    const Eigen::Vector2d dir(std::cos(angle), -std::sin(angle));
    // walk out from the floor under the device until something blocks the way
    std::optional<double> level = SupportAt(position_m);
    const double step = 0.5 * params_.cell_m;  // half a cell: no one-cell wall is stepped over
    for (double s = step; s <= range && s < nearest.distance_m; s += step) {
      const Eigen::Vector2d p = position_m + s * dir;
      if (BlockedAt(p)) break;
      const std::optional<double> here = SupportAt(p);
      TrueHazard h;
      if (!here) {
        if (!level) continue;  // still no floor under the device: nothing to follow yet
        h.kind = core::HazardKind::kDrop, h.drop_m = std::numeric_limits<double>::infinity();
      } else if (level && *here < *level - params_.min_drop_m) {
        h.kind = core::HazardKind::kDrop, h.drop_m = *level - *here;
      } else if (level && *here > *level + params_.min_step_m) {
        h.kind = core::HazardKind::kStepUp, h.drop_m = *here - *level;
      } else {
        level = here;  // the floor goes on (a ramp changes by millimetres per cell)
        continue;
      }
      h.distance_m = s - 0.5 * step, h.bearing_deg = bearing;
      nearest = h;
      break;
    }
  }
  return nearest.Present() ? nearest : TrueHazard{};
}

}  // namespace vwc::eval
