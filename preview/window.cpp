// The preview window's GLFW shell: the window and its GL context, the input callbacks (a drag
// or wheel over the view edits the camera, keys queue Actions), the main loop and the drawing of
// the preview and the tracer render. preview/window_internal.h lists the other files.
#include "preview/window.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <glm/common.hpp>
#include <glm/vec3.hpp>

#include "materials/colormap.h"
#include "preview/glsl_sources.h"
#include "preview/window_internal.h"

namespace gt::preview {
namespace ui {
namespace {

constexpr double kBusyWait = 1.0 / 60.0;  // seconds between frames while something runs
constexpr double kIdleWait = 0.25;        // ... and while nothing does (events wake it sooner)

std::string gLastGlfwError;
extern "C" void onGlfwError(int code, const char* description) {
  gLastGlfwError = std::string(description != nullptr ? description : "unknown error") +
                   " (GLFW error 0x" +
                   [code] {
                     char buffer[16];
                     std::snprintf(buffer, sizeof buffer, "%x", code);
                     return std::string(buffer);
                   }() +
                   ")";
}

std::string displayDescription() {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') return "DISPLAY is not set";
  return std::string("DISPLAY=") + display + " cannot be opened";
}

// The largest rectangle of aspect `aspect` (width / height) centred in `area`.
Rect fitAspect(const Rect& area, double aspect) {
  if (area.empty()) return {};
  Rect r = area;
  if (static_cast<double>(area.w) / area.h > aspect) {
    r.w = std::max(1, static_cast<int>(std::lround(area.h * aspect)));
    r.x = area.x + (area.w - r.w) / 2;
  } else {
    r.h = std::max(1, static_cast<int>(std::lround(area.w / aspect)));
    r.y = area.y + (area.h - r.h) / 2;
  }
  return r;
}

bool sameSettings(scene::Scene a, scene::Scene b) {
  a.sourcePath.clear();
  a.sourceText.clear();
  b.sourcePath.clear();
  b.sourceText.clear();
  return a == b;
}

}  // namespace

GlfwLibrary::GlfwLibrary() {
  glfwSetErrorCallback(onGlfwError);
  if (glfwInit() == GLFW_FALSE)
    throw WindowError("preview: cannot open a window: " + displayDescription() + " (" +
                      gLastGlfwError +
                      "); run it where an X display is available (set DISPLAY), or render "
                      "one frame headless with --offscreen OUT.png");
}

GlfwLibrary::~GlfwLibrary() {
  glfwTerminate();
}

WindowHandle::WindowHandle(int width, int height, const std::string& title) {
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, kGlMajor);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, kGlMinor);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (window == nullptr) {
    const char* display = std::getenv("DISPLAY");
    throw WindowError(
        "preview: the display (DISPLAY=" + std::string(display != nullptr ? display : "") +
        ") gives no OpenGL " + std::to_string(kGlMajor) + "." + std::to_string(kGlMinor) +
        " core context (" + gLastGlfwError +
        "); allowed: a display with GLX and OpenGL 3.3, or --offscreen OUT.png");
  }
  glfwMakeContextCurrent(window);
}

WindowHandle::~WindowHandle() {
  glfwDestroyWindow(window);
}

ImGuiSession::ImGuiSession(GLFWwindow* window) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // never write imgui.ini into the working folder
  ImGui::StyleColorsDark();
  // Callbacks are ours (they forward to ImGui), so no mouse or key event is lost between
  // frames: ImGui 1.86 keeps only the state at each frame.
  ImGui_ImplGlfw_InitForOpenGL(window, false);
  ImGui_ImplOpenGL3_Init("#version 330 core");
}

ImGuiSession::~ImGuiSession() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

GlObjects::GlObjects() {
  glGenVertexArrays(1, &vertexArray);
}

GlObjects::~GlObjects() {
  if (renderTexture != 0) glDeleteTextures(1, &renderTexture);
  glDeleteVertexArrays(1, &vertexArray);
}

Window& Window::of(GLFWwindow* w) {
  return *static_cast<Window*>(glfwGetWindowUserPointer(w));
}

