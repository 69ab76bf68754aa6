// The preview window: its scene logic without a display (camera controls, edit classes, the
// parser round trip, save and reload), and the window itself under Xvfb, driven by xdotool: a
// left drag orbits the camera and Ctrl+S writes it to the scene file.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "preview/window_model.h"
#include "scene/scene_parser.h"
#include "tracer/image_output.h"

extern char** environ;

namespace gt::preview {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;

// A fresh folder under the system's temporary one, removed afterwards.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "gt_window_XXXXXX").string();
    path = mkdtemp(pattern.data());
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

scene::CameraSettings explicitPerspective() {
  scene::CameraSettings c;
  c.position = glm::dvec3(3000.0, -2000.0, 1500.0);
  c.lookAt = glm::dvec3(450.0, 350.0, 250.0);
  c.up = glm::dvec3(0.0, 0.0, 1.0);
  c.fov = 40.0;
  return c;
}

// The signed angle about `axis` from a to b, both projected onto the plane normal to it.
double angleAbout(const glm::dvec3& axis, glm::dvec3 a, glm::dvec3 b) {
  const glm::dvec3 n = glm::normalize(axis);
  a -= glm::dot(a, n) * n;
  b -= glm::dot(b, n) * n;
  return glm::degrees(std::atan2(glm::dot(glm::cross(a, b), n), glm::dot(a, b)));
}

scene::Scene withoutSource(scene::Scene s) {
  s.sourcePath.clear();
  s.sourceText.clear();
  return s;
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// ------------------------------------------------------------------------------ no display

TEST(WindowCamera, HorizontalDragTurnsTheEyeAboutUpThroughLookAt) {
  scene::CameraSettings c = explicitPerspective();
  const glm::dvec3 before = *c.position - *c.lookAt;
  orbit(c, 200.0, 0.0);
  const glm::dvec3 after = *c.position - *c.lookAt;
  EXPECT_NEAR(glm::length(after), glm::length(before), 1e-9 * glm::length(before));
  EXPECT_NEAR(angleAbout(c.up, before, after), -200.0 * kOrbitDegreesPerPixel, 1e-9);
  EXPECT_NEAR(after.z, before.z, 1e-9 * glm::length(before));  // height above look_at kept
  EXPECT_EQ(*c.lookAt, glm::dvec3(450.0, 350.0, 250.0));
}

TEST(WindowCamera, VerticalDragRaisesTheEyeAndStopsShortOfThePole) {
  scene::CameraSettings c = explicitPerspective();
  const glm::dvec3 before = *c.position - *c.lookAt;
  const double polar0 = glm::degrees(std::acos(glm::normalize(before).z));
  orbit(c, 0.0, 40.0);  // drag down: the eye rises by 10 degrees
  glm::dvec3 after = *c.position - *c.lookAt;
  EXPECT_NEAR(glm::degrees(std::acos(glm::normalize(after).z)),
              polar0 - 40.0 * kOrbitDegreesPerPixel, 1e-9);
  EXPECT_NEAR(angleAbout(c.up, before, after), 0.0, 1e-9);
  orbit(c, 0.0, 10000.0);
  after = *c.position - *c.lookAt;
  EXPECT_NEAR(glm::degrees(std::acos(glm::normalize(after).z)), kOrbitPoleDegrees, 1e-9);
  EXPECT_NEAR(glm::length(after), glm::length(before), 1e-9 * glm::length(before));
}

TEST(WindowCamera, PanMovesEyeAndLookAtTogetherByThePixelFootprint) {
  scene::CameraSettings c = explicitPerspective();
  const double distance = glm::length(*c.position - *c.lookAt);
  const glm::dvec3 eye = *c.position, target = *c.lookAt;
  pan(c, 100.0, 0.0, 500.0);
  const glm::dvec3 moved = *c.lookAt - target;
  EXPECT_NEAR(glm::length(*c.position - eye - moved), 0.0, 1e-9 * distance);
  // 100 of 500 pixels at look_at's distance: 2 · tan(20°) · distance / 5, to the left.
  EXPECT_NEAR(glm::length(moved), 2.0 * std::tan(glm::radians(20.0)) * distance / 5.0,
              1e-9 * distance);
  const glm::dvec3 right = glm::normalize(glm::cross(target - eye, c.up));
  EXPECT_LT(glm::dot(moved, right), 0.0);
}

TEST(WindowCamera, ZoomDolliesOrScalesTheViewHeight) {
  scene::CameraSettings c = explicitPerspective();
  const double distance = glm::length(*c.position - *c.lookAt);
  zoom(c, 2.0);
  EXPECT_NEAR(glm::length(*c.position - *c.lookAt),
              distance * kZoomPerWheelStep * kZoomPerWheelStep, 1e-9 * distance);
  zoom(c, -2.0);
  EXPECT_NEAR(glm::length(*c.position - *c.lookAt), distance, 1e-9 * distance);

  setProjection(c, scene::Projection::Orthographic);
  ASSERT_TRUE(c.viewHeight.has_value());
  EXPECT_NEAR(*c.viewHeight, 2.0 * distance * std::tan(glm::radians(20.0)), 1e-9 * distance);
  const double height = *c.viewHeight;
  zoom(c, 1.0);
  EXPECT_NEAR(*c.viewHeight, height * kZoomPerWheelStep, 1e-12 * height);
  zoom(c, -1.0);
  // Back to perspective: same framing of look_at's plane, so the eye is where it was.
  setProjection(c, scene::Projection::Perspective);
  EXPECT_FALSE(c.viewHeight.has_value());  // the parser takes view_height with orthographic only
  EXPECT_NEAR(glm::length(*c.position - *explicitPerspective().position), 0.0, 1e-6 * distance);
}

TEST(WindowEdits, CameraAndLightingRedrawOthersPrepare) {
  scene::Scene a;
  a.camera = explicitPerspective();
  scene::Scene b = a;
  orbit(b.camera, 10.0, 5.0);
  EXPECT_EQ(classifyEdit(a, b), EditKind::Redraw);
  b = a;
  b.lighting.ambient = 0.3;
  b.lighting.light.direction = {1.0, 0.0, 1.0};
  b.preview.ssao.samples = 8;
  EXPECT_EQ(classifyEdit(a, b), EditKind::Redraw);
  b = a;
  b.lighting.ao.error = 0.01;  // adaptive AO (tracer/integrator.h) is the tracer's business only
  b.lighting.ao.minSamples = 8;
  EXPECT_EQ(classifyEdit(a, b), EditKind::Redraw);
  b = a;
  b.data.timestep = 3;
  EXPECT_EQ(classifyEdit(a, b), EditKind::Time);
  b = a;
  b.glyphs.jitter = 0.2;
  EXPECT_EQ(classifyEdit(a, b), EditKind::Prepare);
  b = a;
  b.glyphs.size = 30.0;
  EXPECT_EQ(classifyEdit(a, b), EditKind::Prepare);
  b = a;
  b.lighting.fog.enabled = true;  // fitted to the data: prepared again
  EXPECT_EQ(classifyEdit(a, b), EditKind::Prepare);
  scene::Scene fogged = b;
  orbit(fogged.camera, 10.0, 0.0);  // fog fades by distance to the eye
  EXPECT_EQ(classifyEdit(b, fogged), EditKind::Prepare);
  b = a;
  b.context.axes.enabled = true;
  scene::Scene turned = b;
  orbit(turned.camera, 10.0, 0.0);  // the axes' edges are chosen for the camera
  EXPECT_EQ(classifyEdit(b, turned), EditKind::Prepare);
  scene::Scene framed;  // camera framed on the data: making it explicit resolves nothing new,
  b = framed;           // but going back to the default does
  b.camera = explicitPerspective();
  EXPECT_EQ(classifyEdit(b, framed), EditKind::Prepare);
  EXPECT_EQ(classifyEdit(a, a), EditKind::None);
  // As the panels make them: through the parser, which gives each edit its own source text.
  b = a;
  b.lighting.ambient = 0.3;
  EXPECT_EQ(classifyEdit(validated(a), validated(b)), EditKind::Redraw);
  EXPECT_EQ(classifyEdit(a, validated(a)), EditKind::None);
}

TEST(WindowEdits, RedrawEditsKeepResolvedDefaults) {
  scene::Scene resolved;
  resolved.camera = explicitPerspective();
  resolved.lighting.ao.distance = 123.0;
  scene::Scene edited;  // camera and AO distance left to the defaults
  edited.lighting.ambient = 0.25;
  applyRedrawEdits(resolved, edited);
  EXPECT_EQ(resolved.lighting.ambient, 0.25);
  EXPECT_EQ(resolved.lighting.ao.distance, 123.0);
  EXPECT_EQ(resolved.camera, explicitPerspective());
  edited.camera = explicitPerspective();
  orbit(edited.camera, 50.0, 0.0);
  applyRedrawEdits(resolved, edited);
  EXPECT_EQ(resolved.camera, edited.camera);
}

TEST(WindowEdits, InvalidValuesAreRejectedWithTheParsersMessage) {
  scene::Scene s;
  s.glyphs.size = -2.0;
  try {
    validated(s);
    FAIL() << "a negative glyph size was accepted";
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("glyphs.size"), std::string::npos) << e.what();
  }
  s.glyphs.size = 2.0;
  s.glyphs.jitter = 0.75;  // allowed: [0, 0.5]
  EXPECT_THROW(validated(s), scene::SceneError);
  s.glyphs.jitter = 0.25;
  EXPECT_EQ(withoutSource(validated(s)), withoutSource(s));
}

TEST(WindowSave, SavedFilesReloadToTheSameParameters) {
  const TempDir dir;
  for (const char* name : {"quake.toml", "basin.toml"}) {
    SCOPED_TRACE(name);
    scene::Scene s = scene::loadScene(fs::path(GT_EXAMPLES_DIR) / name);
    // What the panels and the mouse change.
    s.camera = explicitCamera(s.camera, explicitPerspective());
    orbit(s.camera, 37.0, -12.0);
    zoom(s.camera, 1.5);
    s.glyphs.shape = scene::GlyphShape::Comet;
    s.glyphs.jitter = 0.125;
    s.glyphs.colorRange = glm::dvec2(0.1, 0.7);
    s.lighting.ambient = 0.45;
    s.lighting.light.direction = {0.3, -0.2, 0.9};
    s.preview.ssao.method = scene::SsaoMethod::Thesis;
    s.data.time = 0.45;
    const fs::path out = dir.path / (std::string("saved-") + name);
    const SavedScene written = saveScene(s, out, s.sourceText);
    EXPECT_EQ(written.rewritten, "");
    // The file's comments stay, in order, starting where they did.
    std::istringstream lines(s.sourceText);
    std::size_t at = 0;
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind('#', 0) != 0) continue;
      const std::size_t found = written.text.find(line + "\n", at);
      ASSERT_NE(found, std::string::npos) << "lost '" << line << "'";
      if (at == 0) {
        EXPECT_EQ(found, 0u);
      }
      at = found + line.size();
    }
    const scene::Scene back = scene::loadScene(out);
    EXPECT_EQ(back.sourceText, written.text);
    EXPECT_EQ(scene::toToml(back), scene::toToml(s));  // readable when it fails
    EXPECT_EQ(withoutSource(back), withoutSource(s));
    EXPECT_FALSE(fs::exists(scene::temporaryPathFor(out)));
    // And again: a saved file saves to the same bytes.
    const fs::path again = dir.path / (std::string("again-") + name);
    saveScene(back, again, back.sourceText);
    std::ifstream f1(out), f2(again);
    std::stringstream t1, t2;
    t1 << f1.rdbuf();
    t2 << f2.rdbuf();
    EXPECT_EQ(t1.str(), t2.str());
  }
}

