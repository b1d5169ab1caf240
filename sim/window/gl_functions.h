// The few OpenGL functions the window calls itself (textures, read-back, the
// cached canvases' framebuffers), looked up through GLFW
// in the window's own context. Never linked by name: the vwc process also holds OSMesa (the
// renderer's), whose gl* symbols would take the calls to the wrong driver.
#pragma once

#define GLFW_INCLUDE_NONE
#include <GL/glcorearb.h>

namespace vwc::sim::window {

struct GlFunctions {
  PFNGLGENTEXTURESPROC GenTextures = nullptr;
  PFNGLDELETETEXTURESPROC DeleteTextures = nullptr;
  PFNGLBINDTEXTUREPROC BindTexture = nullptr;
  PFNGLTEXPARAMETERIPROC TexParameteri = nullptr;
  PFNGLTEXIMAGE2DPROC TexImage2D = nullptr;
  PFNGLPIXELSTOREIPROC PixelStorei = nullptr;
  PFNGLREADPIXELSPROC ReadPixels = nullptr;
  PFNGLREADBUFFERPROC ReadBuffer = nullptr;
  PFNGLVIEWPORTPROC Viewport = nullptr;
  PFNGLCLEARCOLORPROC ClearColor = nullptr;
  PFNGLCLEARPROC Clear = nullptr;
  PFNGLFINISHPROC Finish = nullptr;
  PFNGLGETSTRINGPROC GetString = nullptr;
  // the cached canvases (sim/window/canvas_cache.h): a texture as a framebuffer, copied out
  PFNGLGENFRAMEBUFFERSPROC GenFramebuffers = nullptr;
  PFNGLDELETEFRAMEBUFFERSPROC DeleteFramebuffers = nullptr;
  PFNGLBINDFRAMEBUFFERPROC BindFramebuffer = nullptr;
  PFNGLFRAMEBUFFERTEXTURE2DPROC FramebufferTexture2D = nullptr;
  PFNGLCHECKFRAMEBUFFERSTATUSPROC CheckFramebufferStatus = nullptr;
  PFNGLBLITFRAMEBUFFERPROC BlitFramebuffer = nullptr;
  PFNGLENABLEPROC Enable = nullptr;
  PFNGLDISABLEPROC Disable = nullptr;
};

// Looks them up in the current context; false if one is missing.
bool LoadGlFunctions(GlFunctions& gl);

}  // namespace vwc::sim::window
