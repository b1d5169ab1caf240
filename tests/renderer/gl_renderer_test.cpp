// The OSMesa renderer against analytic surfaces and against the CPU ray caster.
#include "renderer/gl_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/intrinsics.h"
#include "core/units.h"
#include "renderer/depth_image.h"
#include "renderer/ray_caster.h"
#include "scenes/trajectory.h"

namespace vwc::renderer {
namespace {

using core::kDegToRad;

// --- inline geometry ---------------------------------------------------------------------------

// A planar quad a-b-c-d as two triangles.
scenes::TriangleMesh Quad(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                          const Eigen::Vector3f& c, const Eigen::Vector3f& d) {
  scenes::TriangleMesh mesh;
  mesh.vertices = {a, b, c, d};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

// An axis-aligned box between two corners: 8 vertices, 12 triangles.
scenes::TriangleMesh Box(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  scenes::TriangleMesh mesh;
  for (int k = 0; k < 8; ++k)
    mesh.vertices.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(),
                               k & 4 ? hi.z() : lo.z());
  mesh.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return mesh;
}

// A vertical prism with `segments` sides (a cylinder-ish pole or bin), with both caps.
scenes::TriangleMesh Prism(const Eigen::Vector3f& center_bottom, float radius_m, float height_m,
                           int segments) {
  scenes::TriangleMesh mesh;
  for (int k = 0; k < segments; ++k) {
    const float a = 2.0f * float(M_PI) * float(k) / float(segments);
    const Eigen::Vector3f rim =
        center_bottom + radius_m * Eigen::Vector3f(std::cos(a), std::sin(a), 0);
    mesh.vertices.push_back(rim);
    mesh.vertices.push_back(rim + Eigen::Vector3f(0, 0, height_m));
  }
  const int bottom = int(mesh.vertices.size());
  mesh.vertices.push_back(center_bottom);
  mesh.vertices.push_back(center_bottom + Eigen::Vector3f(0, 0, height_m));
  for (int k = 0; k < segments; ++k) {
    const int i = 2 * k, j = 2 * ((k + 1) % segments);
    mesh.triangles.push_back({i, j, j + 1});
    mesh.triangles.push_back({i, j + 1, i + 1});
    mesh.triangles.push_back({bottom, j, i});
    mesh.triangles.push_back({bottom + 1, i + 1, j + 1});
  }
  return mesh;
}

// The same surface wound the other way round (its front faces turned inside out).
scenes::TriangleMesh Flipped(scenes::TriangleMesh mesh) {
  for (Eigen::Vector3i& tri : mesh.triangles) std::swap(tri[1], tri[2]);
  return mesh;
}

scenes::SceneObject Object(std::uint16_t id, scenes::TriangleMesh mesh,
                           scenes::Motion motion = {}) {
  scenes::SceneObject object;
  object.id = id;
  object.name = "object" + std::to_string(id);
  object.mesh = std::move(mesh);
  object.motion = std::move(motion);
  return object;
}

// A wall facing the camera: the plane y = distance, 20 m x 20 m around the optical axis.
scenes::Scene WallScene(float distance_m) {
  scenes::Scene scene;
  scene.objects.push_back(Object(1, Quad({-10, distance_m, -10}, {10, distance_m, -10},
                                         {10, distance_m, 10}, {-10, distance_m, 10})));
  return scene;
}

// A floor z = 0, 40 m x 35 m in front of the camera.
scenes::Scene FloorScene() {
  scenes::Scene scene;
  scene.objects.push_back(Object(1, Quad({-20, -5, 0}, {20, -5, 0}, {20, 30, 0}, {-20, 30, 0})));
  return scene;
}

// A small room: floor, two walls, a box, a prism, a thin pole and a person-sized box walking
// across the view from x = -1.5 m to x = 1.5 m in 4 s.
scenes::Scene ClutteredScene() {
  scenes::Scene scene;
  scene.objects.push_back(Object(1, Quad({-4, -2, 0}, {4, -2, 0}, {4, 8, 0}, {-4, 8, 0})));
  scene.objects.push_back(Object(2, Quad({-4, 6, 0}, {4, 6, 0}, {4, 6, 2.6f}, {-4, 6, 2.6f})));
  scene.objects.push_back(
      Object(3, Quad({2.5f, -2, 0}, {2.5f, 8, 0}, {2.5f, 8, 2.6f}, {2.5f, -2, 2.6f})));
  scene.objects.push_back(Object(4, Box({-1.2f, 2.5f, 0}, {-0.4f, 3.1f, 0.75f})));
  scene.objects.push_back(Object(5, Prism({0.8f, 3.5f, 0}, 0.25f, 0.9f, 12)));
  scene.objects.push_back(Object(6, Prism({0.1f, 4.5f, 0}, 0.03f, 2.0f, 8)));
  scenes::Motion walk;
  walk.waypoints = {{0.0, {-1.5, 2.0}}, {4.0, {1.5, 2.0}}};
  scene.objects.push_back(Object(7, Box({-0.2f, -0.15f, 0}, {0.2f, 0.15f, 1.75f}), walk));
  return scene;
}

// T_world_camera for a camera at `position` with heading, tilt and roll, image upright.
Eigen::Isometry3d CameraPose(const Eigen::Vector3d& position_m, double yaw_deg, double tilt_deg,
                             double roll_deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      scenes::RotationWorldCamera(yaw_deg, tilt_deg, roll_deg, scenes::HoldOrientation::kLandscape);
  T.translation() = position_m;
  return T;
}

// The renderer on OSMesa (no display or GPU needed). Where it cannot open its context, or a shader
// fails to compile, the constructor throws and the test fails with that message: it never skips
// (a skip would pass a broken install; DESIGN.md, "Conventions").
std::unique_ptr<GlRenderer> MakeRenderer(const scenes::Scene& scene) {
  return std::make_unique<GlRenderer>(scene, SensorProfile{});
}

// --- analytic surfaces ------------------------------------------------------------------------

// Every pixel of a wall filling the view lies at the wall's distance along the optical axis.
void ExpectWallAt(const DepthImage& image, double distance_m) {
  const core::Intrinsics K;
  ASSERT_EQ(image.width_px, K.width_px);
  ASSERT_EQ(image.height_px, K.height_px);
  for (int v = 0; v < image.height_px; ++v) {
    for (int u = 0; u < image.width_px; ++u) {
      const std::size_t i = image.Index(u, v);
      ASSERT_EQ(image.object_id[i], 1) << "pixel " << u << ", " << v;
      // 1 mm: the clean-depth accuracy issue 2 asks for
      ASSERT_NEAR(image.z_m[i], distance_m, 1e-3) << "pixel " << u << ", " << v;
      // the wall's normal is the optical axis: |cos| = 1 / |PixelRay|
      const double cos_expected = 1.0 / core::PixelRay(K, Eigen::Vector2d(u, v)).norm();
      // 1e-4: a float image, well inside what the noise model can tell apart
      ASSERT_NEAR(image.cos_incidence[i], cos_expected, 1e-4) << "pixel " << u << ", " << v;
    }
  }
}

// A floor seen from height h with tilt p: the ray (x, y, 1) of a pixel goes down by
// y cos p + sin p per unit of depth (camera y is "down" turned by the tilt), so it meets the
// floor at z = h / (y cos p + sin p), at |cos| = (y cos p + sin p) / |ray|.
void ExpectFloorFrom(const DepthImage& image, double height_m, double tilt_deg) {
  const core::Intrinsics K;
  const double p = tilt_deg * kDegToRad;
  for (int v = 0; v < image.height_px; ++v) {
    for (int u = 0; u < image.width_px; ++u) {
      const Eigen::Vector3d ray = core::PixelRay(K, Eigen::Vector2d(u, v));
      const double descent = ray.y() * std::cos(p) + std::sin(p);
      const std::size_t i = image.Index(u, v);
      // the top rows look 7 deg below the horizon at 30 deg tilt: every pixel sees the floor
      ASSERT_EQ(image.object_id[i], 1) << "pixel " << u << ", " << v;
      // 1 mm: the clean-depth accuracy issue 2 asks for
      ASSERT_NEAR(image.z_m[i], height_m / descent, 1e-3) << "pixel " << u << ", " << v;
      // 1e-4: a float image, well inside what the noise model can tell apart
      ASSERT_NEAR(image.cos_incidence[i], descent / ray.norm(), 1e-4) << "pixel " << u << ", " << v;
    }
  }
}

TEST(DepthImage, StartsEmpty) {
  const DepthImage image(4, 3);
  ASSERT_EQ(image.PixelCount(), 12u);  // 4 x 3
  for (std::size_t i = 0; i < image.PixelCount(); ++i) {
    EXPECT_TRUE(std::isnan(image.z_m[i]));  // NaN: nothing hit
    EXPECT_EQ(image.cos_incidence[i], 0.0f);
    EXPECT_EQ(image.object_id[i], 0);  // 0: no object
  }
}

TEST(GlRenderer, DepthMatchesAnalyticWallAt4m) {
  const scenes::Scene scene = WallScene(4.0f);
  const auto renderer = MakeRenderer(scene);
  // camera at 1 m looking straight along +y at the wall 4 m away
  ExpectWallAt(renderer->Render(CameraPose({0, 0, 1}, 0, 0, 0), 0.0), 4.0);
}

TEST(RayCaster, DepthMatchesAnalyticWallAt4m) {
  const scenes::Scene scene = WallScene(4.0f);
  ExpectWallAt(RayCast(scene, core::Intrinsics{}, CameraPose({0, 0, 1}, 0, 0, 0), 0.0), 4.0);
}

TEST(GlRenderer, DepthMatchesAnalyticFloorFrom1mAt30DegTilt) {
  const scenes::Scene scene = FloorScene();
  const auto renderer = MakeRenderer(scene);
  // the thesis's holding pose: 1 m above the floor, 30 deg down (§3.1)
  ExpectFloorFrom(renderer->Render(CameraPose({0, 0, 1}, 0, 30, 0), 0.0), 1.0, 30.0);
}

TEST(RayCaster, DepthMatchesAnalyticFloorFrom1mAt30DegTilt) {
  const scenes::Scene scene = FloorScene();
  ExpectFloorFrom(RayCast(scene, core::Intrinsics{}, CameraPose({0, 0, 1}, 0, 30, 0), 0.0), 1.0,
                  30.0);
}

TEST(GlRenderer, EmptySceneHitsNothing) {
  const scenes::Scene scene;
  const auto renderer = MakeRenderer(scene);
  const DepthImage image = renderer->Render(CameraPose({0, 0, 1}, 0, 30, 0), 0.0);
  for (std::size_t i = 0; i < image.PixelCount(); ++i) {
    EXPECT_TRUE(std::isnan(image.z_m[i]));  // NaN: nothing hit
    EXPECT_EQ(image.object_id[i], 0);       // 0: no object
  }
}

// Open and inside-out meshes are drawn two-sided (only closed outward meshes are culled).
TEST(GlRenderer, DrawsBackFacesOfOpenAndInsideOutMeshes) {
  // a wall quad facing away from the camera, and an inside-out box in front of it
  scenes::Scene scene;
  scene.objects.push_back(Object(1, Flipped(WallScene(4.0f).objects[0].mesh)));
  scene.objects.push_back(Object(2, Flipped(Box({-0.5f, 2.0f, 0.5f}, {0.5f, 2.5f, 1.5f}))));
  const auto renderer = MakeRenderer(scene);
  const DepthImage image = renderer->Render(CameraPose({0, 0, 1}, 0, 0, 0), 0.0);
  int wall = 0, box = 0;
  for (std::size_t i = 0; i < image.PixelCount(); ++i) {
    ASSERT_NE(image.object_id[i], 0);  // the wall fills the view
    // the camera on the box's axis sees only its face at y = 2 m (its sides hide behind it);
    // culling that face as a back face would show the far face at 2.5 m instead
    const double expected_m = image.object_id[i] == 1 ? 4.0 : 2.0;
    ASSERT_NEAR(image.z_m[i], expected_m, 1e-3);  // 1 mm: issue 2
    (image.object_id[i] == 1 ? wall : box) += 1;
  }
  // the box, 1 m wide at 2 m, covers about (216 px / 2)^2 = 108 x 108 px (fx = 216 px)
  EXPECT_GT(box, 80 * 80);
  EXPECT_GT(wall, 0);
}

// --- GL against the ray caster ----------------------------------------------------------------

struct Agreement {
  int both_hit = 0, depth_within_2mm = 0;
  int mask_agree = 0, pixels = 0;
  int interior = 0, interior_id_mismatch = 0;
};

// A ray-cast pixel away from edges: its 3 x 3 neighbourhood holds one id.
bool UniformNeighbourhood(const DepthImage& image, int u, int v) {
  const std::uint16_t id = image.object_id[image.Index(u, v)];
  for (int dv = -1; dv <= 1; ++dv)
    for (int du = -1; du <= 1; ++du)
      if (image.object_id[image.Index(u + du, v + dv)] != id) return false;
  return true;
}

Agreement Compare(const DepthImage& gl, const DepthImage& reference) {
  Agreement a;
  for (int v = 0; v < gl.height_px; ++v) {
    for (int u = 0; u < gl.width_px; ++u) {
      const std::size_t i = gl.Index(u, v);
      const bool gl_hit = gl.object_id[i] != 0, ref_hit = reference.object_id[i] != 0;
      ++a.pixels;
      a.mask_agree += gl_hit == ref_hit;
      if (gl_hit && ref_hit) {
        ++a.both_hit;
        a.depth_within_2mm += std::abs(gl.z_m[i] - reference.z_m[i]) <= 2e-3f;
      }
      const bool inside = u > 0 && v > 0 && u + 1 < gl.width_px && v + 1 < gl.height_px;
      if (inside && UniformNeighbourhood(reference, u, v)) {
        ++a.interior;
        a.interior_id_mismatch += gl.object_id[i] != reference.object_id[i];
      }
    }
  }
  return a;
}

struct View {
  Eigen::Vector3d position_m;
  double yaw_deg, tilt_deg, roll_deg, t_s;
};

TEST(GlRenderer, AgreesWithRayCasterOnClutteredScene) {
  const scenes::Scene scene = ClutteredScene();
  const auto renderer = MakeRenderer(scene);
  // the holding pose, a turn with roll, a steep look down, the walker at two times
  const std::vector<View> views = {
      {{0, 0, 1.0}, 0, 30, 0, 0.0},       {{0.3, 0.5, 1.2}, 15, 20, 12, 1.0},
      {{-0.5, 1, 0.9}, -25, 45, -8, 2.0}, {{0, 0, 1.3}, 5, 10, 25, 1.5},
      {{0, 0, 1.0}, 0, 15, 0, 2.5},
  };
  for (const View& view : views) {
    const Eigen::Isometry3d T =
        CameraPose(view.position_m, view.yaw_deg, view.tilt_deg, view.roll_deg);
    const Agreement a =
        Compare(renderer->Render(T, view.t_s), RayCast(scene, core::Intrinsics{}, T, view.t_s));
    SCOPED_TRACE("view yaw " + std::to_string(view.yaw_deg) + " t " + std::to_string(view.t_s));
    ASSERT_GT(a.both_hit, a.pixels / 2);  // the views look into the room
    // issue 2: clean depth within 2 mm on >= 99 % of the pixels both hit
    EXPECT_GE(a.depth_within_2mm, 0.99 * a.both_hit);
    // issue 2: the hit masks agree on >= 99 % of the pixels
    EXPECT_GE(a.mask_agree, 0.99 * a.pixels);
    // issue 2: identical ids away from edges
    EXPECT_EQ(a.interior_id_mismatch, 0) << "of " << a.interior << " interior pixels";
  }
}

// The walker's pixels, by column: mean column of the moving body's id.
double MeanColumnOf(const DepthImage& image, std::uint16_t id) {
  double sum = 0;
  int count = 0;
  for (int v = 0; v < image.height_px; ++v)
    for (int u = 0; u < image.width_px; ++u)
      if (image.object_id[image.Index(u, v)] == id) sum += u, ++count;
  return count > 0 ? sum / count : NAN;
}

TEST(GlRenderer, MovingBodyIsPlacedAtTheRenderTime) {
  const scenes::Scene scene = ClutteredScene();
  const auto renderer = MakeRenderer(scene);
  const Eigen::Isometry3d T = CameraPose({0, 0, 1}, 0, 15, 0);
  // the walker (id 7) is at x = -0.75 m at t = 1 s and +0.75 m at t = 3 s (ClutteredScene: -1.5
  // to 1.5 m in 4 s)
  const double left_u = MeanColumnOf(renderer->Render(T, 1.0), 7);
  const double right_u = MeanColumnOf(renderer->Render(T, 3.0), 7);
  // landscape: image x is world x, so it moves right in the image
  EXPECT_LT(left_u, right_u);
  // and where the ray caster sees it (1 px: the edges are resampled)
  EXPECT_NEAR(left_u, MeanColumnOf(RayCast(scene, core::Intrinsics{}, T, 1.0), 7), 1.0);
  EXPECT_NEAR(right_u, MeanColumnOf(RayCast(scene, core::Intrinsics{}, T, 3.0), 7), 1.0);
}

TEST(GlRenderer, HitPointsReprojectOntoTheirPixels) {
  const scenes::Scene scene = ClutteredScene();
  const auto renderer = MakeRenderer(scene);
  const core::Intrinsics K;
  const DepthImage image = renderer->Render(CameraPose({0.3, 0.5, 1.2}, 15, 20, 12), 1.0);
  int hits = 0;
  for (int v = 0; v < image.height_px; ++v) {
    for (int u = 0; u < image.width_px; ++u) {
      const float z = image.z_m[image.Index(u, v)];
      if (std::isnan(z)) continue;
      ++hits;
      const auto pixel = core::Project(K, z * core::PixelRay(K, Eigen::Vector2d(u, v)));
      ASSERT_TRUE(pixel.has_value());
      // 0.01 px: the reprojection tolerance of issue 2
      ASSERT_NEAR(pixel->x(), u, 0.01);
      ASSERT_NEAR(pixel->y(), v, 0.01);
    }
  }
  EXPECT_GT(hits, 0);
}

TEST(GlRenderer, RenderersWorkOnSeparateThreads) {
  const scenes::Scene scene = ClutteredScene();
  const auto first = MakeRenderer(scene);
  const auto second = MakeRenderer(scene);
  const Eigen::Isometry3d T = CameraPose({0, 0, 1}, 0, 30, 0);
  const DepthImage expected = first->Render(T, 1.0);
  // both renderers at once, each on its own thread
  DepthImage a, b;
  std::thread ta([&] {
    for (int k = 0; k < 20; ++k) a = first->Render(T, 1.0);
  });
  std::thread tb([&] {
    for (int k = 0; k < 20; ++k) b = second->Render(T, 1.0);
  });
  ta.join();
  tb.join();
  // the same scene and pose give the same image, bit for bit
  EXPECT_EQ(a.object_id, expected.object_id);
  EXPECT_EQ(b.object_id, expected.object_id);
  for (std::size_t i = 0; i < expected.PixelCount(); ++i) {
    if (std::isnan(expected.z_m[i])) continue;
    ASSERT_EQ(a.z_m[i], expected.z_m[i]);
    ASSERT_EQ(b.z_m[i], expected.z_m[i]);
  }
}

}  // namespace
}  // namespace vwc::renderer
