#include "preview/window.h"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>

#include "materials/colormap.h"
#include "preview/gl_program.h"
#include "preview/glsl_sources.h"
#include "preview/preview_renderer.h"
#include "preview/window_model.h"
#include "scene/data_source.h"
#include "scene/scene_parser.h"
#include "tracer/pipeline.h"

namespace gt::preview {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

constexpr float kPanelWidth = 420.0f;  // the side panel, in screen coordinates
constexpr double kDefaultPlayFps = 8.0;
constexpr double kBusyWait = 1.0 / 60.0;  // seconds between frames while something runs
constexpr double kIdleWait = 0.25;        // ... and while nothing does (events wake it sooner)
// The quake's time slider spans at least this many timesteps from time_start.
constexpr double kQuakeSliderSteps = 100.0;

// The preview's (and the render's) linear, premultiplied colour over the background, encoded
// as sRGB for the window's framebuffer (as the tracer's PNG writer encodes it).
constexpr const char* kDisplayFragment = R"(
in vec2 vUv;
uniform sampler2D uImage;
uniform vec3 uBackground;  // linear
uniform bool uFlipY;       // images stored top row first
out vec4 outColor;
vec3 encodeSrgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
void main() {
  vec4 c = texture(uImage, uFlipY ? vec2(vUv.x, 1.0 - vUv.y) : vUv);
  outColor = vec4(encodeSrgb(c.rgb + (1.0 - c.a) * uBackground), 1.0);
}
)";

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

// A rectangle in framebuffer pixels, y down from the top of the window.
struct Rect {
  int x = 0, y = 0, w = 0, h = 0;
  bool empty() const { return w < 1 || h < 1; }
};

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

// ------------------------------------------------------------------------------ preparing

// tracer::prepareFrame off the UI thread: the latest request wins (a slider dragged over ten
// values prepares the last, not all ten). Stepping through time reuses one FrameSequence, so
// its caches (recent timesteps, the running displacement) carry from frame to frame.
class Preparer {
 public:
  struct Request {
    std::uint64_t id = 0;
    scene::Scene scene;
    std::optional<std::int64_t> timestep;
    bool newSequence = true;
  };
  struct Result {
    std::uint64_t id = 0;
    std::shared_ptr<const tracer::PreparedFrame> frame;  // null on failure
    bool countKnown = false;  // timestepCount is the data's (a new sequence)
    std::optional<std::size_t> timestepCount;
    std::string error;
    double seconds = 0.0;
  };

  explicit Preparer(std::function<void()> wake) : wake_(std::move(wake)) {
    thread_ = std::thread([this] { loop(); });
  }
  ~Preparer() {
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wakeWorker_.notify_all();
    thread_.join();
  }
  Preparer(const Preparer&) = delete;
  Preparer& operator=(const Preparer&) = delete;

  void submit(Request request) {
    {
      const std::lock_guard lock(mutex_);
      pending_ = std::move(request);
    }
    wakeWorker_.notify_all();
  }
  std::optional<Result> take() {
    const std::lock_guard lock(mutex_);
    std::optional<Result> out = std::move(result_);
    result_.reset();
    return out;
  }
  bool busy() const {
    const std::lock_guard lock(mutex_);
    return pending_.has_value() || working_;
  }

 private:
  void loop() {
    std::unique_ptr<tracer::FrameSequence> sequence;
    while (true) {
      Request request;
      {
        std::unique_lock lock(mutex_);
        wakeWorker_.wait(lock, [this] { return stop_ || pending_.has_value(); });
        if (stop_) return;
        request = std::move(*pending_);
        pending_.reset();
        working_ = true;
      }
      Result out;
      out.id = request.id;
      const Clock::time_point start = Clock::now();
      try {
        if (request.newSequence || !sequence) {
          sequence.reset();
          out.countKnown = true;
          out.timestepCount = scene::makeDataSource(request.scene.data)->timestepCount();
          sequence = std::make_unique<tracer::FrameSequence>(request.scene);
        }
        out.frame =
            std::make_shared<const tracer::PreparedFrame>(sequence->prepare(request.timestep));
      } catch (const std::exception& e) {
        out.error = e.what();
        out.frame.reset();
        sequence.reset();
      }
      out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
      {
        const std::lock_guard lock(mutex_);
        result_ = std::move(out);
        working_ = false;
      }
      wake_();
    }
  }

  std::function<void()> wake_;
  mutable std::mutex mutex_;
  std::condition_variable wakeWorker_;
  std::optional<Request> pending_;
  std::optional<Result> result_;
  bool working_ = false;
  bool stop_ = false;
  std::thread thread_;  // last: starts after everything it uses
};

// ------------------------------------------------------------------------------ rendering

// One tracer::renderFrame in a background thread; the UI polls it.
struct RenderJob {
  std::atomic<std::size_t> tilesDone{0}, tilesTotal{0};
  std::atomic<bool> cancel{false}, finished{false};
  std::mutex mutex;  // guards what follows once `finished` is false
  std::unique_ptr<tracer::ImageFilm> film;
  tracer::RenderStats stats;
  std::vector<std::string> warnings;
  std::string error;
  int width = 0, height = 0, samples = 0;
  Clock::time_point start = Clock::now();
};

// ------------------------------------------------------------------------------ ImGui helpers

bool dragDouble(const char* label, double& value, double speed = 0.0, double lo = 0.0,
                double hi = 0.0, const char* format = "%.5g") {
  if (speed <= 0.0) speed = std::max(std::abs(value) * 0.005, 1e-4);
  const bool bounded = lo < hi;
  return ImGui::DragScalar(label, ImGuiDataType_Double, &value, static_cast<float>(speed),
                           bounded ? &lo : nullptr, bounded ? &hi : nullptr, format);
}

bool sliderDouble(const char* label, double& value, double lo, double hi,
                  const char* format = "%.3f") {
  return ImGui::SliderScalar(label, ImGuiDataType_Double, &value, &lo, &hi, format);
}

