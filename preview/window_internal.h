// The preview window's class, shared by its files: preview/window.cpp (the GLFW shell: window,
// callbacks, the main loop, drawing), preview/window_edits.cpp (what edits do to the scene:
// preparing, the camera, time, save, the tracer render) and preview/window_panels.cpp (the
// ImGui panels). The frames are prepared and rendered off the UI thread
// (preview/window_background.h). Only these files include it.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "preview/gl_program.h"
#include "preview/preview_renderer.h"
#include "preview/window.h"
#include "preview/window_background.h"
#include "preview/window_model.h"
#include "scene/scene.h"

struct GLFWwindow;

namespace gt::preview::ui {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

inline constexpr float kPanelWidth = 420.0f;  // the side panel, in screen coordinates
inline constexpr double kDefaultPlayFps = 8.0;
// The tracer render's size as a fraction of output.width x output.height, and the preview's
// resolution as a fraction of its place in the window.
inline constexpr const char* kRenderScaleNames[] = {"100 %", "50 %", "25 %"};
inline constexpr double kRenderScales[] = {1.0, 0.5, 0.25};
inline constexpr const char* kPreviewScaleNames[] = {"100 %", "50 %", "25 %"};
inline constexpr double kPreviewScales[] = {1.0, 0.5, 0.25};

// A rectangle in framebuffer pixels, y down from the top of the window.
struct Rect {
  int x = 0, y = 0, w = 0, h = 0;
  bool empty() const { return w < 1 || h < 1; }
};

// What a key asks for; run at the start of the next frame.
enum class Action {
  Save,
  SaveAs,
  Render,
  CancelRender,
  ResetCamera,
  ToggleHelp,
  TogglePlay,
  StepForward,
  StepBack,
  ToggleProjection,
  Quit
};

// GLFW itself: initialised for the window's lifetime.
struct GlfwLibrary {
  GlfwLibrary();
  ~GlfwLibrary();
  GlfwLibrary(const GlfwLibrary&) = delete;
  GlfwLibrary& operator=(const GlfwLibrary&) = delete;
};

// The window with its OpenGL 3.3 core context, made current.
struct WindowHandle {
  GLFWwindow* window = nullptr;
  WindowHandle(int width, int height, const std::string& title);
  ~WindowHandle();
  WindowHandle(const WindowHandle&) = delete;
  WindowHandle& operator=(const WindowHandle&) = delete;
};

struct ImGuiSession {
  explicit ImGuiSession(GLFWwindow* window);
  ~ImGuiSession();
  ImGuiSession(const ImGuiSession&) = delete;
  ImGuiSession& operator=(const ImGuiSession&) = delete;
};

struct GlObjects {
  unsigned vertexArray = 0;
  unsigned renderTexture = 0;  // the tracer render, once there is one
  GlObjects();
  ~GlObjects();
  GlObjects(const GlObjects&) = delete;
  GlObjects& operator=(const GlObjects&) = delete;
};

class Window {
 public:
  Window(const scene::Scene& scene, const WindowOptions& options);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;
  void run();

 private:
  // GLFW callbacks (forwarded to ImGui first).
  void onKey(int key, int scancode, int action, int mods);
  void onMouseButton(int button, int action, int mods);
  void onCursor(double x, double y);
  void onScroll(double dx, double dy);
  static Window& of(GLFWwindow* w);

  // The scene.
  scene::Scene effective() const;  // edited_ less the hidden context objects
  void commit(const scene::Scene& after, bool validate);
  void requestPrepare();
  void takePrepared();
  template <class F>
  void editCamera(F&& change);  // `change` edits an explicit camera (below)
  void resetCamera();
  void toggleProjection();

  // Time.
  bool continuousTime() const { return edited_.data.source == scene::DataSourceKind::Quake; }
  std::int64_t currentTimestep() const;
  double quakeSliderEnd() const;
  void setTimestep(std::int64_t k);
  void step(int direction, bool wrap);

  // Save and render.
  void save(const fs::path& path);
  void startRender();
  void cancelRender();
  void pollRender();
  void joinRender();

