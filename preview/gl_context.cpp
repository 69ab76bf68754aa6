#include "preview/gl_context.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <sstream>

namespace gt::preview {
namespace {

std::string eglErrorText(const char* what) {
  std::ostringstream out;
  out << "EGL: " << what << " failed (error 0x" << std::hex << eglGetError()
      << "); the headless preview needs EGL with EGL_MESA_platform_surfaceless (Debian: "
         "libegl-mesa0) and OpenGL "
      << std::dec << kGlMajor << "." << kGlMinor << " core";
  return out.str();
}

}  // namespace

HeadlessContext::HeadlessContext() {
  EGLDisplay display =
      eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) throw GlError(eglErrorText("eglGetPlatformDisplayEXT"));
  EGLint major = 0, minor = 0;
  if (eglInitialize(display, &major, &minor) == EGL_FALSE)
    throw GlError(eglErrorText("eglInitialize"));
  display_ = display;
  if (eglBindAPI(EGL_OPENGL_API) == EGL_FALSE) {
    eglTerminate(display);
    throw GlError(eglErrorText("eglBindAPI(EGL_OPENGL_API)"));
  }
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                               kGlMajor,
                               EGL_CONTEXT_MINOR_VERSION,
                               kGlMinor,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK,
                               EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                               EGL_NONE};
  // No config: surfaceless contexts render only into framebuffer objects (EGL_KHR_no_config).
  EGLContext context = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
  if (context == EGL_NO_CONTEXT) {
    const std::string message = eglErrorText("eglCreateContext");
    eglTerminate(display);
    throw GlError(message);
  }
  context_ = context;
  if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) == EGL_FALSE) {
    const std::string message = eglErrorText("eglMakeCurrent");
    eglDestroyContext(display, context);
    eglTerminate(display);
    throw GlError(message);
  }
}

HeadlessContext::~HeadlessContext() {
  auto* display = static_cast<EGLDisplay>(display_);
  eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display, static_cast<EGLContext>(context_));
  // No eglTerminate: the display is one per process, shared by every HeadlessContext (a second
  // context's display would be terminated under it), and terminating it dlclose()s Mesa's
  // driver, whose globals then go unscanned, so LeakSanitizer reports the driver's live
  // allocations after any draw (112 bytes in 2 callocs, llvmpipe) and the ASan tests fail.
}

std::string HeadlessContext::description() const {
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return std::string(version != nullptr ? version : "?") + " / " +
         (renderer != nullptr ? renderer : "?");
}

void checkGl(const char* what) {
  const GLenum error = glGetError();
  if (error == GL_NO_ERROR) return;
  std::ostringstream out;
  out << "OpenGL error 0x" << std::hex << error << " while " << what;
  throw GlError(out.str());
}

}  // namespace gt::preview