bool dragVec3(const char* label, glm::dvec3& v, double speed = 0.0) {
  if (speed <= 0.0) speed = std::max(glm::length(v) * 0.002, 1e-4);
  return ImGui::DragScalarN(label, ImGuiDataType_Double, &v.x, 3, static_cast<float>(speed),
                            nullptr, nullptr, "%.5g");
}

bool dragVec2(const char* label, glm::dvec2& v, double speed = 0.0) {
  if (speed <= 0.0) speed = std::max(std::max(std::abs(v.x), std::abs(v.y)) * 0.005, 1e-4);
  return ImGui::DragScalarN(label, ImGuiDataType_Double, &v.x, 2, static_cast<float>(speed),
                            nullptr, nullptr, "%.5g");
}

bool dragInt(const char* label, int& value, int lo, int hi, float speed = 0.2f) {
  return ImGui::DragInt(label, &value, speed, lo, hi);
}

// An sRGB colour in [0, 1]³.
bool colorEdit(const char* label, glm::dvec3& c) {
  float f[3] = {static_cast<float>(c.x), static_cast<float>(c.y), static_cast<float>(c.z)};
  if (!ImGui::ColorEdit3(label, f, ImGuiColorEditFlags_Float)) return false;
  c = glm::dvec3(f[0], f[1], f[2]);
  return true;
}

template <class E, std::size_t N>
bool enumCombo(const char* label, E& value, const char* const (&names)[N]) {
  int index = static_cast<int>(value);
  if (!ImGui::Combo(label, &index, names, static_cast<int>(N))) return false;
  value = static_cast<E>(index);
  return true;
}

// An optional number: "auto" (unset: the resolved default, shown greyed) or a value.
bool optionalDouble(const char* label, std::optional<double>& value, double resolved,
                    double speed = 0.0) {
  ImGui::PushID(label);
  bool automatic = !value.has_value();
  bool changed = false;
  if (ImGui::Checkbox("auto", &automatic)) {
    value = automatic ? std::nullopt : std::optional<double>(resolved);
    changed = true;
  }
  ImGui::SameLine();
  double shown = value.value_or(resolved);
  ImGui::BeginDisabled(automatic);
  if (dragDouble(label, shown, speed) && !automatic) {
    value = shown;
    changed = true;
  }
  ImGui::EndDisabled();
  ImGui::PopID();
  return changed;
}

bool optionalVec2(const char* label, std::optional<glm::dvec2>& value, glm::dvec2 resolved) {
  ImGui::PushID(label);
  bool automatic = !value.has_value();
  bool changed = false;
  if (ImGui::Checkbox("auto", &automatic)) {
    value = automatic ? std::nullopt : std::optional<glm::dvec2>(resolved);
    changed = true;
  }
  ImGui::SameLine();
  glm::dvec2 shown = value.value_or(resolved);
  ImGui::BeginDisabled(automatic);
  if (dragVec2(label, shown) && !automatic) {
    value = shown;
    changed = true;
  }
  ImGui::EndDisabled();
  ImGui::PopID();
  return changed;
}

// A text field committed with Enter (so a half-typed name is not validated on every key).
bool textField(const char* label, std::string& value) {
  std::string buffer = value;
  if (!ImGui::InputText(label, &buffer, ImGuiInputTextFlags_EnterReturnsTrue)) return false;
  value = buffer;
  return true;
}

// A labelled rule between groups of widgets.
void section(const char* label) {
  ImGui::Spacing();
  ImGui::TextDisabled("%s", label);
  ImGui::Separator();
}

