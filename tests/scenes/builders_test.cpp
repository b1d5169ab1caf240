#include "scenes/builders.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "tests/scenes/mesh_checks.h"

namespace vwc::scenes {
namespace {

using testing::BoundsOf;
using testing::FaceNormal;
using testing::IsClosed;
using testing::RayHit;
using testing::SignedVolume;

const Eigen::Vector3d kDown(0, 0, -1);
constexpr double kTol = 1e-5;  // float vertices: metres to about 1e-6 relative

// Height of the first surface straight below (x, y), casting down from z = 10 m.
std::optional<double> SurfaceBelow(const TriangleMesh& m, double x, double y) {
  const std::optional<double> d = RayHit(m, Eigen::Vector3d(x, y, 10.0), kDown);
  return d ? std::optional<double>(10.0 - *d) : std::nullopt;
}

TEST(MakeFloor, OneUpwardQuadPerRectangle) {
  const TriangleMesh m = MakeFloor({{0, 0, 2, 3}, {2, 0, 4, 1}}, 0.5);
  // two triangles per rectangle (builders.h: "a single upward-facing quad")
  EXPECT_EQ(m.TriangleCount(), 4u);
  double area = 0;
  for (const Eigen::Vector3i& t : m.triangles) {
    EXPECT_NEAR(FaceNormal(m, t).z(), 1.0, kTol);
    area += 0.5 *
            (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
  }
  EXPECT_NEAR(area, 2 * 3 + 2 * 1, kTol);          // the two rectangles' areas
  EXPECT_NEAR(*SurfaceBelow(m, 1, 1), 0.5, kTol);  // at z_m
}

TEST(MakeBox, ExtentsFollowCentreSizeAndYaw) {
  const TriangleMesh m = MakeBox({{1, 2, 0.5}, {2, 1, 0.5}, 0});
  const Eigen::AlignedBox3d b = BoundsOf(m);
  // centre of the bottom face (1, 2, 0.5), size 2 x 1 x 0.5
  EXPECT_TRUE(b.min().isApprox(Eigen::Vector3d(0, 1.5, 0.5), kTol));
  EXPECT_TRUE(b.max().isApprox(Eigen::Vector3d(2, 2.5, 1.0), kTol));
  EXPECT_EQ(m.TriangleCount(), 12u);  // 6 faces x 2
  EXPECT_NEAR(SignedVolume(m), 2 * 1 * 0.5, kTol);
  // turned by 90 degrees the x and y extents swap
  const Eigen::AlignedBox3d r = BoundsOf(MakeBox({{0, 0, 0}, {2, 1, 1}, 90}));
  EXPECT_NEAR(r.sizes().x(), 1.0, kTol);
  EXPECT_NEAR(r.sizes().y(), 2.0, kTol);
}

TEST(MakeCylinder, PrismVolumeAndCaps) {
  const CylinderSpec spec{{0.5, 0.5, 0}, 0.03, 1.2, 16};
  const TriangleMesh m = MakeCylinder(spec);
  // a 16-gon prism: area (n / 2) r^2 sin(2 pi / n), 4 triangles per facet (side quad + 2 caps)
  EXPECT_NEAR(SignedVolume(m), 8 * 0.03 * 0.03 * std::sin(2 * M_PI / 16) * 1.2, 1e-7);
  EXPECT_EQ(m.TriangleCount(), 64u);
  EXPECT_NEAR(*SurfaceBelow(m, 0.5, 0.5), 1.2, kTol);  // top cap at the height
}

TEST(MakeTable, FourLegsAtTheInsetPositionsUnderTheTop) {
  TableSpec spec;
  spec.center_m = {1, 2};
  spec.top_size_m = {1.2, 0.8};
  spec.height_m = 0.75;
  spec.leg_inset_m = 0.05;
  const TriangleMesh m = MakeTable(spec);
  // legs are the only geometry on the floor: group their bottom vertices by quadrant
  std::map<std::pair<bool, bool>, std::pair<Eigen::Vector2d, int>> legs;
  for (const Eigen::Vector3f& v : m.vertices) {
    if (std::abs(v.z()) > kTol) continue;
    auto& [sum, n] = legs[{v.x() > 1, v.y() > 2}];
    if (n == 0) sum.setZero();
    sum += v.head<2>().cast<double>();
    ++n;
  }
  ASSERT_EQ(legs.size(), 4u);  // four legs (builders.h)
  for (const auto& [quadrant, acc] : legs) {
    const Eigen::Vector2d c = acc.first / acc.second;
    // leg centres: half the top size minus the inset, 0.6 - 0.05 and 0.4 - 0.05
    EXPECT_NEAR(std::abs(c.x() - 1), 0.55, kTol);
    EXPECT_NEAR(std::abs(c.y() - 2), 0.35, kTol);
  }
  // the top surface is at height_m, over the centre and at the corners
  EXPECT_NEAR(*SurfaceBelow(m, 1, 2), 0.75, kTol);
  EXPECT_NEAR(*SurfaceBelow(m, 1.59, 2.39), 0.75, kTol);
  EXPECT_NEAR(BoundsOf(m).max().z(), 0.75, kTol);
}

TEST(MakeStairs, UpHasSolidStepsWithTreadsAtRiseTimesIPlusOne) {
  StairsSpec spec;
  spec.steps = 4;
  spec.rise_m = 0.17;
  spec.run_m = 0.28;
  spec.landing_length_m = 1.0;
  const TriangleMesh m = MakeStairs(spec);
  // tread i over [i, i + 1) runs at z = rise * (i + 1) (builders.h)
  for (int i = 0; i < spec.steps; ++i)
    EXPECT_NEAR(*SurfaceBelow(m, 0, (i + 0.5) * spec.run_m), (i + 1) * spec.rise_m, kTol) << i;
  // the landing is level with the last tread, nothing before the first riser
  EXPECT_NEAR(*SurfaceBelow(m, 0, 4 * 0.28 + 0.5), 4 * 0.17, kTol);
  EXPECT_FALSE(SurfaceBelow(m, 0, -0.05).has_value());
  // the first riser faces the walker at the start edge
  EXPECT_NEAR(*RayHit(m, {0, -1, 0.1}, {0, 1, 0}), 1.0, kTol);
  // solid steps: volume = width * run * rise * (1 + 2 + 3 + 4) + the landing block
  EXPECT_NEAR(SignedVolume(m), 1.2 * 0.28 * 0.17 * 10 + 1.2 * 1.0 * 0.68, 1e-4);
}

TEST(MakeStairs, DownHasTreadsAtMinusRiseTimesIAndAWell) {
  StairsSpec spec;
  spec.steps = 4;
  spec.down = true;
  spec.landing_length_m = 1.0;
  const TriangleMesh m = MakeStairs(spec);
  // tread i (1..n) over [i - 1, i) runs at z = -rise * i, the first edge at start (builders.h)
  for (int i = 1; i <= spec.steps; ++i)
    EXPECT_NEAR(*SurfaceBelow(m, 0, (i - 0.5) * spec.run_m), -i * spec.rise_m, kTol) << i;
  EXPECT_NEAR(*SurfaceBelow(m, 0, 0.001), -spec.rise_m, kTol);
  // the landing at the bottom, level with the last tread
  EXPECT_NEAR(*SurfaceBelow(m, 0, 4 * 0.28 + 0.9), -4 * 0.17, kTol);
  // nothing above the floor: the scene's floor rectangles close the top
  EXPECT_LE(BoundsOf(m).max().z(), 0.0);
  // risers face down the flight: from above tread 2, looking back, the riser at one run
  EXPECT_NEAR(*RayHit(m, {0, 0.30, -0.25}, {0, -1, 0}), 0.02, kTol);
  // the side walls of the well stand at half the width
  EXPECT_NEAR(*RayHit(m, {0, 0.5, -0.2}, {1, 0, 0}), spec.width_m / 2, kTol);
  EXPECT_NEAR(*RayHit(m, {0, 0.5, -0.2}, {-1, 0, 0}), spec.width_m / 2, kTol);
  // step count: distinct tread levels in the well (the well walls' tops sit at -1 mm)
  std::set<long> levels;
  for (const Eigen::Vector3i& t : m.triangles)
    if (FaceNormal(m, t).z() > 0.99 && m.vertices[t[0]].z() < -0.01)
      levels.insert(std::lround(m.vertices[t[0]].z() * 1000));
  EXPECT_EQ(levels.size(), 4u);
}

TEST(MakeStairs, YawTurnsTheDirectionOfTravel) {
  StairsSpec spec;
  spec.start_m = {1, 1};
  spec.yaw_deg = 90;  // heading 90: towards -x (trajectory.h: 0 = +y, counter-clockwise)
  spec.steps = 3;
  const TriangleMesh up = MakeStairs(spec);
  EXPECT_NEAR(*SurfaceBelow(up, 1 - 0.5 * spec.run_m, 1), spec.rise_m, kTol);
  spec.down = true;
  const TriangleMesh down = MakeStairs(spec);
  EXPECT_NEAR(*SurfaceBelow(down, 1 - 0.5 * spec.run_m, 1), -spec.rise_m, kTol);
}

TEST(MakeRamp, WalkableTopRisesLinearly) {
  const RampSpec spec{{0, 0}, 0, 3.0, 1.2, 0.25};
  const TriangleMesh m = MakeRamp(spec);
  // halfway up the slope, half the rise
  EXPECT_NEAR(*SurfaceBelow(m, 0, 1.5), 0.125, kTol);
  EXPECT_NEAR(SignedVolume(m), 0.5 * 3.0 * 0.25 * 1.2, kTol);  // a wedge
  EXPECT_EQ(m.TriangleCount(), 8u);                            // 3 quads and 2 triangles
}

TEST(MakeWall, OpeningsLeaveAGapUpToTheirHeight) {
  WallSpec spec;
  spec.a_m = {0, 0};
  spec.b_m = {4, 0};
  spec.height_m = 2.6;
  spec.openings = {{1.0, 0.9, 2.0}};
  const TriangleMesh m = MakeWall(spec);
  const Eigen::Vector3d across(0, 1, 0);
  // beside the opening the wall's face is half a thickness away
  EXPECT_NEAR(*RayHit(m, {0.5, -1, 1.0}, across), 1 - 0.05, kTol);
  EXPECT_NEAR(*RayHit(m, {2.5, -1, 1.0}, across), 1 - 0.05, kTol);
  // through the opening nothing, above it the lintel
  EXPECT_FALSE(RayHit(m, {1.45, -1, 1.0}, across).has_value());
  EXPECT_FALSE(RayHit(m, {1.45, -1, 1.99}, across).has_value());
  EXPECT_TRUE(RayHit(m, {1.45, -1, 2.3}, across).has_value());
  // volume: the full wall minus the opening, 4 x 0.1 x 2.6 - 0.9 x 0.1 x 2.0
  EXPECT_NEAR(SignedVolume(m), 4 * 0.1 * 2.6 - 0.9 * 0.1 * 2.0, 1e-5);
}

TEST(MakePerson, StandsOnTheFloorAtItsHeight) {
  const TriangleMesh m = MakePerson({1.75, 0.45});
  const Eigen::AlignedBox3d b = BoundsOf(m);
  EXPECT_NEAR(b.min().z(), 0.0, kTol);
  EXPECT_NEAR(b.max().z(), 1.75, kTol);
  EXPECT_LT(m.TriangleCount(), 300u);  // cheap to render (builders.h)
}

// Every closed builder: consistently wound and its normals pointing out.
TEST(Builders, ClosedMeshesHaveOutwardNormals) {
  TableSpec square_legs;
  square_legs.leg_square = true;
  StairsSpec down;
  down.down = true;
  WallSpec wall;
  wall.b_m = {3, 2};
  wall.openings = {{0.5, 0.9, 2.0}, {2.0, 0.8, 2.6}};
  const std::vector<std::pair<std::string, TriangleMesh>> meshes = {
      {"box", MakeBox({{1, 1, 0}, {0.5, 0.4, 0.3}, 30})},
      {"cylinder", MakeCylinder({{0, 0, 0}, 0.2, 0.5, 12})},
      {"table", MakeTable({})},
      {"table_square_legs", MakeTable(square_legs)},
      {"chair", MakeChair({})},
      {"stairs_up", MakeStairs({})},
      {"stairs_down", MakeStairs(down)},
      {"ramp", MakeRamp({})},
      {"wall", MakeWall(wall)},
      {"person", MakePerson({})},
  };
  for (const auto& [name, m] : meshes) {
    EXPECT_TRUE(IsClosed(m)) << name;
    EXPECT_GT(SignedVolume(m), 0.0) << name;  // > 0 only with outward normals
  }
}

TEST(MakeChair, BackrestOnTheMinusYSide) {
  const TriangleMesh m = MakeChair({});
  // the highest vertices are the backrest's, on the chair's -y edge (builders.h)
  const double top = BoundsOf(m).max().z();
  EXPECT_NEAR(top, 0.45 + 0.45, kTol);  // seat height + back height, the ChairSpec defaults
  for (const Eigen::Vector3f& v : m.vertices) {
    if (v.z() > top - kTol) {
      EXPECT_LT(v.y(), 0.0f);
    }
  }
}

}  // namespace
}  // namespace vwc::scenes
