#include "frame/axes.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "annotate/colorbar.h"
#include "annotate/ticks.h"
#include "materials/colormap.h"

namespace gt::frame {
namespace {

// The minus sign U+2212 for every '-' of a tick label, as the legend draws its labels.
std::string drawnLabel(const std::string& label) {
  std::string out;
  for (const char c : label) out += c == '-' ? std::string("\xE2\x88\x92") : std::string(1, c);
  return out;
}

std::size_t codePoints(const std::string& utf8) {
  return static_cast<std::size_t>(
      std::count_if(utf8.begin(), utf8.end(), [](char c) { return (c & 0xC0) != 0x80; }));
}

glm::dvec3 unitAxis(int axis, double sign) {
  glm::dvec3 v(0.0);
  v[axis] = sign;
  return v;
}

void addSegment(geometry::LatticeLines& tubes, const glm::dvec3& a, const glm::dvec3& b) {
  tubes.segmentStarts.push_back(static_cast<std::uint32_t>(tubes.vertices.size()));
  tubes.vertices.emplace_back(a);
  tubes.vertices.emplace_back(b);
  tubes.gridIndex.push_back(0);
  tubes.gridIndex.push_back(0);
}

}  // namespace

AxesView axesViewOf(const scene::CameraSettings& camera) {
  AxesView v;
  v.eye = camera.position.value_or(glm::dvec3(0.0));
  const glm::dvec3 d = camera.lookAt.value_or(glm::dvec3(0.0)) - v.eye;
  if (glm::length(d) > 0.0) v.forward = glm::normalize(d);
  v.orthographic = camera.projection == scene::Projection::Orthographic;
  return v;
}

glm::dvec3 AxisTicks::tickPoint(std::size_t i) const {
  glm::dvec3 p = start;
  p[axis] = ticks.at(i);
  return p;
}

bool frontFacing(const glm::dvec3& lo, const glm::dvec3& hi, int axis, int side,
                 const AxesView& view) {
  if (view.orthographic) return side * view.forward[axis] < 0.0;
  const double plane = side > 0 ? hi[axis] : lo[axis];
  return side * (view.eye[axis] - plane) > 0.0;
}

AxesLayout layoutAxes(const glm::dvec3& lo, const glm::dvec3& hi, const AxesView& view,
                      const scene::AxesSettings& settings) {
  AxesLayout layout;
  layout.lo = lo;
  layout.hi = hi;
  bool finite = true;
  for (int a = 0; a < 3; ++a) finite = finite && std::isfinite(lo[a]) && std::isfinite(hi[a]);
  if (!finite) return layout;
  layout.tickLength = settings.tickLength * glm::length(hi - lo);
  const std::array<const std::string*, 3> titles{&settings.xTitle, &settings.yTitle,
                                                 &settings.zTitle};
  const std::array<const std::string*, 3> units{&settings.xUnits, &settings.yUnits,
                                                &settings.zUnits};
  for (int a = 0; a < 3; ++a) {
    AxisTicks& t = layout.axes[static_cast<std::size_t>(a)];
    t.axis = a;
    if (frontFacing(lo, hi, a, -1, view)) layout.farWall[static_cast<std::size_t>(a)] = 1;
    if (frontFacing(lo, hi, a, 1, view)) layout.farWall[static_cast<std::size_t>(a)] = -1;
    if (!(hi[a] > lo[a])) continue;
    // Ticks in the scaled units the labels show; back to world coordinates, kept in the box
    // (v / scale may round a hair past an end that v was exactly on).
    const std::vector<double> scaled =
        annotate::niceTicks(lo[a] * settings.scale, hi[a] * settings.scale, settings.tickCount);
    const annotate::TickLabels labels = annotate::formatTicks(scaled, "auto");
    for (std::size_t i = 0; i < scaled.size(); ++i) {
      t.ticks.push_back(std::clamp(scaled[i] / settings.scale, lo[a], hi[a]));
      t.labels.push_back(drawnLabel(labels.labels[i]));
    }
    annotate::ColorbarSpec titleParts;  // the legend's "title (10⁻⁴ units)", one spelling
    titleParts.title = *titles[static_cast<std::size_t>(a)];
    titleParts.units = *units[static_cast<std::size_t>(a)];
    t.title = annotate::colorbarTitle(titleParts, labels.exponent);

    const int b = (a + 1) % 3;
    const int c = (a + 2) % 3;
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 4; ++k) {
      const int sb = (k & 1) != 0 ? 1 : -1;
      const int sc = (k & 2) != 0 ? 1 : -1;
      const bool fb = frontFacing(lo, hi, b, sb, view);
      const bool fc = frontFacing(lo, hi, c, sc, view);
      if (fb == fc) continue;  // both faces seen (inside the outline) or neither (behind)
      glm::dvec3 start;
      start[a] = lo[a];
      start[b] = sb > 0 ? hi[b] : lo[b];
      start[c] = sc > 0 ? hi[c] : lo[c];
      glm::dvec3 end = start;
      end[a] = hi[a];
      const glm::dvec3 mid = 0.5 * (start + end);
      const double distance =
          view.orthographic ? glm::dot(view.forward, mid) : glm::length(mid - view.eye);
      if (!(distance < best)) continue;
      best = distance;
      t.shown = true;
      t.start = start;
      t.end = end;
      // Along the hidden face's normal: in the visible face's plane, out of the box.
      t.outward = fb ? unitAxis(c, sc) : unitAxis(b, sb);
    }
  }
  return layout;
}