  // Each frame.
  void runAction(Action action);
  void layout();
  void drawAxisLabels();  // [context.axes] labels over the preview (ImGui)
  void drawPanels();
  void drawHelp();
  void drawOverlays();
  void drawImage(unsigned texture, const Rect& r, bool flipY);
  void updateTitle();
  void setStatus(std::string text, bool error);

  // Panels (preview/window_panels.cpp): each edits `s` (a copy of edited_), committed when it
  // changed.
  void filePanel();
  void timePanel(scene::Scene& s);
  void glyphPanel(scene::Scene& s);
  void colourPanel(scene::Scene& s);
  void haloPanel(scene::Scene& s);
  void filterPanel(scene::Scene& s);
  void dataPanel(scene::Scene& s);
  void lightingPanel(scene::Scene& s);
  void ssaoPanel(scene::Scene& s);
  void contextPanel(scene::Scene& s);
  void cameraPanel(scene::Scene& s);
  void outputPanel(scene::Scene& s);
  void renderPanel();

  WindowOptions options_;
  GlfwLibrary glfw_;
  WindowHandle handle_;
  ImGuiSession imgui_;
  std::unique_ptr<PreviewRenderer> renderer_;
  std::unique_ptr<GlProgram> display_;
  GlObjects gl_;
  std::unique_ptr<FramePreparer> preparer_;

  scene::Scene loaded_;     // as given: Reset goes back to its camera
  scene::Scene edited_;     // what the panels edit (every context object, hidden or not)
  scene::Scene saved_;      // effective() as last saved or loaded, for "(modified)"
  scene::Scene displayed_;  // the frame's resolved scene with the redraw edits made since
  std::optional<scene::Scene> sequenceScene_;  // the scene of the preparer's FrameSequence
  std::shared_ptr<const frame::PreparedFrame> frame_;
  std::uint64_t requestId_ = 0;
  std::optional<std::size_t> timestepCount_;
  double loadedTime_ = 0.0;
  fs::path path_;         // where Save writes
  std::string fileText_;  // the file's text as loaded or last saved: Save edits it in place
  std::string saveAsPath_;
  std::vector<bool> hiddenIsosurfaces_, hiddenLattices_, hiddenSlices_, hiddenPlanes_;

  // UI state.
  std::vector<Action> actions_;
  std::string status_;
  bool statusIsError_ = false;
  std::string editError_;  // the parser's message for the last rejected edit
  std::string prepareError_;
  double prepareSeconds_ = 0.0;
  bool showHelp_ = false;
  bool quit_ = false;
  bool playing_ = false;
  double playFps_ = kDefaultPlayFps;
  Clock::time_point lastPlayStep_ = Clock::now();
  bool previewDirty_ = true;
  int previewScale_ = 0;
  int renderScale_ = 0;  // 100 %
  bool showRender_ = true;
  std::string title_;

  // Layout, in framebuffer pixels, and the scale from screen coordinates to them.
  Rect viewArea_, previewRect_, renderRect_;
  int previewWidth_ = 0, previewHeight_ = 0;  // what the renderer drew
  double pixelScaleX_ = 1.0, pixelScaleY_ = 1.0;
  struct {
    float x = 0, y = 0, w = 0, h = 0;
  } helpWindow_;
  bool popupOpen_ = false, textInputActive_ = false;

  // Mouse drag (screen coordinates).
  int dragButton_ = -1;
  bool cursorKnown_ = false;
  double cursorX_ = 0.0, cursorY_ = 0.0;

  // The tracer render.
  std::shared_ptr<BackgroundRender> render_;
  std::thread renderThread_;
  bool renderQueued_ = false;
  int renderWidth_ = 0, renderHeight_ = 0;  // of gl_.renderTexture
  std::string renderSummary_;
};

template <class F>
void Window::editCamera(F&& change) {
  const scene::CameraSettings& c = edited_.camera;
  const bool isExplicit =
      c.position && c.lookAt && (c.projection == scene::Projection::Perspective || c.viewHeight);
  if (!frame_ && !isExplicit) return;  // nothing to start from until the frame is resolved
  scene::Scene after = edited_;
  after.camera = isExplicit ? c : explicitCamera(c, displayed_.camera);
  change(after.camera);
  commit(after, false);  // the controls keep the camera valid; saving validates it again
}

}  // namespace gt::preview::ui
