// The ground-truth polar histogram (issue 4 §1) on hand-placed obstacle pixels, on a tiny scene
// ray-cast on the CPU, and its binning against the CPH's own (core::SectorOf, §3.3.1).
#include "eval/true_polar_histogram.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <utility>

#include "core/frames.h"
#include "eval/metrics.h"
#include "renderer/ray_caster.h"
#include "scenes/builders.h"
#include "scenes/scene.h"
#include "scenes/trajectory.h"

namespace vwc::eval {
namespace {

using scenes::SemanticClass;

// A 3 x 1 pinhole camera without distortion: its pixels look along x/z = -1, 0, +1.
core::Intrinsics TinyCamera() {
  core::Intrinsics K;
  K.width_px = 3, K.height_px = 1;
  K.fx_px = K.fy_px = 1.0, K.cx_px = 1.0, K.cy_px = 0.0;
  K.k1 = K.k2 = K.k3 = K.p1 = K.p2 = 0;
  return K;
}

// A level camera in the translated OpenGL frame: x_G = x_C, y_G = -y_C, z_G = -z_C
// (core/frames.h: y up, the optical axis along -z_G).
Eigen::Matrix3d LevelCamera() { return Eigen::Vector3d(1, -1, -1).asDiagonal(); }

struct TinyImage {
  renderer::DepthImage clean{3, 1};
  std::vector<std::uint8_t> semantic = std::vector<std::uint8_t>(3, 0);
  void Set(int u, float z_m, SemanticClass c) {
    clean.z_m[u] = z_m;
    semantic[u] = static_cast<std::uint8_t>(c);
  }
};

TEST(TruePolarHistogram, HandPlacedPixelsLandInTheirSectors) {
  TinyImage img;
  img.Set(0, 0.5f, SemanticClass::kFloor);      // (-0.5, 0, -0.5): walkable, not an obstacle
  img.Set(1, 2.0f, SemanticClass::kFurniture);  // (0, 0, -2): straight ahead, beta = 270
  img.Set(2, 1.0f, SemanticClass::kWall);       // (1, 0, -1): beta = 315, r = sqrt(2)
  const TruePolarHistogram h = ComputeTruePolarHistogram(
      img.clean, img.semantic, MakeRayTable(TinyCamera()), LevelCamera(), 4.0, {});
  ASSERT_EQ(h.nearest_m.size(), 72u);
  // sector k = floor(beta / 5) (Listing 4.4): 270 -> 54, 315 -> 63
  EXPECT_DOUBLE_EQ(h.nearest_m[54], 2.0);
  EXPECT_NEAR(h.nearest_m[63], std::sqrt(2.0), 1e-6);
  // the floor pixel (beta = 225, sector 45) is not an obstacle, but its ground range is known
  EXPECT_TRUE(std::isinf(h.nearest_m[45]));
  EXPECT_NEAR(h.ground_range_m[0], std::sqrt(0.5), 1e-6);
  int occupied = 0;
  for (double r : h.nearest_m) occupied += std::isfinite(r);
  EXPECT_EQ(occupied, 2);
}

TEST(TruePolarHistogram, KeepsTheNearestAndOnlyWithinMaxRange) {
  // a narrow camera (fx = 100): pixels 1 and 2 look along x/z = 0 and 0.01, both at beta 270-271,
  // in sector 54
  core::Intrinsics K = TinyCamera();
  K.fx_px = K.fy_px = 100.0;
  const RayTable rays = MakeRayTable(K);
  TinyImage img;
  img.Set(1, 3.0f, SemanticClass::kWall);
  img.Set(2, 1.5f, SemanticClass::kPerson);
  const TruePolarHistogram h =
      ComputeTruePolarHistogram(img.clean, img.semantic, rays, LevelCamera(), 4.0, {});
  // the nearer one, at ground distance |(0.015, -1.5)|
  EXPECT_NEAR(h.nearest_m[54], std::hypot(0.015, 1.5), 1e-6);
  // beyond the sensor's 4 m range nothing counts
  TinyImage far;
  far.Set(1, 4.5f, SemanticClass::kWall);
  EXPECT_TRUE(
      std::isinf(ComputeTruePolarHistogram(far.clean, far.semantic, rays, LevelCamera(), 4.0, {})
                     .nearest_m[54]));
}

TEST(TruePolarHistogram, SectorsAgreeWithTheCph) {
  // the truth bins like core::SectorOf (§3.3.1) away from float rounding at the boundaries
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-5.0f, 5.0f);
  const core::PolarHistogramParams params;
  for (int n = 0; n < 20000; ++n) {
    const Eigen::Vector3f p(u(rng), u(rng), u(rng));
    const double beta = std::fmod(std::atan2(p.z(), p.x()) * 180 / M_PI + 360.0, 360.0);
    if (std::abs(beta / 5 - std::round(beta / 5)) < 1e-4) continue;  // on a boundary
    EXPECT_EQ(TrueSectorOf(p.x(), p.z(), 72), core::SectorOf(p, params)) << p.transpose();
  }
  // straight ahead (-z) starts sector 54 (core/polar_histogram.h)
  EXPECT_EQ(TrueSectorOf(0, -1, 72), 54);
  EXPECT_EQ(TrueSectorOf(1, 0, 72), 0);
}

TEST(TruePolarHistogram, RayCastSceneSeesTheBoxNotTheFloor) {
  // a floor and a 1 m wide box whose front face is 2 m ahead of a camera 1 m up, tilted 30 deg
  scenes::Scene scene;
  scene.materials = scenes::BuiltinMaterials();
  scenes::SceneObject floor{
      1, "floor", SemanticClass::kFloor, 0, scenes::MakeFloor({{-5, -1, 5, 8}}), {}};
  scenes::BoxSpec box_spec;
  box_spec.center_bottom_m = {0, 2.25, 0};
  box_spec.size_m = {1.0, 0.5, 0.8};
  scenes::SceneObject box{2, "box", SemanticClass::kFurniture, 0, scenes::MakeBox(box_spec), {}};
  scene.objects = {floor, box};
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  T_world_camera.linear() =
      scenes::RotationWorldCamera(0, 30, 0, scenes::HoldOrientation::kLandscape);
  T_world_camera.translation() = Eigen::Vector3d(0, 0, 1.0);
  const core::Intrinsics K;  // the Phab 2 Pro's, with its distortion
  const renderer::DepthImage clean = renderer::RayCast(scene, K, T_world_camera, 0);
  // the class image, from the object ids
  std::vector<std::uint8_t> semantic(clean.PixelCount(), 0);
  for (std::size_t i = 0; i < semantic.size(); ++i)
    if (const scenes::SceneObject* o = scene.FindObject(clean.object_id[i]))
      semantic[i] = static_cast<std::uint8_t>(o->semantic);
  const Eigen::Matrix3d R_gl_camera = core::RotationGlWorld() * T_world_camera.linear();
  const TruePolarHistogram h =
      ComputeTruePolarHistogram(clean, semantic, MakeRayTable(K), R_gl_camera, 4.0, {});
  // straight ahead (world +y is -z_G: beta 270, sector 54) the face at 2 m, not the nearer floor
  EXPECT_NEAR(h.nearest_m[54], 2.0, 0.01);
  EXPECT_NEAR(h.nearest_m[53], 2.0, 0.01);
  // the face spans beta = atan2(-2, +-0.5): 256 to 284 deg, sectors 51-56; beyond, only floor
  EXPECT_TRUE(std::isfinite(h.nearest_m[51]));
  EXPECT_TRUE(std::isfinite(h.nearest_m[56]));
  EXPECT_TRUE(std::isinf(h.nearest_m[50]));
  EXPECT_TRUE(std::isinf(h.nearest_m[57]));
}

// A corridor floor with a 1 m deep pit from y = 2 to 3 m, its walls objects 2 and 3 the pit's near
// and far walls (class wall, 2 cm thick) with their tops flush with the floor, as corridor_hole's;
// a camera 1 m up, tilted 30 deg, looking along +y.
scenes::Scene PitScene() {
  scenes::Scene scene;
  scene.materials = scenes::BuiltinMaterials();
  scene.objects.push_back({1,
                           "floor",
                           SemanticClass::kFloor,
                           0,
                           scenes::MakeFloor({{-5, -1, 5, 2}, {-5, 3, 5, 8}}),
                           {}});
  for (const double y_m : {1.99, 3.01}) {
    scenes::BoxSpec wall;
    wall.center_bottom_m = {0, y_m, -1.0};
    wall.size_m = {10.0, 0.02, 1.0};
    const auto id = static_cast<std::uint16_t>(scene.objects.size() + 1);
    scene.objects.push_back({id, "pit_wall", SemanticClass::kWall, 0, scenes::MakeBox(wall), {}});
  }
  return scene;
}

struct PitView {
  scenes::Scene scene;
  Eigen::Matrix3d R_gl_camera;
  renderer::DepthImage clean;
  std::vector<std::uint8_t> semantic;
  const core::Intrinsics K;  // the Phab 2 Pro's
  PitView() : PitView(PitScene()) {}
  explicit PitView(scenes::Scene s) : scene(std::move(s)) {
    Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
    T_world_camera.linear() =
        scenes::RotationWorldCamera(0, 30, 0, scenes::HoldOrientation::kLandscape);
    T_world_camera.translation() = Eigen::Vector3d(0, 0, 1.0);
    clean = renderer::RayCast(scene, K, T_world_camera, 0);
    semantic.assign(clean.PixelCount(), 0);
    for (std::size_t i = 0; i < semantic.size(); ++i)
      if (const scenes::SceneObject* o = scene.FindObject(clean.object_id[i]))
        semantic[i] = static_cast<std::uint8_t>(o->semantic);
    R_gl_camera = core::RotationGlWorld() * T_world_camera.linear();
  }
  TruePolarHistogram Truth(const UserFloor& floor) const {
    return ComputeTruePolarHistogram(clean, semantic, MakeRayTable(K), R_gl_camera, 4.0, {}, floor);
  }
};

TEST(TruePolarHistogram, ADropBelowTheFloorIsNoTactileObstacle) {
  const PitView view;
  // without the user's floor every wall pixel counts: the near wall's top 1.98 m ahead
  EXPECT_NEAR(view.Truth({}).nearest_m[54], 1.98, 0.02);
  // 1 m above the floor (UserFloor, issue 24): the flush tops are floor level, the faces below
  // the floor a drop, and nothing ahead is an obstacle to bump into
  const TruePolarHistogram h = view.Truth({1.0, 0.07});
  for (int k = 50; k <= 58; ++k) EXPECT_TRUE(std::isinf(h.nearest_m[k])) << k;
  // the far wall's face inside the pit, 3 m ahead, is the drop ahead
  EXPECT_NEAR(h.drop_nearest_m[54], 3.0, 0.05);
  EXPECT_TRUE(std::isinf(view.Truth({}).drop_nearest_m[54]));  // unknown floor: no drop
}

TEST(TruePolarHistogram, FlushTopsAreFloorLevelFacesAndWallFeetAreNot) {
  // a wall of the corridor 2.5 m high standing on the floor 1.5 m ahead: its foot lies within the
  // band but the wall rises far above it
  scenes::Scene scene = PitScene();
  scenes::BoxSpec wall;
  wall.center_bottom_m = {0, 1.55, 0};
  wall.size_m = {0.6, 0.1, 2.5};
  scene.objects.push_back({4, "wall", SemanticClass::kWall, 0, scenes::MakeBox(wall), {}});
  const PitView view(scene);
  const TruePolarHistogram h = view.Truth({1.0, 0.07});
  const RayTable rays = MakeRayTable(view.K);
  // per object: pixels in view and pixels marked floor level
  std::map<std::uint16_t, std::pair<int, int>> seen;
  int feet = 0, feet_marked = 0, deep = 0, deep_marked = 0;
  for (std::size_t px = 0; px < view.clean.PixelCount(); ++px) {
    const std::uint16_t id = view.clean.object_id[px];
    if (id == 0) continue;
    seen[id].first += 1;
    seen[id].second += h.floor_level[px];
    const Eigen::Vector3f p = view.R_gl_camera.cast<float>() * (view.clean.z_m[px] * rays.rays[px]);
    // the wall's pixels within the 7 cm band above the floor (y = -1 m): its foot
    if (id == 4 && p.y() < -0.93f) ++feet, feet_marked += h.floor_level[px];
    // the far pit wall's face more than 7 cm below the floor
    if (id == 3 && p.y() < -1.07f) ++deep, deep_marked += h.floor_level[px];
  }
  EXPECT_EQ(seen[1].second, seen[1].first);  // the floor itself: floor level everywhere
  EXPECT_GT(feet, 0);                        // the wall's foot is in view
  EXPECT_EQ(feet_marked, 0);                 // but the wall rises 2.5 m: not floor level
  EXPECT_EQ(seen[4].second, 0);
  // the near pit wall (object 2) shows its flush top and no face (it faces away), so all of it
  // is floor level; the far one (3) shows its face, 1 m deep: only its top 7 cm, within the band
  // (as the device's classification takes it), are floor level
  EXPECT_GT(seen[2].first, 0);
  EXPECT_EQ(seen[2].second, seen[2].first);
  EXPECT_GT(deep, 1000);
  EXPECT_EQ(deep_marked, 0);
}

// --- the frame's truth -------------------------------------------------------------------------

// A level frame of the tiny camera without a pose (gravity along +y_C, core::RotationGlCamera
// gives LevelCamera()), its clean depth, and one returned point per listed pixel.
struct TinyFrame {
  core::SensorFrame frame;
  renderer::GroundTruth truth;
  TinyFrame() {
    frame.has_pose = false;
    frame.gravity_camera = {0, 9.81, 0};
    frame.intrinsics = TinyCamera();
    truth.clean = renderer::DepthImage(3, 1);
    truth.semantic.assign(3, 0);
  }
  void Add(int u, float z_m, SemanticClass c, bool flying = false) {
    truth.clean.z_m[u] = z_m;
    truth.semantic[u] = static_cast<std::uint8_t>(c);
    frame.points.push_back({(u - 1.0f) * z_m, 0.0f, z_m, 1.0f});
    truth.points.push_back({static_cast<std::uint32_t>(u), 1, c, scenes::IsWalkable(c), flying});
  }
  FrameTruth Truth() const {
    return MakeFrameTruth(frame, truth, MakeRayTable(frame.intrinsics), 4.0, {}, {});
  }
  // The same camera posed 1 m above the world's floor: the device pose whose camera is
  // LevelCamera() (G <- W <- D <- C, core/frames.h).
  static TinyFrame Posed() {
    TinyFrame f;
    f.frame.has_pose = true;
    f.frame.T_world_device.topLeftCorner<3, 3>() = core::RotationGlWorld().transpose() *
                                                   LevelCamera() *
                                                   core::RotationDeviceCamera().transpose();
    f.frame.T_world_device(2, 3) = 1.0;
    return f;
  }
};

TEST(FrameTruth, ScoresPointsByTheirSurface) {
  TinyFrame f;
  f.Add(0, 0.5f, SemanticClass::kRamp);        // walkable
  f.Add(1, 2.5f, SemanticClass::kStairsDown);  // a step: an obstacle, 2.5 m away
  f.Add(2, 1.0f, SemanticClass::kWall);        // sqrt(2) m away: within 2 m
  f.Add(2, 1.0f, SemanticClass::kWall, true);  // a flying pixel: excluded
  const FrameTruth t = f.Truth();
  ASSERT_EQ(t.points.size(), 4u);
  EXPECT_EQ(t.points[0].kind, TruthKind::kFloor);
  EXPECT_EQ(t.points[1].kind, TruthKind::kObstacle);
  EXPECT_TRUE(t.points[1].step);
  EXPECT_FALSE(t.points[1].near);
  EXPECT_TRUE(t.points[2].near);
  EXPECT_EQ(t.points[3].kind, TruthKind::kExcluded);
  // the optical axis along -z_G: heading 270 (core::HeadingDeg)
  EXPECT_DOUBLE_EQ(t.heading_deg, 270.0);
}

TEST(FrameTruth, AFlushLevelSurfaceOfAnotherClassIsFloor) {
  // a posed level camera 1 m above the floor (translated GL y = -1 is the floor); pixel 1 sees
  // a wall-class hit; the tiny camera's rays all lie in the plane y_C = 0, i.e. at the camera's
  // height, so a hit there is 1 m above the floor: an obstacle
  TinyFrame f = TinyFrame::Posed();
  f.Add(1, 0.9f, SemanticClass::kWall);
  const FrameTruth posed =
      MakeFrameTruth(f.frame, f.truth, MakeRayTable(f.frame.intrinsics), 4.0, {}, {}, 0.0);
  EXPECT_EQ(posed.points[0].kind, TruthKind::kObstacle);
  EXPECT_TRUE(posed.asks_warning);  // 0.9 m ahead, 1 m above the floor
  // the same hit with the floor 1 m higher (z = 1, the camera's height): the wall's only hit in
  // view lies at floor height, so it is floor (a flush top), and no tactile obstacle
  const FrameTruth at_floor =
      MakeFrameTruth(f.frame, f.truth, MakeRayTable(f.frame.intrinsics), 4.0, {}, {}, 1.0);
  EXPECT_EQ(at_floor.points[0].kind, TruthKind::kFloor);
  EXPECT_FALSE(at_floor.asks_warning);  // not above the floor by more than its 7 cm band
}

TEST(FrameTruth, ADropAheadAsksNoWarningButIsNotClear) {
  // the posed level camera of the test above with the floor 0.5 m above its rays' plane: the hit
  // 0.9 m ahead lies 0.5 m below the floor, a drop (of the floor class, walkable)
  TinyFrame f = TinyFrame::Posed();
  f.Add(1, 0.9f, SemanticClass::kFloor);
  const FrameTruth t =
      MakeFrameTruth(f.frame, f.truth, MakeRayTable(f.frame.intrinsics), 4.0, {}, {}, 1.5);
  EXPECT_FALSE(t.asks_warning);  // a drop is no tactile obstacle (issue 24)
  EXPECT_FALSE(t.clear);         // but a vibration for it is no false warning
}

TEST(FrameTruth, TactileVerdictAtOneMetreAndTheMargin) {
  // straight ahead at 0.9 m: a warning; at 1.1 m: none, but not clear (<= 1 m + 0.25 m);
  // at 2.5 m: clear
  for (const auto& [z_m, asks, clear] : std::vector<std::tuple<float, bool, bool>>{
           {0.9f, true, false}, {1.1f, false, false}, {2.5f, false, true}}) {
    TinyFrame f;
    f.Add(1, z_m, SemanticClass::kPerson);
    const FrameTruth t = f.Truth();
    EXPECT_EQ(t.asks_warning, asks) << z_m;
    EXPECT_EQ(t.clear, clear) << z_m;
  }
}

}  // namespace
}  // namespace vwc::eval