std::optional<std::array<glm::dvec3, 2>> dataBounds(const scene::VectorField& data) {
  // In float, as the box has always been built, so its tubes keep their bits.
  glm::vec3 lo(std::numeric_limits<float>::infinity());
  glm::vec3 hi(-std::numeric_limits<float>::infinity());
  if (data.grid) {
    const scene::GridGeometry& g = *data.grid;
    const glm::vec3 upper(g.position(g.dims.x - 1, g.dims.y - 1, g.dims.z - 1));
    lo = glm::min(glm::vec3(g.origin), upper);
    hi = glm::max(glm::vec3(g.origin), upper);
  } else {
    for (const glm::vec3& p : data.positions) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
  }
  if (!(lo.x <= hi.x)) return std::nullopt;
  return std::array<glm::dvec3, 2>{glm::dvec3(lo), glm::dvec3(hi)};
}

std::optional<AxesLayout> axesLayoutFor(const scene::Scene& resolved,
                                        const scene::VectorField& data) {
  if (!resolved.context.axes.enabled) return std::nullopt;
  const auto bounds = dataBounds(data);
  if (!bounds) return std::nullopt;
  return layoutAxes((*bounds)[0], (*bounds)[1], axesViewOf(resolved.camera), resolved.context.axes);
}

std::vector<ContextObject> axesObjects(const AxesLayout& layout,
                                       const scene::AxesSettings& settings, double glyphSize) {
  std::vector<ContextObject> out;
  ContextObject ticks;
  ticks.kind = ContextObject::Kind::Tubes;
  ticks.label = "context.axes";
  ticks.color = materials::srgbToLinear(glm::vec3(settings.color));
  ticks.lit = settings.texture == scene::ContextTexture::Diffuse;
  ticks.radius = static_cast<float>(settings.radius * glyphSize);
  for (const AxisTicks& t : layout.axes) {
    if (!t.shown) continue;
    for (std::size_t i = 0; i < t.ticks.size(); ++i)
      addSegment(ticks.tubes, t.tickPoint(i), t.tickPoint(i) + layout.tickLength * t.outward);
  }
  out.push_back(std::move(ticks));
  if (!settings.grid) return out;
  ContextObject grid;
  grid.kind = ContextObject::Kind::Tubes;
  grid.label = "context.axes.grid";
  grid.color = materials::srgbToLinear(glm::vec3(settings.gridColor));
  grid.lit = ticks.lit;
  grid.radius = static_cast<float>(settings.gridRadius * glyphSize);
  for (int a = 0; a < 3; ++a) {
    const int side = layout.farWall[static_cast<std::size_t>(a)];
    if (side == 0) continue;
    const double wall = side > 0 ? layout.hi[a] : layout.lo[a];
    // On the wall, a line across it at each tick of each of its two axes.
    for (const int along : {(a + 1) % 3, (a + 2) % 3}) {
      const int across = 3 - a - along;
      for (const double tick : layout.axes[static_cast<std::size_t>(along)].ticks) {
        glm::dvec3 p0;
        p0[a] = wall;
        p0[along] = tick;
        p0[across] = layout.lo[across];
        glm::dvec3 p1 = p0;
        p1[across] = layout.hi[across];
        addSegment(grid.tubes, p0, p1);
      }
    }
  }
  out.push_back(std::move(grid));
  return out;
}