void helpMarker(const char* text) {
  ImGui::SameLine();
  ImGui::TextDisabled("(?)");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

// Names in enum order (scene/scene.h), as the scene file spells them.
constexpr const char* kShapeNames[] = {"sphere",   "ellipsoid", "comet", "arrow",
                                       "triglyph", "square",    "twig"};
constexpr const char* kTextureNames[] = {"flat", "diffuse", "dipole", "cross", "rings"};
constexpr const char* kScaleNames[] = {
    "linear",  "log",    "power",          "exponential",
    "uniform", "bezier", "linear_history", "orientation_difference"};
constexpr const char* kVisibilityToNames[] = {"scale", "opacity", "both"};
constexpr const char* kZeroVectorNames[] = {"hide", "dot"};
constexpr const char* kAutoRangeNames[] = {"frame", "series"};
constexpr const char* kHaloStyleNames[] = {"none", "hard", "soft"};
constexpr const char* kHaloUnitNames[] = {"size", "pixels"};
constexpr const char* kArrowBaseNames[] = {"centred", "at_centre"};
constexpr const char* kOrientationNames[] = {"velocity", "acceleration", "displacement", "curl",
                                             "magnitude_gradient"};
constexpr const char* kMetricNames[] = {"spherical", "angle"};
constexpr const char* kAoModeNames[] = {"darken", "lighten"};
constexpr const char* kSsaoMethodNames[] = {"thesis", "hemisphere"};
constexpr const char* kContextTextureNames[] = {"diffuse", "flat"};
constexpr const char* kFilterNames[] = {"box", "tent", "gaussian", "mitchell", "blackman_harris"};
constexpr const char* kStfNames[] = {"gaussian", "brune"};
constexpr const char* kRenderScaleNames[] = {"100 %", "50 %", "25 %"};
constexpr double kRenderScales[] = {1.0, 0.5, 0.25};
constexpr const char* kPreviewScaleNames[] = {"100 %", "50 %", "25 %"};
constexpr double kPreviewScales[] = {1.0, 0.5, 0.25};

static_assert(static_cast<int>(scene::GlyphShape::Twig) == 6);
static_assert(static_cast<int>(scene::ScaleMapping::OrientationDifference) == 7);
static_assert(static_cast<int>(scene::OrientationSource::MagnitudeGradient) == 4);
static_assert(static_cast<int>(scene::PixelFilter::BlackmanHarris) == 4);
static_assert(static_cast<int>(scene::SsaoMethod::Hemisphere) == 1);
static_assert(static_cast<int>(scene::ContextTexture::Flat) == 1);

constexpr const char* kHelpText =
    "Mouse (over the preview)\n"
    "  left drag            orbit about look_at\n"
    "  right / middle drag  pan\n"
    "  wheel                zoom (dolly; view height when orthographic)\n"
    "\n"
    "Keys\n"
    "  R                    reset the camera to the file's\n"
    "  O                    perspective / orthographic\n"
    "  Space                play / pause\n"
    "  Right or .           step forward one timestep\n"
    "  Left or ,            step back one timestep\n"
    "  Ctrl+S               save the scene file\n"
    "  Ctrl+Shift+S         save as the path in the File panel\n"
    "  Ctrl+R               render with the tracer (beside the preview)\n"
    "  Esc                  cancel the render\n"
    "  F1 or H              this help\n"
    "  Ctrl+Q               quit\n"
    "\n"
    "Single keys do nothing while a text field has the keyboard.";

// ------------------------------------------------------------------------------ the window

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

struct GlfwLibrary {
  GlfwLibrary() {
    glfwSetErrorCallback(onGlfwError);
    if (glfwInit() == GLFW_FALSE)
      throw WindowError("preview: cannot open a window: " + displayDescription() + " (" +
                        gLastGlfwError +
                        "); run it where an X display is available (set DISPLAY), or render "
                        "one frame headless with --offscreen OUT.png");
  }
  ~GlfwLibrary() { glfwTerminate(); }
  GlfwLibrary(const GlfwLibrary&) = delete;
  GlfwLibrary& operator=(const GlfwLibrary&) = delete;
};

struct WindowHandle {
  GLFWwindow* window = nullptr;
  WindowHandle(int width, int height, const std::string& title) {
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
  ~WindowHandle() { glfwDestroyWindow(window); }
  WindowHandle(const WindowHandle&) = delete;
  WindowHandle& operator=(const WindowHandle&) = delete;
};

struct ImGuiSession {
  explicit ImGuiSession(GLFWwindow* window) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // never write imgui.ini into the working folder
    ImGui::StyleColorsDark();
    // Callbacks are ours (they forward to ImGui), so no mouse or key event is lost between
    // frames: ImGui 1.86 keeps only the state at each frame.
    ImGui_ImplGlfw_InitForOpenGL(window, false);
    ImGui_ImplOpenGL3_Init("#version 330 core");
  }
  ~ImGuiSession() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  ImGuiSession(const ImGuiSession&) = delete;
  ImGuiSession& operator=(const ImGuiSession&) = delete;
};

struct GlObjects {
  unsigned vertexArray = 0;
  unsigned renderTexture = 0;
  GlObjects() { glGenVertexArrays(1, &vertexArray); }
  ~GlObjects() {
    if (renderTexture != 0) glDeleteTextures(1, &renderTexture);
    glDeleteVertexArrays(1, &vertexArray);
  }
  GlObjects(const GlObjects&) = delete;
  GlObjects& operator=(const GlObjects&) = delete;
};

// The parser names the line and column of the TOML it was given; for an edit that text is
// the window's own, so only the key and what is allowed are worth showing.
std::string withoutPosition(const std::string& message) {
  const std::string prefix = std::string(kEditedSceneName) + ":";
  if (message.rfind(prefix, 0) != 0) return message;
  const std::size_t end = message.find(": ", prefix.size());
  return end == std::string::npos ? message : message.substr(end + 2);
}

bool sameSettings(scene::Scene a, scene::Scene b) {
  a.sourcePath.clear();
  a.sourceText.clear();
  b.sourcePath.clear();
  b.sourceText.clear();
  return a == b;
}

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
  static Window& of(GLFWwindow* w) { return *static_cast<Window*>(glfwGetWindowUserPointer(w)); }

  // The scene.
  scene::Scene effective() const;  // edited_ less the hidden context objects
  void commit(const scene::Scene& after, bool validate);
  void requestPrepare();
  void takePrepared();
  template <class F>
  void editCamera(F&& change);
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
  void drawPanels();
  void drawHelp();
  void drawOverlays();
  void drawImage(unsigned texture, const Rect& r, bool flipY);
  void updateTitle();
  void setStatus(std::string text, bool error);

  // Panels: each edits `s` (a copy of edited_), committed when it changed.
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
  std::unique_ptr<Preparer> preparer_;

  scene::Scene loaded_;     // as given: Reset goes back to its camera
  scene::Scene edited_;     // what the panels edit (every context object, hidden or not)
  scene::Scene saved_;      // effective() as last saved or loaded, for "(modified)"
  scene::Scene displayed_;  // the frame's resolved scene with later redraw edits
  std::optional<scene::Scene> sequenceScene_;  // the scene of the preparer's FrameSequence
  std::shared_ptr<const tracer::PreparedFrame> frame_;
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
  std::shared_ptr<RenderJob> render_;
  std::thread renderThread_;
  bool renderQueued_ = false;
  int renderWidth_ = 0, renderHeight_ = 0;  // of gl_.renderTexture
  std::string renderSummary_;
};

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
  display_ = std::make_unique<GlProgram>(
      std::vector<ShaderPiece>{
          {"preview/shaders/fullscreen.vert", glsl::preview_shaders_fullscreen_vert}},
      std::vector<ShaderPiece>{{"preview/window.cpp (display)", kDisplayFragment}});
  preparer_ = std::make_unique<Preparer>([] { glfwPostEmptyEvent(); });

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

// ------------------------------------------------------------------------------ the scene

scene::Scene Window::effective() const {
  scene::Scene s = edited_;
  const auto drop = [](auto& list, const std::vector<bool>& hidden) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < list.size(); ++i)
      if (i >= hidden.size() || !hidden[i]) list[kept++] = list[i];
    list.resize(kept);
  };
  drop(s.context.isosurfaces, hiddenIsosurfaces_);
  drop(s.context.lattices, hiddenLattices_);
  drop(s.context.slices, hiddenSlices_);
  drop(s.context.planes, hiddenPlanes_);
  return s;
}