Window::Window(const scene::Scene& scene, const WindowOptions& options)
    : options_(options),
      handle_(options.width, options.height,
              "glyphtrace preview: " + options.sceneFile.filename().string()),
      imgui_(handle_.window),
      loaded_(scene),
      edited_(scene),
      path_(options.sceneFile),
      fileText_(scene.sourceText) {
  if (epoxy_gl_version() < kGlMajor * 10 + kGlMinor)
    throw WindowError("preview: the window's OpenGL is " + std::to_string(epoxy_gl_version() / 10) +
                      "." + std::to_string(epoxy_gl_version() % 10) + "; the preview needs " +
                      std::to_string(kGlMajor) + "." + std::to_string(kGlMinor) +
                      " core (or use --offscreen OUT.png)");
  glfwSwapInterval(1);
  renderer_ = std::make_unique<PreviewRenderer>();
  display_ =
      std::make_unique<GlProgram>(std::vector<ShaderPiece>{{"preview/shaders/fullscreen.vert",
                                                            glsl::preview_shaders_fullscreen_vert}},
                                  std::vector<ShaderPiece>{{"preview/shaders/display.frag",
                                                            glsl::preview_shaders_display_frag}});
  preparer_ = std::make_unique<FramePreparer>([] { glfwPostEmptyEvent(); });

  GLFWwindow* w = handle_.window;
  glfwSetWindowUserPointer(w, this);
  glfwSetKeyCallback(w, [](GLFWwindow* win, int key, int scancode, int action, int mods) {
    of(win).onKey(key, scancode, action, mods);
  });
  glfwSetCharCallback(w, ImGui_ImplGlfw_CharCallback);
  glfwSetMouseButtonCallback(w, [](GLFWwindow* win, int button, int action, int mods) {
    of(win).onMouseButton(button, action, mods);
  });
  glfwSetCursorPosCallback(w, [](GLFWwindow* win, double x, double y) { of(win).onCursor(x, y); });
  glfwSetScrollCallback(w, [](GLFWwindow* win, double dx, double dy) { of(win).onScroll(dx, dy); });
  glfwSetWindowFocusCallback(w, ImGui_ImplGlfw_WindowFocusCallback);
  glfwSetCursorEnterCallback(w, ImGui_ImplGlfw_CursorEnterCallback);

  saved_ = effective();
  loadedTime_ = scene.data.time;
  if (!path_.empty()) {
    fs::path copy = path_;
    copy.replace_filename(path_.stem().string() + "-edited" + path_.extension().string());
    saveAsPath_ = copy.string();
  }
  requestPrepare();
  layout();  // events waiting when the loop starts find the view where it will be drawn
}

Window::~Window() {
  cancelRender();
  joinRender();
  preparer_.reset();
}

// ------------------------------------------------------------------------------ callbacks

void Window::onKey(int key, int scancode, int action, int mods) {
  ImGui_ImplGlfw_KeyCallback(handle_.window, key, scancode, action, mods);
  if (action == GLFW_RELEASE) return;
  const bool repeat = action == GLFW_REPEAT;
  const bool ctrl = (mods & GLFW_MOD_CONTROL) != 0;
  const bool shift = (mods & GLFW_MOD_SHIFT) != 0;
  if (ctrl) {
    if (repeat) return;
    if (key == GLFW_KEY_S) actions_.push_back(shift ? Action::SaveAs : Action::Save);
    if (key == GLFW_KEY_R) actions_.push_back(Action::Render);
    if (key == GLFW_KEY_Q) actions_.push_back(Action::Quit);
    return;
  }
  if (key == GLFW_KEY_F1 && !repeat) actions_.push_back(Action::ToggleHelp);
  if (textInputActive_) return;
  switch (key) {
    case GLFW_KEY_RIGHT:
    case GLFW_KEY_PERIOD:
      actions_.push_back(Action::StepForward);
      return;
    case GLFW_KEY_LEFT:
    case GLFW_KEY_COMMA:
      actions_.push_back(Action::StepBack);
      return;
    default:
      break;
  }
  if (repeat) return;
  switch (key) {
    case GLFW_KEY_H:
      actions_.push_back(Action::ToggleHelp);
      break;
    case GLFW_KEY_R:
      actions_.push_back(Action::ResetCamera);
      break;
    case GLFW_KEY_O:
      actions_.push_back(Action::ToggleProjection);
      break;
    case GLFW_KEY_SPACE:
      actions_.push_back(Action::TogglePlay);
      break;
    case GLFW_KEY_ESCAPE:
      actions_.push_back(Action::CancelRender);
      break;
    default:
      break;
  }
}

