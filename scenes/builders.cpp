#include "scenes/builders.h"

#include <algorithm>
#include <cmath>

#include "core/units.h"

namespace vwc::scenes {

namespace {

using core::kDegToRad;
constexpr int kLegSegments = 12;         // round legs: thin, 12 facets are plenty
constexpr double kChairSlab_m = 0.04;    // seat and backrest thickness
constexpr double kWellWall_m = 0.10;     // side and end walls of a stair well
constexpr double kWellBase_m = 0.10;     // slab under the lowest tread of a stair well
constexpr double kBelowFloor_m = 0.001;  // well walls stop just under the floor: no z-fighting

// A rigid placement on the floor: turn by yaw about z, then move to (x, y, z).
Eigen::Isometry3f Placement(const Eigen::Vector3d& origin_m, double yaw_deg) {
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  T.linear() = Eigen::AngleAxisf(static_cast<float>(yaw_deg * kDegToRad), Eigen::Vector3f::UnitZ())
                   .toRotationMatrix();
  T.translation() = origin_m.cast<float>();
  return T;
}

Eigen::Isometry3f Placement(const Eigen::Vector2d& origin_m, double yaw_deg) {
  return Placement(Eigen::Vector3d(origin_m.x(), origin_m.y(), 0.0), yaw_deg);
}

// An axis-aligned box [lo, hi] in its own frame: 8 corners (index = x + 2y + 4z), 12 triangles.
TriangleMesh LocalBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(static_cast<float>(i & 1 ? hi.x() : lo.x()),
                            static_cast<float>(i & 2 ? hi.y() : lo.y()),
                            static_cast<float>(i & 4 ? hi.z() : lo.z()));
  // two counter-clockwise triangles per face, seen from outside
  m.triangles = {{0, 2, 3}, {0, 3, 1},   // bottom, -z
                 {4, 5, 7}, {4, 7, 6},   // top, +z
                 {0, 1, 5}, {0, 5, 4},   // front, -y
                 {2, 6, 7}, {2, 7, 3},   // back, +y
                 {0, 4, 6}, {0, 6, 2},   // left, -x
                 {1, 3, 7}, {1, 7, 5}};  // right, +x
  return m;
}

// Appends a local box moved into place by T.
void AppendBox(TriangleMesh& mesh, const Eigen::Isometry3f& T, const Eigen::Vector3d& lo,
               const Eigen::Vector3d& hi) {
  TriangleMesh box = LocalBox(lo, hi);
  box.Transform(T);
  mesh.Append(box);
}

// A vertical cylinder at the origin of its own frame, standing on z = 0.
TriangleMesh LocalCylinder(double radius_m, double height_m, int segments) {
  TriangleMesh m;
  const int n = std::max(3, segments);
  // rings: bottom 0..n-1, top n..2n-1, then the two cap centres
  for (int z = 0; z < 2; ++z)
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * M_PI * k / n;
      m.vertices.emplace_back(static_cast<float>(radius_m * std::cos(a)),
                              static_cast<float>(radius_m * std::sin(a)),
                              static_cast<float>(z * height_m));
    }
  m.vertices.emplace_back(0.f, 0.f, 0.f);
  m.vertices.emplace_back(0.f, 0.f, static_cast<float>(height_m));
  const int bottom_c = 2 * n, top_c = 2 * n + 1;
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    // side quad, then the two cap fans
    m.triangles.emplace_back(k, k1, n + k1);
    m.triangles.emplace_back(k, n + k1, n + k);
    m.triangles.emplace_back(top_c, n + k, n + k1);
    m.triangles.emplace_back(bottom_c, k1, k);
  }
  return m;
}

void AppendCylinder(TriangleMesh& mesh, const Eigen::Isometry3f& T, double radius_m,
                    double height_m, int segments) {
  TriangleMesh c = LocalCylinder(radius_m, height_m, segments);
  c.Transform(T);
  mesh.Append(c);
}

Eigen::Isometry3f Translation(const Eigen::Vector3d& p) {
  Eigen::Isometry3f T = Eigen::Isometry3f::Identity();
  T.translation() = p.cast<float>();
  return T;
}

}  // namespace

TriangleMesh MakeFloor(const std::vector<FloorRect>& rects, double z_m) {
  TriangleMesh m;
  for (const FloorRect& r : rects) {
    // one upward-facing quad per rectangle
    const int base = static_cast<int>(m.vertices.size());
    const float z = static_cast<float>(z_m);
    m.vertices.emplace_back(static_cast<float>(r.x0_m), static_cast<float>(r.y0_m), z);
    m.vertices.emplace_back(static_cast<float>(r.x1_m), static_cast<float>(r.y0_m), z);
    m.vertices.emplace_back(static_cast<float>(r.x1_m), static_cast<float>(r.y1_m), z);
    m.vertices.emplace_back(static_cast<float>(r.x0_m), static_cast<float>(r.y1_m), z);
    m.triangles.emplace_back(base, base + 1, base + 2);
    m.triangles.emplace_back(base, base + 2, base + 3);
  }
  return m;
}

