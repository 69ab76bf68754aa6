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
#include "preview/window_internal.h"
#include "scene/scene_enums.h"

namespace gt::preview::ui {
namespace {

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

// A combo box over every value of an enum, named as the scene file spells them (one list:
// scene/scene_enums.h), so the window offers exactly what the parser accepts.
template <class E, std::size_t N>
bool enumCombo(const char* label, E& value, const std::array<scene::EnumName<E>, N>& names) {
  const std::array<const char*, N> items = scene::namesAsCStrings(names);
  int index = static_cast<int>(value);
  if (!ImGui::Combo(label, &index, items.data(), static_cast<int>(N))) return false;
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
  if (enumCombo("shape", g.shape, scene::kShapeNames) && g.dipole == scene::defaultDipole(before))
    g.dipole = scene::defaultDipole(g.shape);  // the shape's own constants, unless set
  enumCombo("texture", g.texture, scene::kTextureNames);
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
      enumCombo("arrow base", g.arrow.base, scene::kArrowBaseNames);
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
  enumCombo("scale mapping", g.scale, scene::kScaleNames);
  dragDouble("scale factor", g.scaleFactor);
  textField("scale by", g.scaleBy);
  helpMarker("magnitude, a component (vx, vy, vz), a derived field or a scalar of the data; Enter");
  optionalDouble("magnitude max", g.magnitudeMax, r.magnitudeMax.value_or(1.0));
  sliderDouble("min scale", g.minScale, 0.0, 1.0);
  enumCombo("visibility to", g.visibilityTo, scene::kVisibilityTargetNames);
  sliderDouble("opacity", g.opacity, 0.0, 1.0);
  enumCombo("zero vectors", g.zeroVectors, scene::kZeroVectorNames);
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
    enumCombo("metric", g.orientationDifference.metric, scene::kOrientationMetricNames);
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
  enumCombo("auto range", g.autoRange, scene::kAutoRangeNames);
  sliderDouble("colour jitter", g.colorJitter.amount, 0.0, 1.0);
}

void Window::haloPanel(scene::Scene& s) {
  if (!ImGui::CollapsingHeader("Halos")) return;
  scene::HaloSettings& h = s.glyphs.halo;
  enumCombo("halo", h.style, scene::kHaloStyleNames);
  dragDouble("halo width", h.width, 0.005, 0.0, 100.0);
  enumCombo("width units", h.units, scene::kHaloUnitNames);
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
  enumCombo("AO mode", l.ao.mode, scene::kAoModeNames);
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
  enumCombo("method", a.method, scene::kSsaoMethodNames);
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
      enumCombo("##texture", items[i].texture, scene::kContextTextureNames);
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
  enumCombo("orientation", s.filters.orientation, scene::kOrientationNames);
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
  enumCombo("source time function", q.stf, scene::kStfNames);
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
  enumCombo("pixel filter", o.filter, scene::kPixelFilterNames);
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

}  // namespace gt::preview::ui
