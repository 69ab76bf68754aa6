// The interactive preview window of `glyphtrace preview SCENE.toml`: a GLFW window with an
// OpenGL 3.3 core context (libepoxy loads GL with GLX current), the preview renderer
// (preview/preview_renderer.h) drawing the scene as the tracer would, and Dear ImGui panels for
// every setup parameter, the camera, the timesteps, saving the scene and a background tracer
// render shown beside the preview. docs/preview.md ("The window") lists the controls.
//
//   gt::preview::WindowOptions options;
//   options.sceneFile = "quake.toml";
//   return gt::preview::runWindow(scene::loadScene(options.sceneFile), options);
//
// Everything the window does to the scene (camera controls, edit classification, validation,
// save) is in preview/window_model.h, testable without a display.
#pragma once

#include <filesystem>

#include "preview/gl_context.h"
#include "scene/scene.h"

namespace gt::preview {

// No window could be opened: no display, or no OpenGL 3.3 core context on it. The message says
// which, names DISPLAY, and suggests --offscreen.
class WindowError : public GlError {
 public:
  using GlError::GlError;
};

struct WindowOptions {
  std::filesystem::path sceneFile;  // where Ctrl+S saves; shown in the title
  int width = 1280, height = 800;   // the window's initial size in screen coordinates
  bool quiet = false;               // no messages on stderr
};

// Opens the window and runs until it is closed (or Ctrl+Q). `scene` is the scene as loaded
// (with any --set overrides applied). Returns 0; throws WindowError when no window can be
// opened, GlError for a GL failure.
int runWindow(const scene::Scene& scene, const WindowOptions& options);

}  // namespace gt::preview