void Window::commit(const scene::Scene& after, bool validate) {
  scene::Scene next = after;
  if (validate) {
    try {
      next = validated(after);
      editError_.clear();
    } catch (const std::exception& e) {
      editError_ = std::string("rejected: ") + withoutPosition(e.what());
      return;  // the widgets show edited_ again next frame
    }
  }
  const EditKind kind = classifyEdit(edited_, next);
  edited_ = std::move(next);
  switch (kind) {
    case EditKind::None:
      break;
    case EditKind::Redraw:
      applyRedrawEdits(displayed_, effective());
      previewDirty_ = true;
      break;
    case EditKind::Time:
    case EditKind::Prepare:
      requestPrepare();
      break;
  }
}

void Window::requestPrepare() {
  Preparer::Request r;
  r.id = ++requestId_;
  r.scene = effective();
  r.timestep = r.scene.data.timestep;
  r.newSequence =
      !sequenceScene_ || !r.timestep || classifyEdit(*sequenceScene_, r.scene) == EditKind::Prepare;
  if (r.newSequence) sequenceScene_ = r.scene;
  preparer_->submit(std::move(r));
}

void Window::takePrepared() {
  std::optional<Preparer::Result> r = preparer_->take();
  if (!r) return;
  if (r->countKnown) timestepCount_ = r->timestepCount;
  if (!r->frame) {
    prepareError_ = r->error;
    sequenceScene_.reset();
    return;
  }
  if (r->id == requestId_) prepareError_.clear();
  prepareSeconds_ = r->seconds;
  frame_ = r->frame;
  renderer_->setFrame(*frame_);
  displayed_ = frame_->resolved;
  applyRedrawEdits(displayed_, effective());
  previewDirty_ = true;
}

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

void Window::resetCamera() {
  scene::Scene after = edited_;
  after.camera = loaded_.camera;
  commit(after, true);
}

void Window::toggleProjection() {
  editCamera([](scene::CameraSettings& c) {
    setProjection(c, c.projection == scene::Projection::Perspective
                         ? scene::Projection::Orthographic
                         : scene::Projection::Perspective);
  });
}

// ------------------------------------------------------------------------------ time

std::int64_t Window::currentTimestep() const {
  if (edited_.data.timestep) return *edited_.data.timestep;
  if (!continuousTime() && frame_ && frame_->resolved.data.timestep)
    return *frame_->resolved.data.timestep;
  return scene::nearestTimestep(edited_.data.time, edited_.data.timeStart, edited_.data.timeStep);
}

double Window::quakeSliderEnd() const {
  const scene::DataSettings& d = edited_.data;
  return d.timeStart + std::max(kQuakeSliderSteps * d.timeStep, 2.0 * (loadedTime_ - d.timeStart));
}

void Window::setTimestep(std::int64_t k) {
  scene::Scene after = edited_;
  after.data.timestep = std::max<std::int64_t>(k, 0);
  commit(after, true);
}

void Window::step(int direction, bool wrap) {
  const scene::DataSettings& d = edited_.data;
  std::int64_t k = 0;
  if (continuousTime()) {
    if (d.timestep) {
      k = *d.timestep + direction;
    } else {
      // From a time between timesteps: the next one either way.
      const double u = (d.time - d.timeStart) / d.timeStep;
      k = direction > 0 ? static_cast<std::int64_t>(std::floor(u + 1e-6)) + 1
                        : static_cast<std::int64_t>(std::ceil(u - 1e-6)) - 1;
    }
    const double end = quakeSliderEnd();
    if (wrap && d.timeStart + static_cast<double>(k) * d.timeStep > end + 1e-9 * d.timeStep) k = 0;
    k = std::max<std::int64_t>(k, 0);
  } else {
    const std::int64_t count = static_cast<std::int64_t>(timestepCount_.value_or(1));
    k = currentTimestep() + direction;
    if (wrap)
      k = ((k % count) + count) % count;
    else
      k = std::clamp<std::int64_t>(k, 0, count - 1);
  }
  setTimestep(k);
}

// ------------------------------------------------------------------------------ save, render

void Window::save(const fs::path& path) {
  if (path.empty()) {
    setStatus("save: no file name; type one into Save as", true);
    return;
  }
  try {
    const fs::path target = fs::absolute(path);
    const SavedScene written = saveScene(effective(), target, fileText_);
    path_ = target;
    fileText_ = written.text;
    edited_.sourcePath = target;
    saved_ = effective();
    std::string message = "saved " + target.string();
    if (!written.rewritten.empty()) message += " (every key written: " + written.rewritten + ")";
    setStatus(message, false);
    if (!options_.quiet) std::fprintf(stderr, "glyphtrace: %s\n", message.c_str());
  } catch (const std::exception& e) {
    setStatus(std::string("save: ") + e.what(), true);
  }
}

void Window::startRender() {
  if (render_ && !render_->finished) return;
  if (!frame_ || preparer_->busy()) {
    renderQueued_ = true;  // starts when the frame being prepared arrives
    return;
  }
  renderQueued_ = false;
  joinRender();
  auto job = std::make_shared<tracer::PreparedFrame>(*frame_);
  job->resolved = displayed_;
  const double scale = kRenderScales[renderScale_];
  scene::OutputSettings& out = job->resolved.output;
  out.width = std::max(1, static_cast<int>(std::lround(out.width * scale)));
  out.height = std::max(1, static_cast<int>(std::lround(out.height * scale)));
  auto state = std::make_shared<RenderJob>();
  state->width = out.width;
  state->height = out.height;
  state->samples = out.samples;
  render_ = state;
  const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency() - 1));
  renderThread_ = std::thread([job, state, threads] {
    try {
      tracer::RenderControl control;
      control.threads = threads;  // one core left to the window
      control.cancel = &state->cancel;
      control.progress = [state](const tracer::RenderProgress& p) {
        state->tilesTotal = p.tilesTotal;
        state->tilesDone = p.tilesDone;
        glfwPostEmptyEvent();
      };
      tracer::RenderResult result = tracer::renderFrame(*job, control);
      const std::lock_guard lock(state->mutex);
      state->film = std::move(result.film);
      state->stats = result.stats;
      state->warnings = std::move(result.warnings);
    } catch (const std::exception& e) {
      const std::lock_guard lock(state->mutex);
      state->error = e.what();
    }
    state->finished = true;
    glfwPostEmptyEvent();
  });
  setStatus("rendering " + std::to_string(out.width) + " x " + std::to_string(out.height) + ", " +
                std::to_string(out.samples) + " samples per pixel",
            false);
}