void Window::onMouseButton(int button, int action, int mods) {
  ImGui_ImplGlfw_MouseButtonCallback(handle_.window, button, action, mods);
  if (!cursorKnown_) {
    glfwGetCursorPos(handle_.window, &cursorX_, &cursorY_);
    cursorKnown_ = true;
  }
  if (action == GLFW_RELEASE) {
    if (button == dragButton_) dragButton_ = -1;
    return;
  }
  if (dragButton_ >= 0 || popupOpen_) return;
  if (button != GLFW_MOUSE_BUTTON_LEFT && button != GLFW_MOUSE_BUTTON_RIGHT &&
      button != GLFW_MOUSE_BUTTON_MIDDLE)
    return;
  // Only a press on the view (not the panel, not the help window) drags the camera.
  const double px = cursorX_ * pixelScaleX_, py = cursorY_ * pixelScaleY_;
  const bool onView = px >= viewArea_.x && px < viewArea_.x + viewArea_.w && py >= viewArea_.y &&
                      py < viewArea_.y + viewArea_.h;
  const bool onHelp = showHelp_ && cursorX_ >= helpWindow_.x &&
                      cursorX_ < helpWindow_.x + helpWindow_.w && cursorY_ >= helpWindow_.y &&
                      cursorY_ < helpWindow_.y + helpWindow_.h;
  if (onView && !onHelp) dragButton_ = button;
}

void Window::onCursor(double x, double y) {
  const double dx = x - cursorX_, dy = y - cursorY_;
  const bool known = cursorKnown_;
  cursorX_ = x;
  cursorY_ = y;
  cursorKnown_ = true;
  if (dragButton_ < 0 || !known || (dx == 0.0 && dy == 0.0)) return;
  if (dragButton_ == GLFW_MOUSE_BUTTON_LEFT) {
    editCamera([&](scene::CameraSettings& c) { orbit(c, dx, dy); });
  } else {
    // Screen coordinates to the preview's pixels: the pan follows the cursor exactly.
    const double height = previewRect_.h > 0 ? previewRect_.h / pixelScaleY_ : 1.0;
    editCamera([&](scene::CameraSettings& c) { pan(c, dx, dy, height); });
  }
}

void Window::onScroll(double dx, double dy) {
  ImGui_ImplGlfw_ScrollCallback(handle_.window, dx, dy);
  const double px = cursorX_ * pixelScaleX_, py = cursorY_ * pixelScaleY_;
  const bool onView = px >= viewArea_.x && px < viewArea_.x + viewArea_.w && py >= viewArea_.y &&
                      py < viewArea_.y + viewArea_.h;
  if (!onView || popupOpen_ || dy == 0.0) return;
  editCamera([&](scene::CameraSettings& c) { zoom(c, dy); });
}

// ------------------------------------------------------------------------------ each frame

void Window::setStatus(std::string text, bool error) {
  status_ = std::move(text);
  statusIsError_ = error;
  if (error && !options_.quiet) std::fprintf(stderr, "glyphtrace: %s\n", status_.c_str());
}

void Window::runAction(Action action) {
  switch (action) {
    case Action::Save:
      save(path_);
      break;
    case Action::SaveAs:
      save(saveAsPath_);
      break;
    case Action::Render:
      startRender();
      break;
    case Action::CancelRender:
      cancelRender();
      break;
    case Action::ResetCamera:
      resetCamera();
      break;
    case Action::ToggleHelp:
      showHelp_ = !showHelp_;
      break;
    case Action::TogglePlay:
      playing_ = !playing_;
      break;
    case Action::StepForward:
      playing_ = false;
      step(+1, false);
      break;
    case Action::StepBack:
      playing_ = false;
      step(-1, false);
      break;
    case Action::ToggleProjection:
      toggleProjection();
      break;
    case Action::Quit:
      quit_ = true;
      break;
  }
}

