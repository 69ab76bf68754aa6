// The preview window's ImGui panels: the side panel with every setup parameter, the camera, the
// timesteps, save and the tracer render, and the help window.
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "materials/colormap.h"
#include "preview/key_widgets.h"
#include "preview/window_internal.h"

namespace gt::preview::ui {
namespace {

bool dragDouble(const char* label, double& value, double speed = 0.0, double lo = 0.0,
                double hi = 0.0, const char* format = "%.5g") {
  if (speed <= 0.0) speed = std::max(std::abs(value) * 0.005, 1e-4);
  const bool bounded = lo < hi;
  return ImGui::DragScalar(label, ImGuiDataType_Double, &value, static_cast<float>(speed),
                           bounded ? &lo : nullptr, bounded ? &hi : nullptr, format);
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

}  // namespace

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
    changed |= rowWidget(scene::cameraSchema(), "fov", c, displayed_.camera);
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
  if (rowWidget(scene::glyphSchema(), "shape", g, r) && g.dipole == scene::defaultDipole(before))
    g.dipole = scene::defaultDipole(g.shape);  // the shape's own constants, unless set
  rowWidget(scene::glyphSchema(), "texture", g, r);
  rowWidget(scene::glyphSchema(), "size", g, r);
  // The shape's own table: [glyphs.comet], [glyphs.arrow], ...
  switch (g.shape) {
    case scene::GlyphShape::Ellipsoid:
      rowWidget(scene::glyphSchema(), "ellipsoid_ratio", g, r);
      break;
    case scene::GlyphShape::Comet:
      sectionWidgets(scene::cometSchema(), g.comet, r.comet);
      break;
    case scene::GlyphShape::Arrow:
      sectionWidgets(scene::arrowSchema(), g.arrow, r.arrow);
      break;
    case scene::GlyphShape::Triglyph:
      sectionWidgets(scene::triglyphSchema(), g.triglyph, r.triglyph);
      break;
    case scene::GlyphShape::Twig:
      sectionWidgets(scene::twigSchema(), g.twig, r.twig);
      break;
    case scene::GlyphShape::Sphere:
    case scene::GlyphShape::Square:
      break;
  }
  section("visibility");
  for (const std::string_view key : {"scale", "scale_factor", "scale_by", "magnitude_max",
                                     "min_scale", "visibility_to", "opacity", "zero_vectors"})
    rowWidget(scene::glyphSchema(), key, g, r);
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
    sectionWidgets(scene::historySchema(), g.history, r.history);
  } else if (g.scale == scene::ScaleMapping::OrientationDifference) {
    sectionWidgets(scene::orientationDifferenceSchema(), g.orientationDifference,
                   r.orientationDifference);
  }
  section("placement");
  rowWidget(scene::glyphSchema(), "jitter", g, r);
  section("texture");
  if (g.texture == scene::Texture::Dipole) {
    sectionWidgets(scene::dipoleSchema(), g.dipole, r.dipole);
  } else if (g.texture == scene::Texture::Cross) {
    sectionWidgets(scene::crossSchema(), g.cross, r.cross);
  } else if (g.texture == scene::Texture::Rings) {
    for (std::size_t i = 0; i < g.rings.intervals.size(); ++i) {
      ImGui::PushID(static_cast<int>(i));
      dragVec2("band", g.rings.intervals[i], 0.005);
      ImGui::PopID();
    }
    sectionWidgets(scene::ringSchema(), g.rings, r.rings);
  }
}

void Window::colourPanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("Colour", ImGuiTreeNodeFlags_DefaultOpen)) return;
  scene::GlyphSettings& g = s.glyphs;
  const scene::GlyphSettings& r = displayed_.glyphs;
  rowWidget(scene::glyphSchema(), "color", g, r);
  if (g.color) return;
  for (const std::string_view key :
       {"colormap", "color_by", "color_range", "auto_range", "color_jitter"})
    rowWidget(scene::glyphSchema(), key, g, r);
}

void Window::haloPanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("Halos")) return;
  sectionWidgets(scene::haloSchema(), s.glyphs.halo, displayed_.glyphs.halo);
}

