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

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "frame/prepared_frame.h"
#include "preview/gl_context.h"
#include "scene/scene.h"

namespace gt::preview {

// No window could be opened: no display, or no OpenGL 3.3 core context on it. The message says
// which, names DISPLAY, and suggests --offscreen.
class WindowError : public GlError {
 public:
  using GlError::GlError;
};

// A ray-traced image of a frame, for the window's Render (Ctrl+R), shown beside the preview.
struct TracedImage {
  int width = 0, height = 0;
  std::vector<glm::vec4> rgba;  // linear, premultiplied, row-major from the top row
  double seconds = 0.0;
  bool cancelled = false;
  std::vector<std::string> warnings;  // e.g. legend text the font could not show
};
// Renders `frame` (its resolved output size) on `threads` threads; calls `progress(done,
// total)` after each tile, from any thread, and stops early once `cancel` is set. The preview
// does not link the tracer (docs/architecture.md): `glyphtrace preview` (tools/) passes one.
using TraceFrame = std::function<TracedImage(
    const frame::PreparedFrame& frame, int threads, const std::atomic<bool>& cancel,
    const std::function<void(std::size_t done, std::size_t total)>& progress)>;

struct WindowOptions {
  std::filesystem::path sceneFile;  // where Ctrl+S saves; shown in the title
  int width = 1280, height = 800;   // the window's initial size in screen coordinates
  bool quiet = false;               // no messages on stderr
  TraceFrame trace;                 // empty: the window offers no tracer render
};

// Opens the window and runs until it is closed (or Ctrl+Q). `scene` is the scene as loaded
// (with any --set overrides applied). Returns 0; throws WindowError when no window can be
// opened, GlError for a GL failure.
int runWindow(const scene::Scene& scene, const WindowOptions& options);

}  // namespace gt::preview