TEST(WindowSave, WithoutTheFileTextOrWhereItCannotBeEditedEveryKeyIsWritten) {
  const TempDir dir;
  const std::string text =
      "# a print\nformat = 1\n[output]\nprint = { width = \"4in\", height = \"3in\", dpi = 80 }\n"
      "[data]\ndims = [4, 4, 4]\n";
  const fs::path out = dir.path / "print.toml";
  scene::Scene s = scene::parseScene(text, out.string(), {}, dir.path);
  s.output.width = 300;  // beside the print: the text cannot say it in place
  const SavedScene written = saveScene(s, out, text);
  EXPECT_NE(written.rewritten.find("output.width"), std::string::npos) << written.rewritten;
  EXPECT_EQ(written.text, scene::toToml(s));
  EXPECT_EQ(readFile(out), written.text);
  EXPECT_EQ(saveScene(s, out).rewritten, "no file text to keep");
}

TEST(WindowSave, AnInvalidSceneIsNotWritten) {
  const TempDir dir;
  scene::Scene s;
  s.glyphs.opacity = 2.0;
  const fs::path out = dir.path / "bad.toml";
  EXPECT_THROW(saveScene(s, out), scene::SceneError);
  EXPECT_FALSE(fs::exists(out));
}

// ------------------------------------------------------------------------------ under Xvfb

