// OpenGL contexts for the preview. HeadlessContext is an EGL context on Mesa's surfaceless
// platform (EGL_MESA_platform_surfaceless): no window system, no display server, so tests,
// scripts and `glyphtrace preview --offscreen` render through it on machines without a GPU
// (llvmpipe) as well as with one. GL functions are loaded by libepoxy, which works with either
// EGL or GLX current.
//
//   gt::preview::HeadlessContext gl;  // throws GlError naming what is missing
//   // ... GL calls ...
#pragma once

#include <stdexcept>
#include <string>

namespace gt::preview {

// Any failure of the GL path: no EGL display, no core context, a shader that does not compile,
// an incomplete framebuffer. The message says which, and what would fix it.
class GlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The GL version the preview's shaders need (#version 330 core).
inline constexpr int kGlMajor = 3;
inline constexpr int kGlMinor = 3;

class HeadlessContext {
 public:
  HeadlessContext();
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;

  // GL_VERSION and GL_RENDERER, e.g. "4.5 (Core Profile) Mesa 22.3.6 / llvmpipe (...)".
  std::string description() const;

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
};

// Throws GlError with `what` and the GL error code when glGetError reports one.
void checkGl(const char* what);

}  // namespace gt::preview
