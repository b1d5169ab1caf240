// Panel 1: the world in 3D: the scene's meshes flat-shaded (walls as edges, no ceiling), the
// phone and its view frustum, the labelled point cloud (floor green, obstacles red to yellow by
// distance, §4.3.1) and the fitted floor plane. Drawn with ImGui's draw list (painter's
// algorithm, far triangles first). Drag: orbit; right drag: pan; wheel: zoom; F: follow the user.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "core/units.h"
#include "sim/window/panels.h"

namespace vwc::sim::window {

namespace {

using core::kDegToRadF;
constexpr float kFovDeg = 60;  // the view's vertical field of view
constexpr float kNearM = 0.1f;

struct Camera {
  Eigen::Matrix3f R;  // world to camera: x right, y down, z forward
  Eigen::Vector3f eye;
  ImVec2 centre;
  float focal_px;
  bool Project(const Eigen::Vector3f& p, ImVec2& out, float& depth) const {
    const Eigen::Vector3f q = R * (p - eye);
    depth = q.z();
    if (depth < kNearM) return false;
    out = ImVec2(centre.x + focal_px * q.x() / depth, centre.y + focal_px * q.y() / depth);
    return true;
  }
};

Camera OrbitCamera(const UiState& ui, ImVec2 origin, ImVec2 size) {
  const float yaw = ui.orbit_yaw_deg * kDegToRadF, pitch = ui.orbit_pitch_deg * kDegToRadF;
  Camera c;
  const Eigen::Vector3f back(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                             std::sin(pitch));
  c.eye = ui.target_m + ui.distance_m * back;
  const Eigen::Vector3f forward = -back;
  const Eigen::Vector3f right = forward.cross(Eigen::Vector3f::UnitZ()).normalized();
  const Eigen::Vector3f down = forward.cross(right);
  c.R.row(0) = right, c.R.row(1) = down, c.R.row(2) = forward;
  c.centre = ImVec2(origin.x + size.x / 2, origin.y + size.y / 2);
  c.focal_px = size.y / 2 / std::tan(kFovDeg / 2 * kDegToRadF);
  return c;
}

struct Face {
  float depth;
  bool wall;
  ImVec2 p[3];
  ImU32 colour;
};

// The world as seen by `cam`: the meshes, the floor plane, the cloud, the phone.
// The cloud's 2 x 2 pixel dots (ImGui's AddRectFilled about each point, the same pixels) splatted
// into an RGBA image of the canvas `rect` (x0, y0, width, height): one rectangle for llvmpipe
// instead of two thin triangles a point (~12000 of the ~13300 the view had).
std::vector<std::uint8_t> SplatCloud(const FrameView& v, const Camera& cam,
                                     const std::array<int, 4>& rect) {
  const int w = rect[2], h = rect[3];
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(w) * h * 4, 0);
  for (const CloudPoint& p : v.cloud) {
    ImVec2 q;
    float d = 0;
    if (!cam.Project(p.world_m, q, d)) continue;
    // the pixels whose centres lie in [q - 1, q + 1) (OpenGL's fill rule for the rectangle)
    const int i0 = static_cast<int>(std::ceil(q.x - 1.5f)) - rect[0];
    const int j0 = static_cast<int>(std::ceil(q.y - 1.5f)) - rect[1];
    const int i1 = static_cast<int>(std::ceil(q.x + 0.5f)) - rect[0];
    const int j1 = static_cast<int>(std::ceil(q.y + 0.5f)) - rect[1];
    for (int j = std::max(0, j0); j < std::min(h, j1); ++j)
      for (int i = std::max(0, i0); i < std::min(w, i1); ++i) {
        std::uint8_t* px = &rgba[(static_cast<std::size_t>(j) * w + i) * 4];
        px[0] = p.colour.r, px[1] = p.colour.g, px[2] = p.colour.b, px[3] = 255;
      }
  }
  return rgba;
}

void PaintWorld(ImDrawList& draw, const Snapshot& s, const FrameView* v, const Camera& cam,
                UiState& ui, const std::array<int, 4>& rect) {
  // the meshes, far first, shaded by the angle to the light
  std::vector<Face> faces;
  if (s.scene) {
    const Eigen::Vector3f light = Eigen::Vector3f(0.3f, -0.5f, 0.8f).normalized();
    std::vector<const SceneTriangle*> all;
    for (const SceneTriangle& t : s.scene->triangles) all.push_back(&t);
    if (v != nullptr)
      for (const SceneTriangle& t : v->moving) all.push_back(&t);
    for (const SceneTriangle* tp : all) {
      const SceneTriangle& t = *tp;
      if (t.semantic == 10) continue;  // the ceiling would hide the room
      Face f;
      float depth = 0, d = 0;
      bool visible = true;
      for (int j = 0; j < 3 && visible; ++j) visible = cam.Project(t.v[j], f.p[j], d), depth += d;
      if (!visible) continue;
      const Eigen::Vector3f n = (t.v[1] - t.v[0]).cross(t.v[2] - t.v[0]).normalized();
      const float shade = 0.45f + 0.55f * std::abs(n.dot(light));
      f.colour = ClassColour(t.semantic, shade);
      f.depth = depth / 3;
      // walls as edges only: the room stays visible from any side, and llvmpipe fills less
      f.wall = t.semantic == 2;
      faces.push_back(f);
    }
  }
  std::sort(faces.begin(), faces.end(),
            [](const Face& a, const Face& b) { return a.depth > b.depth; });
  for (const Face& f : faces)
    if (f.wall)
      draw.AddTriangle(f.p[0], f.p[1], f.p[2], IM_COL32(170, 170, 165, 110));
    else
      draw.AddTriangleFilled(f.p[0], f.p[1], f.p[2], f.colour);
  if (v != nullptr) {
    // the fitted floor plane: a 3 m square about the user
    if (v->floor_plane_z_m) {
      const float z = static_cast<float>(*v->floor_plane_z_m);
      const Eigen::Vector3f c(static_cast<float>(v->position_m.x()),
                              static_cast<float>(v->position_m.y()), z);
      ImVec2 q[4];
      float d = 0;
      const float dx[4] = {-1.5f, 1.5f, 1.5f, -1.5f}, dy[4] = {-1.5f, -1.5f, 1.5f, 1.5f};
      bool ok = true;
      for (int j = 0; j < 4; ++j)
        ok = ok && cam.Project(c + Eigen::Vector3f(dx[j], dy[j], 0), q[j], d);
      if (ok) {
        draw.AddQuadFilled(q[0], q[1], q[2], q[3], IM_COL32(40, 200, 40, 45));
        draw.AddQuad(q[0], q[1], q[2], q[3], IM_COL32(40, 220, 40, 160));
      }
    }
    // the labelled cloud
    static long splats = 0;  // the image's version: a new one at each painting
    const ImTextureID cloud =
        ui.textures->Get("world_cloud", ++splats, rect[2], rect[3], SplatCloud(*v, cam, rect));
    draw.AddImage(
        cloud, ImVec2(static_cast<float>(rect[0]), static_cast<float>(rect[1])),
        ImVec2(static_cast<float>(rect[0] + rect[2]), static_cast<float>(rect[1] + rect[3])));
    // the phone and its frustum
    ImVec2 eye, corner[4];
    float d = 0;
    if (cam.Project(v->position_m.cast<float>(), eye, d)) {
      bool ok = true;
      for (int j = 0; j < 4; ++j) ok = ok && cam.Project(v->frustum_m[j], corner[j], d);
      if (ok)
        for (int j = 0; j < 4; ++j) {
          draw.AddLine(eye, corner[j], IM_COL32(255, 255, 255, 200), 1.5f);
          draw.AddLine(corner[j], corner[(j + 1) % 4], IM_COL32(255, 255, 255, 200), 1.5f);
        }
      draw.AddRectFilled(ImVec2(eye.x - 5, eye.y - 5), ImVec2(eye.x + 5, eye.y + 5),
                         IM_COL32(80, 160, 255, 255));
    }
  }
}

}  // namespace

