#include "sim/window/canvas_cache.h"

#include <imgui_impl_opengl3.h>
#include <imgui_internal.h>

#include <algorithm>
#include <cmath>

namespace vwc::sim::window {

CanvasCache::~CanvasCache() {
  for (auto& [name, e] : entries_) {
    gl_.DeleteFramebuffers(1, &e.framebuffer);
    gl_.DeleteTextures(1, &e.texture);
  }
}

void CanvasCache::NewFrame() {
  ++frame_;
  budget_ = per_frame_;
  // the outdated canvas drawn last frame that has waited longest
  turn_.clear();
  int longest = 0;
  for (const auto& [name, e] : entries_)
    if (e.drawn_frame == frame_ - 1 && e.waiting > longest) longest = e.waiting, turn_ = name;
}

bool CanvasCache::Pending() const {
  return std::any_of(entries_.begin(), entries_.end(), [this](const auto& n) {
    return n.second.waiting > 0 && n.second.drawn_frame == frame_;
  });
}

void CanvasCache::Draw(const std::string& name, const CanvasKey& key, ImVec2 origin, ImVec2 size,
                       ImU32 clear, ImDrawList* target,
                       const std::function<void(ImDrawList&)>& paint) {
  // 1. the canvas on whole pixels, so that the copy lands where the painting would
  const int x0 = static_cast<int>(std::floor(origin.x)),
            y0 = static_cast<int>(std::floor(origin.y));
  const int w = std::max(1, static_cast<int>(std::ceil(origin.x + size.x)) - x0);
  const int h = std::max(1, static_cast<int>(std::ceil(origin.y + size.y)) - y0);
  Entry& e = entries_[name];
  e.gl = &gl_;
  // 2. a texture of that size as the framebuffer to paint in
  const bool moved = e.x0 != x0 || e.y0 != y0 || e.width != w || e.height != h;
  e.drawn_frame = frame_;
  if (e.texture == 0 || e.width != w || e.height != h) {
    if (e.texture == 0) gl_.GenTextures(1, &e.texture), gl_.GenFramebuffers(1, &e.framebuffer);
    gl_.BindTexture(GL_TEXTURE_2D, e.texture);
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, e.framebuffer);
    gl_.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, e.texture, 0);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
  }
  e.x0 = x0, e.y0 = y0, e.width = w, e.height = h;
  // 3. painted again when what it shows changed: at once when it moved, else in its turn
  const bool outdated = e.key != key.bytes();
  const bool my_turn = per_frame_ <= 0 || (budget_ > 0 && (turn_.empty() || turn_ == name));
  if (outdated && !moved && !my_turn) ++e.waiting;
  if (moved || (outdated && my_turn)) {
    --budget_;
    if (turn_ == name) turn_.clear();  // the rest of the budget to whoever comes next
    e.waiting = 0;
    ImDrawList list(ImGui::GetDrawListSharedData());
    list._ResetForNewFrame();
    list.Flags = target->Flags;
    list.PushTextureID(ImGui::GetIO().Fonts->TexID);
    list.PushClipRect(ImVec2(static_cast<float>(x0), static_cast<float>(y0)),
                      ImVec2(static_cast<float>(x0 + w), static_cast<float>(y0 + h)));
    paint(list);
    list._PopUnusedDrawCmd();
    Paint(e, clear, list);
    e.key = key.bytes();
    ++paints_;
  }
  // 4. the copy, in the panel's drawing order
  target->AddCallback(&CanvasCache::Blit, &e);
}

void CanvasCache::Paint(Entry& e, ImU32 clear, ImDrawList& list) {
  ImDrawList* lists[] = {&list};
  ImDrawData data;
  data.Valid = true;
  data.CmdLists = lists;
  data.CmdListsCount = 1;
  data.TotalVtxCount = list.VtxBuffer.Size;
  data.TotalIdxCount = list.IdxBuffer.Size;
  data.DisplayPos = ImVec2(static_cast<float>(e.x0), static_cast<float>(e.y0));
  data.DisplaySize = ImVec2(static_cast<float>(e.width), static_cast<float>(e.height));
  data.FramebufferScale = ImVec2(1, 1);
  const ImVec4 c = ImGui::ColorConvertU32ToFloat4(clear);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, e.framebuffer);
  gl_.Disable(GL_SCISSOR_TEST);
  gl_.Viewport(0, 0, e.width, e.height);
  gl_.ClearColor(c.x, c.y, c.z, c.w);
  gl_.Clear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(&data);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
}

void CanvasCache::Blit(const ImDrawList* list, const ImDrawCmd* cmd) {
  const Entry& e = *static_cast<const Entry*>(cmd->UserCallbackData);
  const GlFunctions& gl = *e.gl;
  // the part within the panel's clip rectangle, in the window's framebuffer (y up)
  const ImDrawData* d = ImGui::GetDrawData();
  const int fb_h = static_cast<int>(d->DisplaySize.y * d->FramebufferScale.y);
  const ImVec4 clip = cmd->ClipRect;
  (void)list;
  const int x0 = std::max(e.x0, static_cast<int>(std::floor(clip.x)));
  const int y0 = std::max(e.y0, static_cast<int>(std::floor(clip.y)));
  const int x1 = std::min(e.x0 + e.width, static_cast<int>(std::ceil(clip.z)));
  const int y1 = std::min(e.y0 + e.height, static_cast<int>(std::ceil(clip.w)));
  if (x1 <= x0 || y1 <= y0) return;
  gl.Disable(GL_SCISSOR_TEST);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, e.framebuffer);
  gl.BlitFramebuffer(x0 - e.x0, e.y0 + e.height - y1, x1 - e.x0, e.y0 + e.height - y0, x0,
                     fb_h - y1, x1, fb_h - y0, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  gl.Enable(GL_SCISSOR_TEST);
}

}  // namespace vwc::sim::window