bool onPath(const std::string& program) {
  return std::system(("command -v " + program + " > /dev/null 2>&1").c_str()) == 0;
}

// A child process with stdout and stderr into `log`; killed (if still running) on destruction.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::vector<std::string>& extraEnv,
        const fs::path& log) {
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    std::vector<std::string> envStrings = extraEnv;
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string entry = *e;
      bool overridden = false;
      for (const std::string& x : extraEnv)
        overridden |= entry.compare(0, x.find('=') + 1, x, 0, x.find('=') + 1) == 0;
      if (!overridden) envStrings.push_back(entry);
    }
    std::vector<char*> env;
    for (const std::string& e : envStrings) env.push_back(const_cast<char*>(e.c_str()));
    env.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    if (posix_spawnp(&pid_, args[0], &actions, nullptr, args.data(), env.data()) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Child() {
    if (pid_ <= 0 || exited_) return;
    kill(pid_, SIGTERM);
    if (!wait(3s)) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  bool started() const { return pid_ > 0; }
  // True once the child has exited (within `limit`); its status is in status().
  bool wait(std::chrono::milliseconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (!exited_) {
      if (waitpid(pid_, &status_, WNOHANG) == pid_) {
        exited_ = true;
        break;
      }
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(20ms);
    }
    return true;
  }
  int status() const { return status_; }

 private:
  pid_t pid_ = -1;
  int status_ = 0;
  bool exited_ = false;
};

// An Xvfb server on a display number nobody uses.
struct VirtualDisplay {
  std::optional<Child> server;
  int number = -1;
  explicit VirtualDisplay(const fs::path& logDir) {
    const int first = 100 + static_cast<int>(getpid() % 400);
    for (int n = first; n < first + 40 && number < 0; ++n) {
      const fs::path socket = "/tmp/.X11-unix/X" + std::to_string(n);
      if (fs::exists(socket) || fs::exists("/tmp/.X" + std::to_string(n) + "-lock")) continue;
      server.emplace(std::vector<std::string>{"Xvfb", ":" + std::to_string(n), "-screen", "0",
                                              "1280x800x24", "-nolisten", "tcp"},
                     std::vector<std::string>{}, logDir / ("xvfb" + std::to_string(n) + ".log"));
      if (!server->started()) return;
      for (int i = 0; i < 200 && !fs::exists(socket); ++i) {
        if (server->wait(0ms)) break;  // exited: the number was taken after all
        std::this_thread::sleep_for(25ms);
      }
      if (fs::exists(socket) && !server->wait(0ms))
        number = n;
      else
        server.reset();
    }
  }
  std::string name() const { return ":" + std::to_string(number); }
};

std::string run(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) out += buffer;
  pclose(pipe);
  return out;
}