void DrawWorldPanel(const Snapshot& s, UiState& ui) {
  if (BeginPanel("World", ui)) {
    const FrameView* v = ShownFrame(s, ui);
    ImGui::Checkbox("follow the user (F)", &ui.follow);
    ImGui::SameLine();
    ImGui::TextDisabled("drag: orbit, right drag: pan, wheel: zoom");
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const ImVec2 size(std::max(50.0f, ImGui::GetContentRegionAvail().x),
                      std::max(50.0f, ImGui::GetContentRegionAvail().y));
    ImGui::InvisibleButton("world_canvas", size,
                           ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
    // the mouse: orbit, pan, zoom
    const ImGuiIO& io = ImGui::GetIO();
    if (ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Left))
      ui.orbit_yaw_deg -= io.MouseDelta.x * 0.3f,
          ui.orbit_pitch_deg = std::clamp(ui.orbit_pitch_deg + io.MouseDelta.y * 0.3f, 5.0f, 89.0f);
    if (ImGui::IsItemHovered() && io.MouseWheel != 0)
      ui.distance_m = std::clamp(ui.distance_m * std::pow(0.9f, io.MouseWheel), 0.5f, 60.0f);
    if (v != nullptr && ui.follow)
      ui.target_m = v->position_m.cast<float>() - Eigen::Vector3f(0, 0, 0.6f);
    Camera cam = OrbitCamera(ui, origin, size);
    if (ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Right)) {
      ui.follow = false;
      const float k = ui.distance_m / cam.focal_px;
      ui.target_m -= k * (io.MouseDelta.x * cam.R.row(0).transpose() -
                          io.MouseDelta.y * Eigen::Vector3f(cam.R(0, 1), -cam.R(0, 0), 0));
    }
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->PushClipRect(origin, ImVec2(origin.x + size.x, origin.y + size.y), true);
    // no anti-aliased fringes on the meshes: llvmpipe pays per thin triangle (2x the frame)
    const ImDrawListFlags flags = draw->Flags;
    draw->Flags &= ~(ImDrawListFlags_AntiAliasedFill | ImDrawListFlags_AntiAliasedLines);
    // the picture, painted again only when the frame or the camera changed
    CanvasKey key;
    key.Add(s.scene.get()).Add(v).Add(v != nullptr ? v->index : -1);
    key.Add(v != nullptr ? v->time_s : 0.0).Add(cam.R).Add(cam.eye).Add(cam.centre);
    key.Add(cam.focal_px).Add(draw->Flags);
    ui.canvases->Draw("world", key, origin, size, ui.background, draw, [&](ImDrawList& list) {
      const ImVec2 lo = list.GetClipRectMin(), hi = list.GetClipRectMax();
      const std::array<int, 4> rect = {static_cast<int>(lo.x), static_cast<int>(lo.y),
                                       static_cast<int>(hi.x - lo.x),
                                       static_cast<int>(hi.y - lo.y)};
      PaintWorld(list, s, v, cam, ui, rect);
    });
    draw->Flags = flags;
    draw->PopClipRect();
  }
  EndPanel("World", ui);
}

}  // namespace vwc::sim::window