std::vector<annotate::AxisLabel> axisLabels(const AxesLayout& layout, const Projector& project,
                                            double fontPixels) {
  std::vector<annotate::AxisLabel> out;
  const std::optional<glm::dvec2> centre = project(0.5 * (layout.lo + layout.hi));
  if (!centre) return out;
  const double gap = 0.5 * fontPixels;
  for (const AxisTicks& t : layout.axes) {
    if (!t.shown) continue;
    const std::optional<glm::dvec2> p0 = project(t.start);
    const std::optional<glm::dvec2> p1 = project(t.end);
    const std::optional<glm::dvec2> pm = project(0.5 * (t.start + t.end));
    if (!p0 || !p1 || !pm || !(glm::length(*p1 - *p0) >= 1.0)) continue;
    const glm::dvec2 e = glm::normalize(*p1 - *p0);
    glm::dvec2 n(-e.y, e.x);
    const double side = glm::dot(n, *pm - *centre);
    if (side < 0.0) n = -n;
    if (std::abs(side) < 1e-9) {
      // The centre on the edge's line (a flat box seen edge-on): the ticks' own way.
      const std::optional<glm::dvec2> tip = project(0.5 * (t.start + t.end) + t.outward);
      if (tip && glm::dot(n, *tip - *pm) < 0.0) n = -n;
    }
    double tickExtent = 0.0;
    std::size_t widest = 0;
    for (std::size_t i = 0; i < t.ticks.size(); ++i) {
      const glm::dvec3 foot = t.tickPoint(i);
      const std::optional<glm::dvec2> base = project(foot);
      if (!base) continue;
      const std::optional<glm::dvec2> tip = project(foot + layout.tickLength * t.outward);
      const double extent = tip ? std::max(0.0, glm::dot(*tip - *base, n)) : 0.0;
      tickExtent = std::max(tickExtent, extent);
      widest = std::max(widest, codePoints(t.labels[i]));
      out.push_back({t.labels[i], *base + (extent + gap) * n, n, false});
    }
    if (t.title.empty()) continue;
    // Beyond the widest value label: about 0.6 em per character across, one em along.
    const double labelDepth =
        std::abs(n.x) * 0.6 * fontPixels * static_cast<double>(widest) + std::abs(n.y) * fontPixels;
    out.push_back({t.title, *pm + (tickExtent + 2.0 * gap + labelDepth) * n, n, true});
  }
  return out;
}

int axisFontPixels(const scene::Scene& resolved) {
  const scene::AxesSettings& a = resolved.context.axes;
  double pixels = a.fontSize;
  if (const std::optional<double> perInch = scene::unitsPerInch(a.fontUnits))
    pixels = a.fontSize / *perInch * resolved.output.dpi.value_or(0.0);
  return std::max(1, static_cast<int>(std::lround(pixels)));
}

}  // namespace gt::frame