void Window::cancelRender() {
  renderQueued_ = false;
  if (render_) render_->cancel = true;
}

void Window::joinRender() {
  if (renderThread_.joinable()) renderThread_.join();
}

void Window::pollRender() {
  if (!render_ || !render_->finished || !renderThread_.joinable()) return;
  joinRender();
  const std::lock_guard lock(render_->mutex);
  if (!render_->error.empty()) {
    setStatus("render: " + render_->error, true);
    return;
  }
  if (render_->stats.cancelled || !render_->film) {
    setStatus("render cancelled", false);
    return;
  }
  const tracer::ImageFilm& film = *render_->film;
  std::vector<float> pixels(static_cast<std::size_t>(film.width()) * film.height() * 4);
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      const glm::vec4& c = film.at(x, y).rgba;
      float* p = &pixels[(static_cast<std::size_t>(y) * film.width() + x) * 4];
      p[0] = c.r;
      p[1] = c.g;
      p[2] = c.b;
      p[3] = c.a;
    }
  if (gl_.renderTexture == 0) glGenTextures(1, &gl_.renderTexture);
  glBindTexture(GL_TEXTURE_2D, gl_.renderTexture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, film.width(), film.height(), 0, GL_RGBA, GL_FLOAT,
               pixels.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_2D, 0);
  renderWidth_ = film.width();
  renderHeight_ = film.height();
  showRender_ = true;
  char summary[160];
  std::snprintf(summary, sizeof summary, "render: %d x %d, %d spp, %.2f s", render_->width,
                render_->height, render_->samples, render_->stats.seconds);
  renderSummary_ = summary;
  std::string text = summary;
  for (const std::string& w : render_->warnings) text += "; warning: " + w;
  setStatus(text, false);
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
  if (!renderRect_.empty()) label(renderRect_, renderSummary_ + " (tracer)");
}

void Window::drawHelp() {
  if (!showHelp_) return;
  ImGui::SetNextWindowPos(ImVec2(kPanelWidth + 40.0f, 40.0f), ImGuiCond_FirstUseEver);
  if (ImGui::Begin("Help (F1 or H)", &showHelp_, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted(kHelpText);
    const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
    helpWindow_ = {pos.x, pos.y, size.x, size.y};
  }
  ImGui::End();
}

void Window::drawPanels() {
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::SetNextWindowPos(ImVec2(0.0f, 0.0f));
  ImGui::SetNextWindowSize(ImVec2(kPanelWidth, io.DisplaySize.y));
  ImGui::Begin("glyphtrace", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoTitleBar);
  ImGui::PushItemWidth(-150.0f);

  // Status first: what is shown, what went wrong.
  if (frame_) {
    ImGui::Text("%zu glyphs of %zu points at t = %.4g", frame_->glyphs.count(), frame_->stats.count,
                frame_->resolved.data.time);
    if (preparer_->busy())
      ImGui::TextDisabled("preparing the next frame ...");
    else
      ImGui::TextDisabled("prepared in %.2f s", prepareSeconds_);
  } else {
    ImGui::TextUnformatted("preparing the first frame ...");
  }
  const ImVec4 red(1.0f, 0.45f, 0.4f, 1.0f);
  for (const std::string* e : {&editError_, &prepareError_}) {
    if (e->empty()) continue;
    ImGui::PushStyleColor(ImGuiCol_Text, red);
    ImGui::TextWrapped("%s", e->c_str());
    ImGui::PopStyleColor();
  }
  if (!status_.empty()) {
    if (statusIsError_) ImGui::PushStyleColor(ImGuiCol_Text, red);
    ImGui::TextWrapped("%s", status_.c_str());
    if (statusIsError_) ImGui::PopStyleColor();
  }
  if (ImGui::SmallButton("Help (F1)")) showHelp_ = !showHelp_;
  ImGui::Separator();

  filePanel();
  renderPanel();
  scene::Scene s = edited_;
  timePanel(s);
  cameraPanel(s);
  glyphPanel(s);
  colourPanel(s);
  haloPanel(s);
  lightingPanel(s);
  ssaoPanel(s);
  contextPanel(s);
  filterPanel(s);
  dataPanel(s);
  outputPanel(s);
  if (!(s == edited_)) commit(s, true);

  ImGui::PopItemWidth();
  popupOpen_ = ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel);
  ImGui::End();
}