void Window::lightingPanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("Lighting", ImGuiTreeNodeFlags_DefaultOpen)) return;
  scene::LightingSettings& l = s.lighting;
  const scene::LightingSettings& r = displayed_.lighting;
  sectionWidgets(scene::lightingSchema(), l, r);
  sectionWidgets(scene::lightSchema(), l.light, r.light);
  section("ambient occlusion");
  sectionWidgets(scene::aoSchema(), l.ao, r.ao);
  const auto cue = [](const char* name, scene::DepthCueSettings& c,
                      const scene::DepthCueSettings& resolved) {
    ImGui::PushID(name);
    ImGui::TextUnformatted(name);
    sectionWidgets(scene::depthCueSchema(std::string("lighting.") + name), c, resolved,
                   c.enabled ? std::initializer_list<std::string_view>{}
                             : std::initializer_list<std::string_view>{"start", "end", "minimum"});
    ImGui::PopID();
  };
  section("depth cues");
  cue("fog", l.fog, r.fog);
  cue("attenuation", l.attenuation, r.attenuation);
}

void Window::ssaoPanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("SSAO (preview)")) return;
  scene::SsaoSettings& a = s.preview.ssao;
  // The resolved defaults of the radius and the planes come from the view, not the file.
  scene::SsaoSettings r = displayed_.preview.ssao;
  if (!r.radius) r.radius = displayed_.lighting.ao.distance;
  if (!r.bias && r.radius) r.bias = scene::kSsaoBiasPerRadius * *r.radius;
  if (!r.nearPlane) r.nearPlane = renderer_->view().nearPlane;
  if (!r.farPlane) r.farPlane = renderer_->view().farPlane;
  // Each method's own keys (scene/scene.h, SsaoSettings).
  if (a.method == scene::SsaoMethod::Hemisphere)
    sectionWidgets(scene::ssaoSchema(), a, r,
                   {"blur_radius", "exaggeration", "noise", "near", "far"});
  else
    sectionWidgets(scene::ssaoSchema(), a, r, {"bias", "thickness"});
}

void Window::contextPanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("Context")) return;
  scene::ContextSettings& c = s.context;
  bool visibilityChanged = false;
  const auto list = [&](const char* kind, auto& items, std::vector<bool>& hidden,
                        const auto& schema) {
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
      rowWidget(schema, "opacity", items[i], items[i]);
      ImGui::SameLine();
      ImGui::SetNextItemWidth(80.0f);
      rowWidget(schema, "texture", items[i], items[i]);
      ImGui::PopID();
      ImGui::PopID();
    }
  };
  list("isosurface", c.isosurfaces, hiddenIsosurfaces_, scene::isosurfaceSchema());
  list("lattice", c.lattices, hiddenLattices_, scene::latticeSchema());
  list("slice", c.slices, hiddenSlices_, scene::sliceSchema());
  list("plane", c.planes, hiddenPlanes_, scene::planeSchema());
  ImGui::TextUnformatted("box");
  ImGui::PushID("box");
  sectionWidgets(scene::boxSchema(), c.box, displayed_.context.box,
                 c.box.enabled
                     ? std::initializer_list<std::string_view>{}
                     : std::initializer_list<std::string_view>{"radius", "color", "texture"});
  ImGui::PopID();
  ImGui::TextUnformatted("axes");
  ImGui::PushID("axes");
  sectionWidgets(scene::axesSchema(), c.axes, displayed_.context.axes);
  ImGui::PopID();
  if (c.isosurfaces.empty() && c.lattices.empty() && c.slices.empty() && c.planes.empty())
    ImGui::TextDisabled("the scene has no [[context.*]] objects");
  if (visibilityChanged) requestPrepare();
}

void Window::filterPanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("Filters")) return;
  sectionWidgets(scene::filterSchema(), s.filters, displayed_.filters);
}

void Window::dataPanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("Data")) return;
  scene::DataSettings& d = s.data;
  rowWidget(scene::dataSchema(), "time_start", d, displayed_.data);
  rowWidget(scene::dataSchema(), "time_step", d, displayed_.data);
  if (d.source != scene::DataSourceKind::Quake) {
    ImGui::TextDisabled("file source: the files are set in the scene file");
    return;
  }
  sectionWidgets(scene::quakeSchema(), d.quake, displayed_.data.quake);
  rowWidget(scene::basinSchema(), "enabled", d.quake.basin, displayed_.data.quake.basin);
}

void Window::outputPanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("Output")) return;
  scene::OutputSettings& o = s.output;
  for (const std::string_view key :
       {"width", "height", "samples", "filter", "filter_radius", "background", "transparent"})
    rowWidget(scene::outputSchema(), key, o, displayed_.output);
  if (frame_) ImGui::TextDisabled("writes %s", o.file.c_str());
  int scale = previewScale_;
  if (ImGui::Combo("preview resolution", &scale, kPreviewScaleNames,
                   IM_ARRAYSIZE(kPreviewScaleNames))) {
    previewScale_ = scale;
    previewDirty_ = true;
  }
}

}  // namespace gt::preview::ui