TriangleMesh MakeBox(const BoxSpec& spec) {
  const Eigen::Vector3d half(spec.size_m.x() / 2, spec.size_m.y() / 2, 0.0);
  TriangleMesh m;
  AppendBox(m, Placement(spec.center_bottom_m, spec.yaw_deg), -half,
            Eigen::Vector3d(half.x(), half.y(), spec.size_m.z()));
  return m;
}

TriangleMesh MakeCylinder(const CylinderSpec& spec) {
  TriangleMesh m;
  AppendCylinder(m, Translation(spec.center_bottom_m), spec.radius_m, spec.height_m, spec.segments);
  return m;
}

TriangleMesh MakeTable(const TableSpec& spec) {
  TriangleMesh m;
  const Eigen::Isometry3f T = Placement(spec.center_m, spec.yaw_deg);
  const double leg_h = spec.height_m - spec.top_thickness_m;
  const Eigen::Vector2d half = spec.top_size_m / 2;
  // the top slab, its upper face at height_m
  AppendBox(m, T, Eigen::Vector3d(-half.x(), -half.y(), leg_h),
            Eigen::Vector3d(half.x(), half.y(), spec.height_m));
  // four legs set in from the corners by leg_inset_m
  const Eigen::Vector2d leg = half - Eigen::Vector2d::Constant(spec.leg_inset_m);
  for (const Eigen::Vector2d& s : {Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1),
                                   Eigen::Vector2d(1, 1), Eigen::Vector2d(-1, 1)}) {
    const Eigen::Vector3d c(s.x() * leg.x(), s.y() * leg.y(), 0.0);
    const Eigen::Vector3d r(spec.leg_radius_m, spec.leg_radius_m, 0.0);
    if (spec.leg_square)
      AppendBox(m, T, c - r, c + r + Eigen::Vector3d(0, 0, leg_h));
    else
      AppendCylinder(m, T * Translation(c), spec.leg_radius_m, leg_h, kLegSegments);
  }
  return m;
}

TriangleMesh MakeChair(const ChairSpec& spec) {
  TriangleMesh m;
  const Eigen::Isometry3f T = Placement(spec.center_m, spec.yaw_deg);
  const double h = spec.seat_size_m / 2, seat_bottom = spec.seat_height_m - kChairSlab_m;
  // seat slab
  AppendBox(m, T, Eigen::Vector3d(-h, -h, seat_bottom), Eigen::Vector3d(h, h, spec.seat_height_m));
  // four square legs under the seat's corners
  const double c = h - spec.leg_size_m / 2, r = spec.leg_size_m / 2;
  for (const Eigen::Vector2d& s : {Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1),
                                   Eigen::Vector2d(1, 1), Eigen::Vector2d(-1, 1)})
    AppendBox(m, T, Eigen::Vector3d(s.x() * c - r, s.y() * c - r, 0.0),
              Eigen::Vector3d(s.x() * c + r, s.y() * c + r, seat_bottom));
  // backrest on the -y edge, standing on the seat
  AppendBox(m, T, Eigen::Vector3d(-h, -h, spec.seat_height_m),
            Eigen::Vector3d(h, -h + kChairSlab_m, spec.seat_height_m + spec.back_height_m));
  return m;
}

TriangleMesh MakeStairs(const StairsSpec& spec) {
  TriangleMesh m;
  const Eigen::Isometry3f T = Placement(spec.start_m, spec.yaw_deg);
  const double w = spec.width_m / 2, n = spec.steps;
  const double end_m = n * spec.run_m + spec.landing_length_m;
  if (!spec.down) {
    // solid steps: step i spans [i, i + 1) runs, its tread at rise * (i + 1)
    for (int i = 0; i < spec.steps; ++i)
      AppendBox(m, T, Eigen::Vector3d(-w, i * spec.run_m, 0.0),
                Eigen::Vector3d(w, (i + 1) * spec.run_m, (i + 1) * spec.rise_m));
    // the landing at the top, level with the last tread
    if (spec.landing_length_m > 0)
      AppendBox(m, T, Eigen::Vector3d(-w, n * spec.run_m, 0.0),
                Eigen::Vector3d(w, end_m, n * spec.rise_m));
    return m;
  }
  const double bottom = -n * spec.rise_m - kWellBase_m, top = -kBelowFloor_m;
  // treads: tread i (1..n) at z = -rise * i over [i - 1, i) runs; the last one runs on as landing
  for (int i = 1; i <= spec.steps; ++i) {
    const double y1 = i == spec.steps ? end_m : i * spec.run_m;
    AppendBox(m, T, Eigen::Vector3d(-w, (i - 1) * spec.run_m, bottom),
              Eigen::Vector3d(w, y1, -i * spec.rise_m));
  }
  // the well: the wall under the floor's edge at start, the end wall, and the two side walls
  const double t = kWellWall_m;
  AppendBox(m, T, Eigen::Vector3d(-w - t, -t, bottom), Eigen::Vector3d(w + t, 0.0, top));
  AppendBox(m, T, Eigen::Vector3d(-w - t, end_m, bottom), Eigen::Vector3d(w + t, end_m + t, top));
  AppendBox(m, T, Eigen::Vector3d(-w - t, 0.0, bottom), Eigen::Vector3d(-w, end_m, top));
  AppendBox(m, T, Eigen::Vector3d(w, 0.0, bottom), Eigen::Vector3d(w + t, end_m, top));
  return m;
}