void Window::filePanel() {
  if (!ImGui::CollapsingHeader("File", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::TextWrapped("%s", path_.c_str());
  if (ImGui::Button("Save (Ctrl+S)")) save(path_);
  ImGui::InputText("##saveas", &saveAsPath_);
  ImGui::SameLine();
  if (ImGui::Button("Save as")) save(saveAsPath_);
  helpMarker(
      "Edits only the keys that changed in the file as loaded (comments, order and untouched "
      "values are kept), atomically. Ctrl+Shift+S saves to this path. Hidden context objects "
      "are left out.");
}

void Window::renderPanel() {
  if (!ImGui::CollapsingHeader("Render (tracer)", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const bool running = render_ && !render_->finished;
  ImGui::Combo("size", &renderScale_, kRenderScaleNames, IM_ARRAYSIZE(kRenderScaleNames));
  helpMarker("Of output.width x output.height; smaller renders are quick looks.");
  ImGui::BeginDisabled(running);
  if (ImGui::Button("Render (Ctrl+R)")) startRender();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::BeginDisabled(!running && !renderQueued_);
  if (ImGui::Button("Cancel (Esc)")) cancelRender();
  ImGui::EndDisabled();
  if (gl_.renderTexture != 0) {
    ImGui::SameLine();
    ImGui::Checkbox("show", &showRender_);
  }
  if (running) {
    const std::size_t total = render_->tilesTotal, done = render_->tilesDone;
    const float fraction = total > 0 ? static_cast<float>(done) / static_cast<float>(total) : 0.0f;
    const double seconds = std::chrono::duration<double>(Clock::now() - render_->start).count();
    char overlay[64];
    std::snprintf(overlay, sizeof overlay, "%zu / %zu tiles, %.0f s", done, total, seconds);
    ImGui::ProgressBar(fraction, ImVec2(-1.0f, 0.0f), overlay);
  } else if (renderQueued_) {
    ImGui::TextUnformatted("waiting for the frame being prepared ...");
  }
}

void Window::timePanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("Time", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const scene::DataSettings& d = edited_.data;
  if (continuousTime()) {
    double t = d.timestep ? d.timeStart + static_cast<double>(*d.timestep) * d.timeStep : d.time;
    const double lo = d.timeStart, hi = quakeSliderEnd();
    if (ImGui::SliderScalar("time (s)", ImGuiDataType_Double, &t, &lo, &hi, "%.4f")) {
      s.data.timestep.reset();
      s.data.time = t;
    }
  } else if (timestepCount_ && *timestepCount_ > 1) {
    std::int64_t k = currentTimestep();
    const std::int64_t lo = 0, hi = static_cast<std::int64_t>(*timestepCount_) - 1;
    if (ImGui::SliderScalar("timestep", ImGuiDataType_S64, &k, &lo, &hi)) s.data.timestep = k;
    if (frame_) ImGui::Text("t = %.6g", frame_->resolved.data.time);
  } else {
    ImGui::TextUnformatted("the data has one timestep");
  }
  if (ImGui::Button("<< step")) {
    playing_ = false;
    step(-1, false);
    s = edited_;
  }
  ImGui::SameLine();
  if (ImGui::Button(playing_ ? "Pause" : "Play")) playing_ = !playing_;
  ImGui::SameLine();
  if (ImGui::Button("step >>")) {
    playing_ = false;
    step(+1, false);
    s = edited_;
  }
  ImGui::SameLine();
  ImGui::SetNextItemWidth(80.0f);
  double fps = playFps_;
  const double fpsLo = 0.5, fpsHi = 60.0;
  if (ImGui::SliderScalar("fps", ImGuiDataType_Double, &fps, &fpsLo, &fpsHi, "%.1f"))
    playFps_ = fps;
  if (continuousTime()) ImGui::Text("steps of data.time_step = %g s", d.timeStep);
}

void Window::cameraPanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("Camera", ImGuiTreeNodeFlags_DefaultOpen)) return;
  if (!frame_) return;
  scene::CameraSettings c = explicitCamera(s.camera, displayed_.camera);
  bool changed = false;
  int projection = static_cast<int>(c.projection);
  bool switched = ImGui::RadioButton("perspective", &projection, 0);
  ImGui::SameLine();
  switched |= ImGui::RadioButton("orthographic (O)", &projection, 1);
  if (switched) {
    setProjection(c, static_cast<scene::Projection>(projection));
    changed = true;
  }
  if (c.projection == scene::Projection::Perspective) {
    changed |= sliderDouble("fov (deg)", c.fov, 1.0, 170.0, "%.1f");
  } else if (c.viewHeight) {
    changed |= dragDouble("view height", *c.viewHeight);
  }
  changed |= dragVec3("position", *c.position);
  changed |= dragVec3("look at", *c.lookAt);
  changed |= dragVec3("up", c.up, 0.01);
  if (changed) s.camera = c;
  if (ImGui::Button("Reset (R)")) {
    s.camera = loaded_.camera;
  }
  helpMarker("Left drag orbits, right or middle drag pans, the wheel zooms.");
}

void Window::glyphPanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("Glyphs", ImGuiTreeNodeFlags_DefaultOpen)) return;
  scene::GlyphSettings& g = s.glyphs;
  const scene::GlyphSettings& r = displayed_.glyphs;
  const scene::GlyphShape before = g.shape;
  if (enumCombo("shape", g.shape, kShapeNames) && g.dipole == scene::defaultDipole(before))
    g.dipole = scene::defaultDipole(g.shape);  // the shape's own constants, unless set
  enumCombo("texture", g.texture, kTextureNames);
  optionalDouble("base size", g.size, r.size.value_or(1.0));
  switch (g.shape) {
    case scene::GlyphShape::Ellipsoid:
      sliderDouble("ellipsoid ratio", g.ellipsoidRatio, 0.01, 1.0);
      break;
    case scene::GlyphShape::Comet:
      sliderDouble("head ratio", g.comet.headRatio, 0.01, 1.0);
      break;
    case scene::GlyphShape::Arrow:
      sliderDouble("shaft ratio", g.arrow.shaftRatio, 0.01, 1.0);
      sliderDouble("head length ratio", g.arrow.headLengthRatio, 0.01, 2.0);
      sliderDouble("head radius ratio", g.arrow.headRadiusRatio, 0.01, 1.0);
      enumCombo("arrow base", g.arrow.base, kArrowBaseNames);
      break;
    case scene::GlyphShape::Triglyph:
      sliderDouble("radius ratio", g.triglyph.radiusRatio, 0.01, 1.0);
      sliderDouble("taper", g.triglyph.taper, 0.0, 1.0);
      sliderDouble("edge width", g.triglyph.edgeWidth, 0.0, 0.5);
      break;
    case scene::GlyphShape::Twig:
      optionalDouble("length scale", g.twig.lengthScale, r.twig.lengthScale.value_or(1.0));
      sliderDouble("twig radius ratio", g.twig.radiusRatio, 0.001, 0.5);
      break;
    case scene::GlyphShape::Sphere:
    case scene::GlyphShape::Square:
      break;
  }
  section("visibility");
  enumCombo("scale mapping", g.scale, kScaleNames);
  dragDouble("scale factor", g.scaleFactor);
  textField("scale by", g.scaleBy);
  helpMarker("magnitude, a component (vx, vy, vz), a derived field or a scalar of the data; Enter");
  optionalDouble("magnitude max", g.magnitudeMax, r.magnitudeMax.value_or(1.0));
  sliderDouble("min scale", g.minScale, 0.0, 1.0);
  enumCombo("visibility to", g.visibilityTo, kVisibilityToNames);
  sliderDouble("opacity", g.opacity, 0.0, 1.0);
  enumCombo("zero vectors", g.zeroVectors, kZeroVectorNames);
  if (g.scale == scene::ScaleMapping::Bezier) {
    std::vector<glm::dvec2>& points = g.bezier.points;
    for (std::size_t i = 0; i < points.size(); ++i) {
      ImGui::PushID(static_cast<int>(i));
      dragVec2("control point", points[i], 0.005);
      ImGui::PopID();
    }
    if (ImGui::SmallButton("add point") && points.size() >= 2)
      points.insert(points.end() - 1, 0.5 * (points[points.size() - 2] + points.back()));
    ImGui::SameLine();
    if (ImGui::SmallButton("remove point") && points.size() > 2) points.erase(points.end() - 2);
  } else if (g.scale == scene::ScaleMapping::LinearHistory) {
    dragDouble("history p", g.history.p, 0.01);
    dragDouble("history s", g.history.s, 0.01);
    dragDouble("history c", g.history.c, 0.01);
  } else if (g.scale == scene::ScaleMapping::OrientationDifference) {
    enumCombo("metric", g.orientationDifference.metric, kMetricNames);
  }
  section("placement");
  sliderDouble("jitter", g.jitter, 0.0, 0.5);
  helpMarker("Maximum offset as a fraction of the cell (thesis 2.3).");
  section("texture");
  if (g.texture == scene::Texture::Dipole) {
    dragDouble("dipole exponent", g.dipole.exponent, 0.5, 0.0, 1e6);
    sliderDouble("dipole ka", g.dipole.ka, 0.0, 1.0);
    sliderDouble("dipole kd", g.dipole.kd, 0.0, 1.0);
    sliderDouble("dipole ks", g.dipole.ks, 0.0, 1.0);
  } else if (g.texture == scene::Texture::Cross) {
    sliderDouble("arm angle (deg)", g.cross.armAngle, 0.0, 90.0, "%.2f");
    sliderDouble("spot angle (deg)", g.cross.spotAngle, 0.0, 90.0, "%.2f");
  } else if (g.texture == scene::Texture::Rings) {
    for (std::size_t i = 0; i < g.rings.intervals.size(); ++i) {
      ImGui::PushID(static_cast<int>(i));
      dragVec2("band", g.rings.intervals[i], 0.005);
      ImGui::PopID();
    }
    colorEdit("ring colour", g.rings.color);
  }
}