void Window::layout() {
  int windowWidth = 0, windowHeight = 0, fbWidth = 0, fbHeight = 0;
  glfwGetWindowSize(handle_.window, &windowWidth, &windowHeight);
  glfwGetFramebufferSize(handle_.window, &fbWidth, &fbHeight);
  pixelScaleX_ = windowWidth > 0 ? static_cast<double>(fbWidth) / windowWidth : 1.0;
  pixelScaleY_ = windowHeight > 0 ? static_cast<double>(fbHeight) / windowHeight : 1.0;
  const int panel = static_cast<int>(std::lround(kPanelWidth * pixelScaleX_));
  viewArea_ = {panel, 0, std::max(0, fbWidth - panel), fbHeight};
  const scene::OutputSettings& out = edited_.output;
  const double aspect = static_cast<double>(out.width) / static_cast<double>(out.height);
  const bool split = showRender_ && gl_.renderTexture != 0;
  if (!split) {
    previewRect_ = fitAspect(viewArea_, aspect);
    renderRect_ = {};
    return;
  }
  Rect first = viewArea_, second = viewArea_;
  if (viewArea_.w >= viewArea_.h) {  // side by side
    first.w = viewArea_.w / 2;
    second.x = viewArea_.x + first.w;
    second.w = viewArea_.w - first.w;
  } else {  // one above the other
    first.h = viewArea_.h / 2;
    second.y = viewArea_.y + first.h;
    second.h = viewArea_.h - first.h;
  }
  previewRect_ = fitAspect(first, aspect);
  renderRect_ = fitAspect(second, static_cast<double>(renderWidth_) / renderHeight_);
}

void Window::updateTitle() {
  std::string title = "glyphtrace preview: " + path_.filename().string();
  if (!sameSettings(effective(), saved_)) title += " (modified)";
  if (title != title_) {
    glfwSetWindowTitle(handle_.window, title.c_str());
    title_ = title;
  }
}

void Window::drawImage(unsigned texture, const Rect& r, bool flipY) {
  if (texture == 0 || r.empty()) return;
  int fbWidth = 0, fbHeight = 0;
  glfwGetFramebufferSize(handle_.window, &fbWidth, &fbHeight);
  glViewport(r.x, fbHeight - (r.y + r.h), r.w, r.h);
  glUseProgram(display_->id());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, texture);
  glUniform1i(display_->uniform("uImage"), 0);
  const glm::vec3 bg = materials::srgbToLinear(glm::vec3(displayed_.output.background));
  glUniform3f(display_->uniform("uBackground"), bg.r, bg.g, bg.b);
  glUniform1i(display_->uniform("uFlipY"), flipY ? 1 : 0);
  glBindVertexArray(gl_.vertexArray);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glBindTexture(GL_TEXTURE_2D, 0);
  glUseProgram(0);
}

void Window::drawOverlays() {
  ImDrawList* list = ImGui::GetBackgroundDrawList();
  const ImU32 shadow = IM_COL32(0, 0, 0, 160), text = IM_COL32(255, 255, 255, 255);
  const auto label = [&](const Rect& r, const std::string& s) {
    if (r.empty()) return;
    const ImVec2 at(static_cast<float>(r.x / pixelScaleX_) + 6.0f,
                    static_cast<float>(r.y / pixelScaleY_) + 4.0f);
    const ImVec2 size = ImGui::CalcTextSize(s.c_str());
    list->AddRectFilled(ImVec2(at.x - 3, at.y - 1), ImVec2(at.x + size.x + 3, at.y + size.y + 1),
                        shadow, 3.0f);
    list->AddText(at, text, s.c_str());
  };
  if (!frame_) {
    label(viewArea_,
          prepareError_.empty() ? "preparing the frame ..." : "no frame: " + prepareError_);
    return;
  }
  std::string preview = "preview";
  if (preparer_->busy()) preview += " (preparing ...)";
  label(previewRect_, preview);
  drawAxisLabels();
  if (!renderRect_.empty()) label(renderRect_, renderSummary_ + " (tracer)");
}

