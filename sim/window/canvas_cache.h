// A panel's drawing kept in a texture (issue 12's frame time on llvmpipe): painted again only
// when what it shows changed (its key: the frame, the camera, the place), and copied onto the
// window (glBlitFramebuffer, no shading) in every other UI frame. The device frame changes at
// 5 Hz (§3.1) while the UI runs at 60 frames/s, so most frames copy. A new device frame changes
// every canvas at once; to keep that UI frame short, at most `paints_per_frame` canvases are
// painted again per UI frame (the one that waited longest first) and the others copy their last
// painting until their turn comes, a few UI frames (~17 ms each) later.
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
  // paints_per_frame: repaintings per UI frame of canvases whose key changed; 0: no limit (every
  // canvas up to date in every frame, as headless screenshots need). A canvas that moved or
  // changed size is always painted at once.
  CanvasCache(const GlFunctions& gl, int paints_per_frame)
      : gl_(gl), per_frame_(paints_per_frame) {}
  ~CanvasCache();
  CanvasCache(const CanvasCache&) = delete;
  CanvasCache& operator=(const CanvasCache&) = delete;
  // Puts the canvas `name` (screen rectangle origin + size) into `target` at this point of its
  // drawing: `paint` draws it anew (in screen coordinates, on `clear`) when `key` differs from
  // the last painting or the rectangle moved, else the last painting is copied. What the
  // window shows is the same either way.
  void Draw(const std::string& name, const CanvasKey& key, ImVec2 origin, ImVec2 size, ImU32 clear,
            ImDrawList* target, const std::function<void(ImDrawList&)>& paint);
  // At the start of each UI frame: the budget anew, and whose turn it is.
  void NewFrame();
  // Whether a canvas still shows an older painting than its key asks for (draw another frame).
  bool Pending() const;
  // Paintings so far (the bench reports them).
  long paints() const { return paints_; }

 private:
  struct Entry {
    const GlFunctions* gl = nullptr;
    unsigned texture = 0, framebuffer = 0;
    int x0 = 0, y0 = 0, width = 0, height = 0;  // where on the window, pixels
    std::string key;
    int waiting = 0;        // UI frames it has shown an outdated painting
    long drawn_frame = -1;  // the last UI frame it was drawn in
  };
  static void Blit(const ImDrawList* list, const ImDrawCmd* cmd);
  void Paint(Entry& e, ImU32 clear, ImDrawList& list);
  const GlFunctions& gl_;
  std::map<std::string, Entry> entries_;
  long paints_ = 0;
  int per_frame_ = 0;
  int budget_ = 0;    // repaintings left in this UI frame
  long frame_ = 0;    // UI frames so far
  std::string turn_;  // the canvas that waited longest: its repainting comes first
};

}  // namespace vwc::sim::window
