// What the preview window's edits do to the scene: validation and the class of each edit
// (preview/window_model.h), preparing frames, the camera controls, time, save, and the tracer
// render beside the preview.
#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "preview/window_internal.h"

namespace gt::preview::ui {
namespace {

// The quake's time slider spans at least this many timesteps from time_start.
constexpr double kQuakeSliderSteps = 100.0;

// The parser names the line and column of the TOML it was given; for an edit that text is
// the window's own, so only the key and what is allowed are worth showing.
std::string withoutPosition(const std::string& message) {
  const std::string prefix = std::string(kEditedSceneName) + ":";
  if (message.rfind(prefix, 0) != 0) return message;
  const std::size_t end = message.find(": ", prefix.size());
  return end == std::string::npos ? message : message.substr(end + 2);
}

}  // namespace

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
  FramePreparer::Request r;
  r.id = ++requestId_;
  r.scene = effective();
  r.timestep = r.scene.data.timestep;
  r.newSequence =
      !sequenceScene_ || !r.timestep || classifyEdit(*sequenceScene_, r.scene) == EditKind::Prepare;
  if (r.newSequence) sequenceScene_ = r.scene;
  preparer_->submit(std::move(r));
}

void Window::takePrepared() {
  std::optional<FramePreparer::Result> r = preparer_->take();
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
  if (!options_.trace) {
    setStatus("render: this window has no tracer", true);
    return;
  }
  if (render_ && !render_->finished) return;
  if (!frame_ || preparer_->busy()) {
    renderQueued_ = true;  // starts when the frame being prepared arrives
    return;
  }
  renderQueued_ = false;
  joinRender();
  auto job = std::make_shared<frame::PreparedFrame>(*frame_);
  job->resolved = displayed_;
  const double scale = kRenderScales[renderScale_];
  scene::OutputSettings& out = job->resolved.output;
  out.width = std::max(1, static_cast<int>(std::lround(out.width * scale)));
  out.height = std::max(1, static_cast<int>(std::lround(out.height * scale)));
  auto state = std::make_shared<BackgroundRender>();
  state->width = out.width;
  state->height = out.height;
  state->samples = out.samples;
  render_ = state;
  const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency() - 1));
  // One core left to the window.
  renderThread_ = startBackgroundRender(options_.trace, std::move(job), state, threads,
                                        [] { glfwPostEmptyEvent(); });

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
  if (!render_->image || render_->image->cancelled) {
    setStatus("render cancelled", false);
    return;
  }
  const TracedImage& image = *render_->image;
  if (gl_.renderTexture == 0) glGenTextures(1, &gl_.renderTexture);
  glBindTexture(GL_TEXTURE_2D, gl_.renderTexture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, image.width, image.height, 0, GL_RGBA, GL_FLOAT,
               image.rgba.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_2D, 0);
  renderWidth_ = image.width;
  renderHeight_ = image.height;
  showRender_ = true;
  char summary[160];
  std::snprintf(summary, sizeof summary, "render: %d x %d, %d spp, %.2f s", render_->width,
                render_->height, render_->samples, image.seconds);
  renderSummary_ = summary;
  std::string text = summary;
  for (const std::string& w : image.warnings) text += "; warning: " + w;
  setStatus(text, false);
  if (!options_.quiet) std::fprintf(stderr, "glyphtrace: %s\n", text.c_str());
}

}  // namespace gt::preview::ui