// Ctrl+R ray-traces the frame beside the preview: the tracer reaches the window as the callback
// that `glyphtrace preview` passes in (the preview's libraries do not link the tracer).
TEST(WindowUnderXvfb, CtrlRRendersWithTheTracer) {
  ASSERT_TRUE(onPath("Xvfb") && onPath("xdotool"))
      << "needs Xvfb and xdotool (Debian: xvfb, xdotool); run scripts/install-deps.sh";
  const TempDir dir;
  const VirtualDisplay display(dir.path);
  ASSERT_GE(display.number, 0) << "no Xvfb display could be started";
  const fs::path scenePath = dir.path / "render-test.toml";
  {
    std::ofstream f(scenePath);
    f << "format = 1\n[output]\nwidth = 160\nheight = 120\nsamples = 1\n"
         "[data]\nsource = \"quake\"\ntime = 0.6\ndims = [8, 6, 4]\n"
         "[lighting.ao]\nsamples = 1\n";
  }
  const fs::path log = dir.path / "glyphtrace.log";
  Child app({GT_BINARY, "preview", scenePath.string()},
            {"DISPLAY=" + display.name(), "LSAN_OPTIONS=detect_leaks=0"}, log);
  ASSERT_TRUE(app.started());
  const std::string xdo = "DISPLAY=" + display.name() + " xdotool ";
  const std::string id = run("DISPLAY=" + display.name() +
                             " timeout 30 xdotool search --sync --onlyvisible --name 'glyphtrace "
                             "preview: render-test.toml' 2>/dev/null | head -n 1");
  ASSERT_FALSE(id.empty()) << "no window appeared; log:\n" << readFile(log);
  std::this_thread::sleep_for(500ms);
  ASSERT_EQ(std::system((xdo + "key ctrl+r").c_str()), 0);
  const auto end = std::chrono::steady_clock::now() + 120s;
  while (readFile(log).find("glyphtrace: render: ") == std::string::npos &&
         std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(100ms);
  const std::string text = readFile(log);
  std::system((xdo + "key ctrl+q").c_str());
  EXPECT_TRUE(app.wait(15s)) << "Ctrl+Q did not close the window; log:\n" << readFile(log);
  EXPECT_NE(text.find("glyphtrace: render: "), std::string::npos) << "no render; log:\n" << text;
  EXPECT_EQ(text.find("no tracer"), std::string::npos) << text;
}

TEST(WindowUnderXvfb, LeftDragOrbitsAndCtrlSSavesTheCamera) {
  // Declared dependencies (scripts/install-deps.sh): missing ones fail, never skip.
  ASSERT_TRUE(onPath("Xvfb") && onPath("xdotool"))
      << "needs Xvfb and xdotool (Debian: xvfb, xdotool); run scripts/install-deps.sh";
  const TempDir dir;
  const VirtualDisplay display(dir.path);
  ASSERT_GE(display.number, 0) << "no Xvfb display could be started";

  const fs::path scenePath = dir.path / "window-test.toml";
  {
    std::ofstream f(scenePath);
    f << "# A hand-written scene: Ctrl+S keeps this comment.\nformat = 1\n"
         "[output]\nwidth = 320\nheight = 240\nsamples = 4\n"
         "[camera]\nposition = [3000.0, -2000.0, 1500.0]  # the eye\n"
         "look_at = [450.0, 350.0, 250.0]\nup = [0.0, 0.0, 1.0]\nfov = 40  # degrees\n"
         "[data]\nsource = \"quake\"\ntime = 0.6\ndims = [10, 8, 6]\n"
         "[glyphs]\nshape = \"sphere\"\ntexture = \"diffuse\"\nscale = \"uniform\"\n"
         "[lighting.ao]\nsamples = 0\n";
  }
  const scene::Scene original = scene::loadScene(scenePath);
  const std::string originalText = readFile(scenePath);

  const fs::path log = dir.path / "glyphtrace.log";
  // In the sanitizer build, LeakSanitizer reports 2 x 56 bytes at the exit of any process that
  // made a Mesa GL context (`preview --offscreen` and test_preview as well): allocated by the
  // driver, which is unloaded before the report, so no suppression can name it, and the exit
  // status would be 1.
  // This test checks the window's behaviour, so leak checking is off for the window only.
  Child app({GT_BINARY, "preview", scenePath.string()},
            {"DISPLAY=" + display.name(), "LSAN_OPTIONS=detect_leaks=0"}, log);
  ASSERT_TRUE(app.started());
  const std::string xdo = "DISPLAY=" + display.name() + " xdotool ";
  const std::string id = run("DISPLAY=" + display.name() +
                             " timeout 30 xdotool search --sync --onlyvisible --name 'glyphtrace "
                             "preview: window-test.toml'"
                             " 2>/dev/null | head -n 1");
  ASSERT_FALSE(id.empty()) << "no window appeared; log:\n" << readFile(log);
  const std::string window = id.substr(0, id.find('\n'));

  // A 200-pixel drag to the right over the view (right of the 420-pixel panel), in steps.
  constexpr int kStartX = 850, kY = 420, kDrag = 200, kSteps = 10;
  ASSERT_EQ(std::system((xdo + "mousemove --window " + window + " " + std::to_string(kStartX) +
                         " " + std::to_string(kY))
                            .c_str()),
            0);
  std::this_thread::sleep_for(300ms);
  ASSERT_EQ(std::system((xdo + "mousedown 1").c_str()), 0);
  for (int i = 1; i <= kSteps; ++i) {
    const int x = kStartX + kDrag * i / kSteps;
    std::system(
        (xdo + "mousemove --window " + window + " " + std::to_string(x) + " " + std::to_string(kY))
            .c_str());
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_EQ(std::system((xdo + "mouseup 1").c_str()), 0);
  std::this_thread::sleep_for(200ms);
  ASSERT_EQ(std::system((xdo + "key ctrl+s").c_str()), 0);

  // The save is an atomic rename: the file is either the old one or the new one.
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (readFile(scenePath) == originalText && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(50ms);
  ASSERT_NE(readFile(scenePath), originalText) << "Ctrl+S saved nothing; log:\n" << readFile(log);

  std::system((xdo + "key ctrl+q").c_str());
  ASSERT_TRUE(app.wait(15s)) << "Ctrl+Q did not close the window; log:\n" << readFile(log);
  EXPECT_TRUE(WIFEXITED(app.status()) && WEXITSTATUS(app.status()) == 0)
      << "status " << app.status() << "; log:\n"
      << readFile(log);

  const scene::Scene saved = scene::loadScene(scenePath);
  const glm::dvec3 lookAt = *original.camera.lookAt;
  ASSERT_TRUE(saved.camera.position && saved.camera.lookAt);
  EXPECT_EQ(*saved.camera.lookAt, lookAt);
  const glm::dvec3 before = *original.camera.position - lookAt;
  const glm::dvec3 after = *saved.camera.position - lookAt;
  EXPECT_NEAR(glm::length(after), glm::length(before), 1e-6 * glm::length(before));
  // Drag right: the eye turns about up by -0.25 degrees per pixel, keeping its height.
  EXPECT_NEAR(angleAbout(original.camera.up, before, after), -kDrag * kOrbitDegreesPerPixel, 0.5);
  EXPECT_NEAR(after.z, before.z, 1e-3 * glm::length(before));
  // Everything else as it was.
  scene::Scene expected = original;
  expected.camera.position = saved.camera.position;
  EXPECT_EQ(withoutSource(saved), withoutSource(expected));
  EXPECT_NE(readFile(log).find("saved"), std::string::npos) << readFile(log);
  // Only the position's value changed in the file; its comment and every other line stayed.
  const std::string savedText = readFile(scenePath);
  const std::string positionLine = "position = [3000.0, -2000.0, 1500.0]  # the eye\n";
  const std::size_t at = originalText.find(positionLine);
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(savedText.substr(0, at), originalText.substr(0, at));
  const std::size_t lineEnd = savedText.find('\n', at);
  ASSERT_NE(lineEnd, std::string::npos);
  EXPECT_EQ(savedText.substr(lineEnd + 1), originalText.substr(at + positionLine.size()));
  const std::string line = savedText.substr(at, lineEnd - at);
  EXPECT_EQ(line.substr(0, 12), "position = [") << line;
  EXPECT_EQ(line.substr(line.size() - 12), "]  # the eye") << line;
}

TEST(WindowUnderXvfb, NoDisplayFailsNamingDisplayAndOffscreen) {
  const TempDir dir;
  const fs::path scenePath = dir.path / "s.toml";
  std::ofstream(scenePath) << "format = 1\n[data]\ndims = [4, 4, 4]\n";
  const fs::path log = dir.path / "log.txt";
  Child app({GT_BINARY, "preview", scenePath.string()}, {"DISPLAY=", "WAYLAND_DISPLAY="}, log);
  ASSERT_TRUE(app.started());
  ASSERT_TRUE(app.wait(30s));
  EXPECT_TRUE(WIFEXITED(app.status()) && WEXITSTATUS(app.status()) == 1) << readFile(log);
  const std::string text = readFile(log);
  EXPECT_NE(text.find("DISPLAY"), std::string::npos) << text;
  EXPECT_NE(text.find("--offscreen"), std::string::npos) << text;
}

}  // namespace
}  // namespace gt::preview