void Window::colourPanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("Colour", ImGuiTreeNodeFlags_DefaultOpen)) return;
  scene::GlyphSettings& g = s.glyphs;
  const scene::GlyphSettings& r = displayed_.glyphs;
  bool constant = g.color.has_value();
  if (ImGui::Checkbox("one colour", &constant))
    g.color = constant ? std::optional<glm::dvec3>(glm::dvec3(0.5)) : std::nullopt;
  if (g.color) {
    colorEdit("colour", *g.color);
    return;
  }
  static const std::vector<std::string> names = materials::Colormap::names();
  if (ImGui::BeginCombo("colormap", g.colormap.c_str())) {
    for (const std::string& name : names)
      if (ImGui::Selectable(name.c_str(), name == g.colormap)) g.colormap = name;
    ImGui::EndCombo();
  }
  textField("colour by", g.colorBy);
  helpMarker("magnitude, a component, a derived field or a scalar of the data; Enter");
  optionalVec2("range", g.colorRange, r.colorRange.value_or(glm::dvec2(0.0, 1.0)));
  enumCombo("auto range", g.autoRange, kAutoRangeNames);
  sliderDouble("colour jitter", g.colorJitter.amount, 0.0, 1.0);
}

void Window::haloPanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("Halos")) return;
  scene::HaloSettings& h = s.glyphs.halo;
  enumCombo("halo", h.style, kHaloStyleNames);
  dragDouble("halo width", h.width, 0.005, 0.0, 100.0);
  enumCombo("width units", h.units, kHaloUnitNames);
  colorEdit("halo colour", h.color);
  ImGui::Checkbox("casts AO (tracer)", &h.castsAo);
  ImGui::Checkbox("casts shadows (tracer)", &h.castsShadows);
}

void Window::lightingPanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("Lighting", ImGuiTreeNodeFlags_DefaultOpen)) return;
  scene::LightingSettings& l = s.lighting;
  const scene::LightingSettings& r = displayed_.lighting;
  sliderDouble("ambient", l.ambient, 0.0, 2.0);
  dragVec3("light direction", l.light.direction, 0.01);
  helpMarker("Towards the light; need not be unit.");
  sliderDouble("light intensity", l.light.intensity, 0.0, 2.0);
  ImGui::Checkbox("shadows (tracer)", &l.light.shadows);
  section("ambient occlusion");
  dragInt("AO samples", l.ao.samples, 0, 1024);
  helpMarker("The tracer's AO rays per camera sample; 0 turns AO off (SSAO too).");
  optionalDouble("AO distance", l.ao.distance, r.ao.distance.value_or(1.0));
  sliderDouble("AO strength", l.ao.strength, 0.0, 1.0);
  enumCombo("AO mode", l.ao.mode, kAoModeNames);
  const auto cue = [](const char* name, scene::DepthCueSettings& c,
                      const scene::DepthCueSettings& resolved) {
    ImGui::PushID(name);
    ImGui::Checkbox(name, &c.enabled);
    if (c.enabled) {
      optionalDouble("start", c.start, resolved.start.value_or(0.0));
      optionalDouble("end", c.end, resolved.end.value_or(1.0));
      sliderDouble("minimum", c.minimum, 0.0, 1.0);
    }
    ImGui::PopID();
  };
  section("depth cues");
  cue("fog", l.fog, r.fog);
  cue("attenuation", l.attenuation, r.attenuation);
}