TriangleMesh MakeRamp(const RampSpec& spec) {
  const float w = static_cast<float>(spec.width_m / 2), l = static_cast<float>(spec.length_m),
              r = static_cast<float>(spec.rise_m);
  TriangleMesh m;
  // low edge at y = 0 on the floor, high edge at y = length, rise above it
  m.vertices = {{-w, 0, 0}, {w, 0, 0}, {-w, l, 0}, {w, l, 0}, {-w, l, r}, {w, l, r}};
  m.triangles = {{0, 2, 3}, {0, 3, 1},   // bottom, -z
                 {0, 1, 5}, {0, 5, 4},   // the walkable slope
                 {2, 4, 5}, {2, 5, 3},   // the high end, +y
                 {0, 4, 2}, {1, 3, 5}};  // the two sides
  m.Transform(Placement(spec.start_m, spec.yaw_deg));
  return m;
}

TriangleMesh MakeWall(const WallSpec& spec) {
  TriangleMesh m;
  const Eigen::Vector2d d = spec.b_m - spec.a_m;
  const double length = d.norm(), t = spec.thickness_m / 2;
  // the wall's own frame: x from a to b, y across, centred on the line
  Eigen::Isometry3f T = Placement(spec.a_m, std::atan2(d.y(), d.x()) / kDegToRad);
  std::vector<Opening> openings = spec.openings;
  std::sort(openings.begin(), openings.end(),
            [](const Opening& p, const Opening& q) { return p.offset_m < q.offset_m; });
  double x = 0;
  for (const Opening& o : openings) {
    const double x0 = std::clamp(o.offset_m, x, length),
                 x1 = std::clamp(o.offset_m + o.width_m, x0, length);
    // full-height wall up to the opening, then the lintel above it
    if (x0 > x) AppendBox(m, T, Eigen::Vector3d(x, -t, 0), Eigen::Vector3d(x0, t, spec.height_m));
    if (o.height_m < spec.height_m && x1 > x0)
      AppendBox(m, T, Eigen::Vector3d(x0, -t, o.height_m), Eigen::Vector3d(x1, t, spec.height_m));
    x = x1;
  }
  if (length > x)
    AppendBox(m, T, Eigen::Vector3d(x, -t, 0), Eigen::Vector3d(length, t, spec.height_m));
  return m;
}

TriangleMesh MakePerson(const PersonSpec& spec) {
  TriangleMesh m;
  const double h = spec.height_m, sw = spec.shoulder_width_m;
  const Eigen::Isometry3f I = Eigen::Isometry3f::Identity();
  // proportions of an adult: legs to 0.47 h, torso to 0.80 h, neck to 0.87 h, head to h
  const double hip = 0.47 * h, shoulder = 0.80 * h, chin = 0.87 * h;
  for (double side : {-1.0, 1.0}) {
    AppendBox(m, I, Eigen::Vector3d(side * 0.1 - 0.07, -0.08, 0),
              Eigen::Vector3d(side * 0.1 + 0.07, 0.08, hip));
    // arms hang beside the torso, from the shoulder to the hip
    const double arm_x = side * (sw / 2 + 0.045);
    AppendBox(m, I, Eigen::Vector3d(arm_x - 0.04, -0.05, hip - 0.02),
              Eigen::Vector3d(arm_x + 0.04, 0.05, shoulder));
  }
  AppendBox(m, I, Eigen::Vector3d(-sw / 2, -0.12, hip), Eigen::Vector3d(sw / 2, 0.12, shoulder));
  AppendCylinder(m, Translation(Eigen::Vector3d(0, 0, shoulder)), 0.06, chin - shoulder, 8);
  AppendCylinder(m, Translation(Eigen::Vector3d(0, 0, chin)), 0.10, h - chin, 12);
  return m;
}

}  // namespace vwc::scenes
