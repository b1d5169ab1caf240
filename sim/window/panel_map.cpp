// Panel 5: the map from above: the scene's footprint, the path walked, where the vibration
// switched on (red), the user and the field-of-view wedge.
#include <algorithm>
#include <cmath>

#include "sim/window/panels.h"

namespace vwc::sim::window {

namespace {

// The map in the rectangle origin + avail: the footprint, the path, the warnings, the user.
void PaintMap(ImDrawList& draw, const Snapshot& s, const UiState& ui, ImVec2 origin, ImVec2 avail) {
  if (s.scene) {
    // the footprint fitted into the panel, north (+y) up
    const Eigen::Vector2f lo = s.scene->min_m, hi = s.scene->max_m;
    const Eigen::Vector2f span = (hi - lo).cwiseMax(Eigen::Vector2f(0.5f, 0.5f));
    const float scale = 0.92f * std::min(avail.x / span.x(), avail.y / span.y());
    const Eigen::Vector2f mid = (lo + hi) / 2;
    auto at = [&](const Eigen::Vector2f& p) {
      return ImVec2(origin.x + avail.x / 2 + (p.x() - mid.x()) * scale,
                    origin.y + avail.y / 2 - (p.y() - mid.y()) * scale);
    };
    // the floor first, then everything on it, low to high
    std::vector<const SceneTriangle*> order;
    const FrameView* shown = ShownFrame(s, ui);
    for (const SceneTriangle& t : s.scene->triangles)
      if (t.semantic != 10) order.push_back(&t);
    if (shown != nullptr)
      for (const SceneTriangle& t : shown->moving) order.push_back(&t);
    std::sort(order.begin(), order.end(), [](const SceneTriangle* a, const SceneTriangle* b) {
      return std::max({a->v[0].z(), a->v[1].z(), a->v[2].z()}) <
             std::max({b->v[0].z(), b->v[1].z(), b->v[2].z()});
    });
    for (const SceneTriangle* t : order)
      draw.AddTriangleFilled(at(t->v[0].head<2>()), at(t->v[1].head<2>()), at(t->v[2].head<2>()),
                             ClassColour(t->semantic));
    // the path, the warnings, the user and the field of view
    for (std::size_t k = 1; k < s.path_m.size(); ++k)
      draw.AddLine(at(s.path_m[k - 1]), at(s.path_m[k]), IM_COL32(255, 255, 255, 200), 2);
    for (const Eigen::Vector2f& w : s.warnings_m)
      draw.AddCircleFilled(at(w), 4, IM_COL32(255, 40, 40, 255));
    if (const FrameView* v = ShownFrame(s, ui)) {
      const ImVec2 u = at(v->position_m.head<2>().cast<float>());
      for (int j = 0; j < 4; ++j) {
        const ImVec2 a = at(v->frustum_m[j].head<2>()), b = at(v->frustum_m[(j + 1) % 4].head<2>());
        draw.AddTriangleFilled(u, a, b, IM_COL32(80, 160, 255, 40));
      }
      draw.AddCircleFilled(u, 6, IM_COL32(80, 160, 255, 255));
    }
  }
}

}  // namespace

void DrawMapPanel(const Snapshot& s, UiState& ui) {
  if (BeginPanel("Map", ui)) {
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    ImGui::InvisibleButton("map_canvas",
                           ImVec2(std::max(20.0f, avail.x), std::max(20.0f, avail.y)));
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->PushClipRect(origin, ImVec2(origin.x + avail.x, origin.y + avail.y), true);
    // no anti-aliased fringes on the meshes: llvmpipe pays per thin triangle (2x the frame)
    const ImDrawListFlags flags = draw->Flags;
    draw->Flags &= ~(ImDrawListFlags_AntiAliasedFill | ImDrawListFlags_AntiAliasedLines);
    // the picture, painted again only when the frame, the path or the place changed
    const FrameView* v = ShownFrame(s, ui);
    CanvasKey key;
    key.Add(s.scene.get()).Add(v).Add(v != nullptr ? v->index : -1).Add(draw->Flags);
    key.Add(s.path_m.size()).Add(s.warnings_m.size());
    if (!s.path_m.empty()) key.Add(s.path_m.back());
    ui.canvases->Draw("map", key, origin, avail, ui.background, draw,
                      [&](ImDrawList& list) { PaintMap(list, s, ui, origin, avail); });
    draw->Flags = flags;
    draw->PopClipRect();
  }
  EndPanel("Map", ui);
}

}  // namespace vwc::sim::window