void Window::drawAxisLabels() {
  // Over the GL preview, in ImGui's own font (ASCII: the minus sign is drawn as '-').
  double fontPixels = 0.0;
  const std::vector<annotate::AxisLabel> labels =
      previewAxisLabels(*frame_, displayed_, previewRect_.w, previewRect_.h, &fontPixels);
  if (labels.empty()) return;
  ImDrawList* list = ImGui::GetForegroundDrawList();
  ImFont* font = ImGui::GetFont();
  const float size = std::max(6.0f, static_cast<float>(fontPixels / pixelScaleY_));
  const glm::vec3 c = glm::clamp(glm::vec3(displayed_.context.axes.labelColor), 0.0f, 1.0f);
  const ImU32 colour =
      IM_COL32(static_cast<int>(c.r * 255.0f + 0.5f), static_cast<int>(c.g * 255.0f + 0.5f),
               static_cast<int>(c.b * 255.0f + 0.5f), 255);
  for (annotate::AxisLabel l : labels) {
    std::string text;
    for (std::size_t i = 0; i < l.text.size(); ++i) {
      if (l.text.compare(i, 3, "\xE2\x88\x92") == 0) {
        text += '-';
        i += 2;
      } else {
        text += l.text[i];
      }
    }
    l.pixel = {(previewRect_.x + l.pixel.x) / pixelScaleX_,
               (previewRect_.y + l.pixel.y) / pixelScaleY_};
    const ImVec2 extent = font->CalcTextSizeA(size, FLT_MAX, 0.0f, text.c_str());
    const glm::dvec2 pen = annotate::labelPen(l, 0.0, 0.0, extent.x, extent.y);
    list->AddText(font, size, ImVec2(static_cast<float>(pen.x), static_cast<float>(pen.y)), colour,
                  text.c_str());
  }
}

void Window::run() {
  GLFWwindow* w = handle_.window;
  while (!quit_ && glfwWindowShouldClose(w) == GLFW_FALSE) {
    const bool busy = playing_ || preparer_->busy() || (render_ && !render_->finished) ||
                      previewDirty_ || renderQueued_;
    glfwWaitEventsTimeout(busy ? kBusyWait : kIdleWait);
    takePrepared();
    pollRender();
    std::vector<Action> actions;
    actions.swap(actions_);
    for (const Action a : actions) runAction(a);
    if (playing_ && !preparer_->busy() &&
        std::chrono::duration<double>(Clock::now() - lastPlayStep_).count() >= 1.0 / playFps_) {
      lastPlayStep_ = Clock::now();
      step(+1, true);
    }
    if (renderQueued_ && !preparer_->busy()) startRender();
    layout();

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    drawPanels();
    drawHelp();
    layout();  // the panels may have shown or hidden the render
    drawOverlays();
    textInputActive_ = ImGui::GetIO().WantTextInput;
    ImGui::Render();
    updateTitle();

    const double scale = kPreviewScales[previewScale_];
    const int width = std::max(1, static_cast<int>(std::lround(previewRect_.w * scale)));
    const int height = std::max(1, static_cast<int>(std::lround(previewRect_.h * scale)));
    if (frame_ && !previewRect_.empty() &&
        (previewDirty_ || width != previewWidth_ || height != previewHeight_)) {
      renderer_->render(displayed_, width, height, 1);
      previewWidth_ = width;
      previewHeight_ = height;
      previewDirty_ = false;
    }

    int fbWidth = 0, fbHeight = 0;
    glfwGetFramebufferSize(w, &fbWidth, &fbHeight);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, fbWidth, fbHeight);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_FRAMEBUFFER_SRGB);
    glClearColor(0.16f, 0.16f, 0.17f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    if (frame_) drawImage(renderer_->colorTexture(), previewRect_, false);
    if (!renderRect_.empty()) drawImage(gl_.renderTexture, renderRect_, true);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    glfwSwapBuffers(w);
  }
}

}  // namespace ui

int runWindow(const scene::Scene& scene, const WindowOptions& options) {
  ui::Window window(scene, options);
  window.run();
  return 0;
}

}  // namespace gt::preview