void Window::ssaoPanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("SSAO (preview)")) return;
  scene::SsaoSettings& a = s.preview.ssao;
  const scene::SsaoSettings& r = displayed_.preview.ssao;
  ImGui::Checkbox("enabled", &a.enabled);
  enumCombo("method", a.method, kSsaoMethodNames);
  dragInt("samples", a.samples, 1, 256);
  const double radius = r.radius.value_or(displayed_.lighting.ao.distance.value_or(1.0));
  optionalDouble("radius", a.radius, radius);
  if (a.method == scene::SsaoMethod::Hemisphere) {
    optionalDouble("bias", a.bias, r.bias.value_or(scene::kSsaoBiasPerRadius * radius));
  } else {
    dragDouble("exaggeration", a.exaggeration, 0.1, 0.0, 1e4);
    sliderDouble("noise (texels)", a.noise, 0.0, 4.0);
    optionalDouble("near", a.nearPlane, r.nearPlane.value_or(renderer_->view().nearPlane));
    optionalDouble("far", a.farPlane, r.farPlane.value_or(renderer_->view().farPlane));
  }
}

void Window::contextPanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("Context")) return;
  scene::ContextSettings& c = s.context;
  bool visibilityChanged = false;
  const auto list = [&](const char* kind, auto& items, std::vector<bool>& hidden) {
    hidden.resize(items.size(), false);
    for (std::size_t i = 0; i < items.size(); ++i) {
      ImGui::PushID(kind);
      ImGui::PushID(static_cast<int>(i));
      bool shown = !hidden[i];
      const std::string label = std::string(kind) + "[" + std::to_string(i) + "]";
      if (ImGui::Checkbox(label.c_str(), &shown)) {
        hidden[i] = !shown;
        visibilityChanged = true;
      }
      ImGui::SameLine();
      ImGui::SetNextItemWidth(120.0f);
      sliderDouble("opacity", items[i].opacity, 0.0, 1.0);
      ImGui::SameLine();
      ImGui::SetNextItemWidth(80.0f);
      enumCombo("##texture", items[i].texture, kContextTextureNames);
      ImGui::PopID();
      ImGui::PopID();
    }
  };
  list("isosurface", c.isosurfaces, hiddenIsosurfaces_);
  list("lattice", c.lattices, hiddenLattices_);
  list("slice", c.slices, hiddenSlices_);
  list("plane", c.planes, hiddenPlanes_);
  ImGui::Checkbox("box", &c.box.enabled);
  if (c.box.enabled) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(120.0f);
    sliderDouble("box radius", c.box.radius, 0.001, 1.0);
  }
  if (c.isosurfaces.empty() && c.lattices.empty() && c.slices.empty() && c.planes.empty())
    ImGui::TextDisabled("the scene has no [[context.*]] objects");
  if (visibilityChanged) requestPrepare();
}

void Window::filterPanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("Filters")) return;
  enumCombo("orientation", s.filters.orientation, kOrientationNames);
  dragDouble("displace", s.filters.displace, 0.01);
  helpMarker("Positions move by displace x displacement (0: off).");
}

void Window::dataPanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("Data")) return;
  scene::DataSettings& d = s.data;
  dragDouble("time start", d.timeStart, 0.001);
  dragDouble("time step", d.timeStep, 0.0005, 1e-9, 1e9, "%.6g");
  if (d.source != scene::DataSourceKind::Quake) {
    ImGui::TextDisabled("file source: the files are set in the scene file");
    return;
  }
  scene::QuakeSettings& q = d.quake;
  ImGui::DragInt3("dims", &q.dims.x, 0.2f, 2, 512);
  dragVec3("spacing", q.spacing);
  dragVec3("origin", q.origin);
  enumCombo("source time function", q.stf, kStfNames);
  dragDouble("duration", q.duration, 0.001, 1e-6, 100.0);
  sliderDouble("strike", q.strike, 0.0, 360.0, "%.1f");
  sliderDouble("dip", q.dip, 0.0, 90.0, "%.1f");
  sliderDouble("rake", q.rake, -180.0, 180.0, "%.1f");
  dragDouble("vp", q.vp);
  dragDouble("vs", q.vs);
  dragDouble("density", q.density);
  dragDouble("moment", q.moment);
  ImGui::Checkbox("basin", &q.basin.enabled);
}

void Window::outputPanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("Output")) return;
  scene::OutputSettings& o = s.output;
  dragInt("width", o.width, 1, 65536, 1.0f);
  dragInt("height", o.height, 1, 65536, 1.0f);
  dragInt("samples", o.samples, 1, 65536);
  enumCombo("pixel filter", o.filter, kFilterNames);
  colorEdit("background", o.background);
  ImGui::Checkbox("transparent", &o.transparent);
  if (frame_) ImGui::TextDisabled("writes %s", o.file.c_str());
  int scale = previewScale_;
  if (ImGui::Combo("preview resolution", &scale, kPreviewScaleNames,
                   IM_ARRAYSIZE(kPreviewScaleNames))) {
    previewScale_ = scale;
    previewDirty_ = true;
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

}  // namespace

int runWindow(const scene::Scene& scene, const WindowOptions& options) {
  Window window(scene, options);
  window.run();
  return 0;
}

}  // namespace gt::preview
