#include "sim/window/gl_functions.h"

#include <GLFW/glfw3.h>

namespace vwc::sim::window {

namespace {

template <typename F>
bool Load(F& f, const char* name) {
  f = reinterpret_cast<F>(glfwGetProcAddress(name));
  return f != nullptr;
}

}  // namespace

bool LoadGlFunctions(GlFunctions& gl) {
  return Load(gl.GenTextures, "glGenTextures") && Load(gl.DeleteTextures, "glDeleteTextures") &&
         Load(gl.BindTexture, "glBindTexture") && Load(gl.TexParameteri, "glTexParameteri") &&
         Load(gl.TexImage2D, "glTexImage2D") && Load(gl.PixelStorei, "glPixelStorei") &&
         Load(gl.ReadPixels, "glReadPixels") && Load(gl.ReadBuffer, "glReadBuffer") &&
         Load(gl.Viewport, "glViewport") && Load(gl.ClearColor, "glClearColor") &&
         Load(gl.Clear, "glClear") && Load(gl.Finish, "glFinish") &&
         Load(gl.GetString, "glGetString") && Load(gl.GenFramebuffers, "glGenFramebuffers") &&
         Load(gl.DeleteFramebuffers, "glDeleteFramebuffers") &&
         Load(gl.BindFramebuffer, "glBindFramebuffer") &&
         Load(gl.FramebufferTexture2D, "glFramebufferTexture2D") &&
         Load(gl.CheckFramebufferStatus, "glCheckFramebufferStatus") &&
         Load(gl.BlitFramebuffer, "glBlitFramebuffer") && Load(gl.Enable, "glEnable") &&
         Load(gl.Disable, "glDisable");
}

}  // namespace vwc::sim::window
