// A panel's drawing kept in a texture (issue 12's frame time on llvmpipe): painted again only
// when what it shows changed (its key: the frame, the camera, the place), and copied onto the
// window (glBlitFramebuffer, no shading) in every other UI frame. The device frame changes at
// 5 Hz (§3.1) while the UI runs at 60 frames/s, so most frames copy.
#pragma once

#include <imgui.h>

#include <functional>
#include <map>
#include <string>

#include "sim/window/gl_functions.h"

namespace vwc::sim::window {

// Builds a canvas's key from the values its picture depends on (their bytes).
class CanvasKey {
 public:
  template <typename T>
  CanvasKey& Add(const T& value) {
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof value);
    return *this;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class CanvasCache {
 public:
  explicit CanvasCache(const GlFunctions& gl) : gl_(gl) {}
  ~CanvasCache();
  CanvasCache(const CanvasCache&) = delete;
  CanvasCache& operator=(const CanvasCache&) = delete;
  // Puts the canvas `name` (screen rectangle origin + size) into `target` at this point of its
  // drawing: `paint` draws it anew (in screen coordinates, on `clear`) when `key` differs from
  // the last painting or the rectangle moved, else the last painting is copied. What the
  // window shows is the same either way.
  void Draw(const std::string& name, const CanvasKey& key, ImVec2 origin, ImVec2 size, ImU32 clear,
            ImDrawList* target, const std::function<void(ImDrawList&)>& paint);
  // Paintings so far (the bench reports them).
  long paints() const { return paints_; }

 private:
  struct Entry {
    const GlFunctions* gl = nullptr;
    unsigned texture = 0, framebuffer = 0;
    int x0 = 0, y0 = 0, width = 0, height = 0;  // where on the window, pixels
    std::string key;
  };
  static void Blit(const ImDrawList* list, const ImDrawCmd* cmd);
  void Paint(Entry& e, ImU32 clear, ImDrawList& list);
  const GlFunctions& gl_;
  std::map<std::string, Entry> entries_;
  long paints_ = 0;
};

}  // namespace vwc::sim::window
