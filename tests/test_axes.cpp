// [context.axes]: the edge choice against the projected outline of the box, the 1-2-5 ticks,
// the tick and grid tubes as Embree sees them, the labels' placement against the tracer's own
// projection, and the render with axes on and off.
#include <gtest/gtest.h>

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "annotate/axis_labels.h"
#include "frame/axes.h"
#include "frame/prepared_frame.h"
#include "scene/scene_parser.h"
#include "tracer/axis_labels.h"
#include "tracer/camera.h"
#include "tracer/embree_scene.h"
#include "tracer/film.h"
#include "tracer/pipeline.h"

namespace gt {
namespace {

namespace fs = std::filesystem;

const glm::dvec3 kLo(0.0, 0.0, 0.0);
const glm::dvec3 kHi(2000.0, 1500.0, 1000.0);
constexpr int kWidth = 400;
constexpr int kHeight = 300;

scene::CameraSettings cameraAt(const glm::dvec3& eye, bool orthographic) {
  scene::CameraSettings c;
  c.projection = orthographic ? scene::Projection::Orthographic : scene::Projection::Perspective;
  c.position = eye;
  c.lookAt = 0.5 * (kLo + kHi);
  c.viewHeight = 4000.0;
  return c;
}

glm::dvec3 corner(int c) {
  return {c & 1 ? kHi.x : kLo.x, c & 2 ? kHi.y : kLo.y, c & 4 ? kHi.z : kLo.z};
}

int cornerOf(const glm::dvec3& p) {
  int c = 0;
  for (int a = 0; a < 3; ++a)
    if (p[a] == kHi[a]) c |= 1 << a;
  return c;
}

double cross2(glm::dvec2 o, glm::dvec2 a, glm::dvec2 b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// The corners on the convex hull of the 8 projected corners, in order (Andrew's monotone
// chain): the box's outline on the image, computed from the pixels alone.
std::vector<int> outline(const tracer::Camera& camera) {
  std::vector<std::pair<glm::dvec2, int>> points;
  for (int c = 0; c < 8; ++c)
    points.emplace_back(glm::dvec2(*camera.project(glm::vec3(corner(c)))), c);
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
    return a.first.x < b.first.x || (a.first.x == b.first.x && a.first.y < b.first.y);
  });
  std::vector<std::pair<glm::dvec2, int>> hull(16);
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && cross2(hull[k - 2].first, hull[k - 1].first, points[i].first) <= 0) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross2(hull[k - 2].first, hull[k - 1].first, points[i - 1].first) <= 0) --k;
    hull[k++] = points[i - 1];
  }
  std::vector<int> out;
  for (std::size_t i = 0; i + 1 < k; ++i) out.push_back(hull[i].second);
  return out;
}

bool onOutline(const std::vector<int>& hull, int a, int b) {
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const int p = hull[i];
    const int q = hull[(i + 1) % hull.size()];
    if ((p == a && q == b) || (p == b && q == a)) return true;
  }
  return false;
}

frame::Projector projectorOf(const tracer::Camera& camera) {
  return [&camera](const glm::dvec3& p) -> std::optional<glm::dvec2> {
    const auto q = camera.project(glm::vec3(p));
    if (!q) return std::nullopt;
    return glm::dvec2(*q);
  };
}

std::vector<glm::dvec3> randomEyes(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<glm::dvec3> eyes;
  while (static_cast<int>(eyes.size()) < count) {
    glm::dvec3 d(n(rng), n(rng), n(rng));
    if (glm::length(d) < 1e-3 || std::abs(glm::normalize(d).z) > 0.95) continue;  // up = z
    eyes.push_back(0.5 * (kLo + kHi) + 9000.0 * glm::normalize(d));
  }
  return eyes;
}

// ------------------------------------------------------------------ which edges

TEST(AxesEdges, EachAxisTakesTheNearestEdgeOfTheProjectedOutline) {
  const scene::AxesSettings settings;
  int shownAxes = 0;
  for (const bool orthographic : {false, true}) {
    for (const glm::dvec3& eye : randomEyes(60, orthographic ? 7u : 3u)) {
      const scene::CameraSettings cs = cameraAt(eye, orthographic);
      const tracer::Camera camera(cs, kWidth, kHeight);
      const frame::AxesView view = frame::axesViewOf(cs);
      const frame::AxesLayout layout = frame::layoutAxes(kLo, kHi, view, settings);
      const std::vector<int> hull = outline(camera);
      for (const frame::AxisTicks& t : layout.axes) {
        // The edges parallel to this axis that lie on the outline, by the pixels.
        std::vector<std::pair<int, int>> silhouette;
        for (int c = 0; c < 8; ++c)
          if ((c & (1 << t.axis)) == 0 && onOutline(hull, c, c | (1 << t.axis)))
            silhouette.emplace_back(c, c | (1 << t.axis));
        // A generic camera sees two edges of each direction on the outline, or none when it
        // looks along that direction from within two of the box's slabs.
        if (silhouette.empty()) {
          EXPECT_FALSE(t.shown) << "axis " << t.axis;
          continue;
        }
        ASSERT_EQ(silhouette.size(), 2u) << "axis " << t.axis;
        ASSERT_TRUE(t.shown) << "axis " << t.axis;
        ++shownAxes;
        const int a = cornerOf(t.start);
        const int b = cornerOf(t.end);
        EXPECT_TRUE(onOutline(hull, a, b)) << "axis " << t.axis << " edge " << a << "-" << b;
        const auto distance = [&](int p, int q) {
          const glm::dvec3 mid = 0.5 * (corner(p) + corner(q));
          return orthographic ? glm::dot(view.forward, mid) : glm::length(mid - eye);
        };
        for (const auto& [p, q] : silhouette) EXPECT_LE(distance(a, b), distance(p, q) + 1e-9);
        // Ticks point out of the box, perpendicular to the edge.
        EXPECT_EQ(glm::dot(t.outward, t.end - t.start), 0.0);
        const glm::dvec3 tip = 0.5 * (t.start + t.end) + t.outward;
        bool outside = false;
        for (int k = 0; k < 3; ++k) outside = outside || tip[k] < kLo[k] || tip[k] > kHi[k];
        EXPECT_TRUE(outside);
      }
    }
  }
  EXPECT_GE(shownAxes, 2 * 60 * 3 - 12);  // a few cameras look along an axis
}

TEST(AxesEdges, MovingTheCameraToTheOppositeSideMovesTheEdges) {
  const scene::AxesSettings settings;
  for (const bool orthographic : {false, true}) {
    const frame::AxesLayout south = frame::layoutAxes(
        kLo, kHi, frame::axesViewOf(cameraAt({800.0, -8000.0, 3000.0}, orthographic)), settings);
    const frame::AxesLayout north = frame::layoutAxes(
        kLo, kHi, frame::axesViewOf(cameraAt({800.0, 9500.0, 3000.0}, orthographic)), settings);
    // Seen from the south (and above), x runs along the near bottom edge, y = lo; from the
    // north along y = hi. The vertical edge, too, is the near one.
    ASSERT_TRUE(south.axes[0].shown && north.axes[0].shown);
    EXPECT_EQ(south.axes[0].start.y, kLo.y);
    EXPECT_EQ(north.axes[0].start.y, kHi.y);
    EXPECT_EQ(south.axes[0].start.z, kLo.z);
    EXPECT_EQ(north.axes[0].start.z, kLo.z);
    ASSERT_TRUE(south.axes[2].shown && north.axes[2].shown);
    EXPECT_EQ(south.axes[2].start.y, kLo.y);
    EXPECT_EQ(north.axes[2].start.y, kHi.y);
    // The far walls swap with the camera: y's far wall is the north face, then the south face.
    EXPECT_EQ(south.farWall[1], 1);
    EXPECT_EQ(north.farWall[1], -1);
    EXPECT_EQ(south.farWall[2], -1);  // from above: the floor
  }
}

TEST(AxesEdges, AnAxisSeenEndOnOrFromInsideHasNoTicks) {
  const scene::AxesSettings settings;
  // Straight down on an orthographic camera: z is seen end on.
  frame::AxesView down{{1000.0, 750.0, 9000.0}, {0.0, 0.0, -1.0}, true};
  frame::AxesLayout layout = frame::layoutAxes(kLo, kHi, down, settings);
  EXPECT_TRUE(layout.axes[0].shown);
  EXPECT_TRUE(layout.axes[1].shown);
  EXPECT_FALSE(layout.axes[2].shown);
  // From inside the box, no face is in front.
  const frame::AxesView inside{{1000.0, 750.0, 500.0}, {1.0, 0.0, 0.0}, false};
  layout = frame::layoutAxes(kLo, kHi, inside, settings);
  for (const frame::AxisTicks& t : layout.axes) EXPECT_FALSE(t.shown);
  // A flat box (one grid plane) has no z axis.
  layout =
      frame::layoutAxes(kLo, {2000.0, 1500.0, 0.0},
                        frame::axesViewOf(cameraAt({-3000.0, -4000.0, 5000.0}, false)), settings);
  EXPECT_TRUE(layout.axes[0].shown);
  EXPECT_TRUE(layout.axes[1].shown);
  EXPECT_FALSE(layout.axes[2].shown);
  EXPECT_TRUE(layout.axes[2].ticks.empty());
}

// ------------------------------------------------------------------ tick values

TEST(AxesTicks, AreOneTwoFiveMultiplesInsideTheBox) {
  const frame::AxesView view = frame::axesViewOf(cameraAt({-3000.0, -4000.0, 5000.0}, false));
  struct Case {
    glm::dvec3 lo, hi;
    double scale;
    int count;
  };
  for (const Case& c : {Case{kLo, kHi, 1.0, 5}, Case{kLo, kHi, 0.001, 5},
                        Case{{-37.0, 0.013, 1e5}, {412.0, 0.0171, 1.7e5}, 1.0, 7},
                        Case{{-1.0, -1.0, -1.0}, {1.0, 1.0, 1.0}, 1000.0, 3}}) {
    scene::AxesSettings settings;
    settings.scale = c.scale;
    settings.tickCount = c.count;
    const frame::AxesLayout layout = frame::layoutAxes(c.lo, c.hi, view, settings);
    for (const frame::AxisTicks& t : layout.axes) {
      ASSERT_GE(t.ticks.size(), 2u) << "axis " << t.axis;
      ASSERT_EQ(t.labels.size(), t.ticks.size());
      const double step = (t.ticks[1] - t.ticks[0]) * c.scale;
      const double decade = std::pow(10.0, std::floor(std::log10(step) + 1e-9));
      const double mantissa = step / decade;
      EXPECT_TRUE(std::abs(mantissa - 1.0) < 1e-9 || std::abs(mantissa - 2.0) < 1e-9 ||
                  std::abs(mantissa - 5.0) < 1e-9)
          << "step " << step;
      for (std::size_t i = 0; i < t.ticks.size(); ++i) {
        EXPECT_GE(t.ticks[i], c.lo[t.axis]);
        EXPECT_LE(t.ticks[i], c.hi[t.axis]);
        const double multiple = t.ticks[i] * c.scale / step;
        EXPECT_NEAR(multiple, std::round(multiple), 1e-6) << t.ticks[i];
        if (i > 0) EXPECT_NEAR((t.ticks[i] - t.ticks[i - 1]) * c.scale, step, 1e-9 * step);
      }
      // Ticks of a whole step short of either end would have fitted: none is left out.
      EXPECT_LT(t.ticks.front() * c.scale - step, c.lo[t.axis] * c.scale + 1e-9 * step);
      EXPECT_GT(t.ticks.back() * c.scale + step, c.hi[t.axis] * c.scale - 1e-9 * step);
    }
  }
}

TEST(AxesTicks, TitlesCarryUnitsAndLabelsTheScaledValues) {
  scene::AxesSettings settings;
  settings.xTitle = "east";
  settings.xUnits = "km";
  settings.scale = 0.001;
  const frame::AxesLayout layout = frame::layoutAxes(
      kLo, kHi, frame::axesViewOf(cameraAt({-3000.0, -4000.0, 5000.0}, false)), settings);
  EXPECT_EQ(layout.axes[0].title, "east (km)");
  EXPECT_EQ(layout.axes[1].title, "y");
  ASSERT_FALSE(layout.axes[0].ticks.empty());
  EXPECT_EQ(layout.axes[0].labels.front(), "0");
  EXPECT_EQ(layout.axes[0].labels.back(), "2");
  EXPECT_EQ(layout.axes[0].ticks.back(), 2000.0);
}

// ------------------------------------------------------------------ the tubes

TEST(AxesGeometry, ARayAtATickHitsItAndOneBetweenTicksMisses) {
  scene::AxesSettings settings;
  settings.grid = true;
  settings.tickLength = 0.05;
  const frame::AxesLayout layout = frame::layoutAxes(
      kLo, kHi, frame::axesViewOf(cameraAt({800.0, -8000.0, 3000.0}, false)), settings);
  const double glyphSize = 100.0;  // radius 0.05 × 100 = 5 world units
  const std::vector<frame::ContextObject> objects = frame::axesObjects(layout, settings, glyphSize);
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].label, "context.axes");
  EXPECT_EQ(objects[1].label, "context.axes.grid");
  scene::GlyphSet none;
  frame::GlyphGeometryParams params;
  const tracer::EmbreeScene embree(none, params, 1, objects);

  // x's ticks hang down (−z) from the near bottom edge (y = 0, z = 0): a ray along +y through a
  // tick's middle meets it; one halfway between two ticks meets nothing.
  const frame::AxisTicks& x = layout.axes[0];
  ASSERT_EQ(x.outward, glm::dvec3(0.0, 0.0, -1.0));
  ASSERT_GE(x.ticks.size(), 3u);
  const float below = static_cast<float>(-0.5 * layout.tickLength);
  for (std::size_t i = 0; i + 1 < x.ticks.size(); ++i) {
    const float at = static_cast<float>(x.ticks[i]);
    const float between = static_cast<float>(0.5 * (x.ticks[i] + x.ticks[i + 1]));
    const auto hit = embree.intersect({{at, -5000.0f, below}, {0, 1, 0}}, 0.0f, 1e9f);
    ASSERT_TRUE(hit) << "tick " << x.ticks[i];
    EXPECT_EQ(hit->object, 0u);
    EXPECT_NEAR(hit->t, 5000.0f - 5.0f, 0.5f);
    EXPECT_FALSE(embree.intersect({{between, -5000.0f, below}, {0, 1, 0}}, 0.0f, 1e9f));
  }
  // The grid on the far (north) wall, y = 1500: vertical lines at x's ticks.
  ASSERT_EQ(layout.farWall[1], 1);
  const float midZ = 500.0f;
  const float t1 = static_cast<float>(x.ticks[1]);
  const float gap = static_cast<float>(0.5 * (x.ticks[1] + x.ticks[2]));
  const auto hit = embree.intersect({{t1, 9000.0f, midZ}, {0, -1, 0}}, 0.0f, 1e9f);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->object, 1u);
  EXPECT_NEAR(hit->t, 9000.0f - 1500.0f - 2.5f, 0.5f);
  EXPECT_FALSE(embree.intersect({{gap, 9000.0f, midZ}, {0, -1, 0}}, 0.0f, 1e9f));
}

// ------------------------------------------------------------------ labels

TEST(AxesLabels, SitAtTheProjectedTickPushedAwayFromTheBoxCentre) {
  const scene::AxesSettings settings;
  const double font = 14.0;
  for (const bool orthographic : {false, true}) {
    for (const glm::dvec3& eye : randomEyes(25, 11u)) {
      const scene::CameraSettings cs = cameraAt(eye, orthographic);
      const tracer::Camera camera(cs, kWidth, kHeight);
      const frame::AxesLayout layout = frame::layoutAxes(kLo, kHi, frame::axesViewOf(cs), settings);
      const std::vector<annotate::AxisLabel> labels =
          frame::axisLabels(layout, projectorOf(camera), font);
      const glm::dvec2 centre(*camera.project(glm::vec3(0.5 * (kLo + kHi))));
      std::size_t next = 0;
      for (const frame::AxisTicks& t : layout.axes) {
        ASSERT_TRUE(t.shown);
        for (std::size_t i = 0; i < t.ticks.size(); ++i, ++next) {
          ASSERT_LT(next, labels.size());
          const annotate::AxisLabel& l = labels[next];
          EXPECT_FALSE(l.title);
          EXPECT_EQ(l.text, t.labels[i]);
          const glm::dvec2 foot(*camera.project(glm::vec3(t.tickPoint(i))));
          const glm::dvec2 d = l.anchorDirection;
          EXPECT_NEAR(glm::length(d), 1.0, 1e-9);
          // pixel = projection of the tick + k·d, k at least half an em.
          const glm::dvec2 offset = l.pixel - foot;
          EXPECT_NEAR(offset.x * d.y - offset.y * d.x, 0.0, 1e-3);
          EXPECT_GE(glm::dot(offset, d), 0.5 * font - 1e-9);
          // d points away from the projected box centre, across the projected edge.
          EXPECT_GT(glm::dot(d, foot - centre), 0.0);
          const glm::dvec2 edge(*camera.project(glm::vec3(t.end)) -
                                *camera.project(glm::vec3(t.start)));
          EXPECT_NEAR(glm::dot(d, glm::normalize(edge)), 0.0, 1e-6);
        }
        ASSERT_LT(next, labels.size());
        EXPECT_TRUE(labels[next].title);
        EXPECT_EQ(labels[next].text, t.title);
        ++next;
      }
      EXPECT_EQ(next, labels.size());
    }
  }
}

// The ink box of one label drawn alone, in image pixels (x0, y0, x1, y1), from its alpha.
glm::dvec4 inkOf(const annotate::AxisLabel& label, const annotate::AxisLabelStyle& style) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, kWidth, kHeight);
  cairo_t* cr = cairo_create(surface);
  annotate::drawAxisLabels(cr, {label}, style);
  cairo_destroy(cr);
  cairo_surface_flush(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  glm::dvec4 box(1e9, 1e9, -1e9, -1e9);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x)
      if ((reinterpret_cast<const std::uint32_t*>(data + y * stride)[x] >> 24) > 0)
        box = {std::min(box.x, double(x)), std::min(box.y, double(y)),
               std::max(box.z, double(x + 1)), std::max(box.w, double(y + 1))};
  cairo_surface_destroy(surface);
  return box;
}

TEST(AxesLabels, InkTouchesTheAnchorFromTheSideItsDirectionNames) {
  annotate::AxisLabelStyle style;
  style.fontPixels = 20;
  const glm::dvec2 anchor(200.0, 150.0);
  for (const glm::dvec2 d : {glm::dvec2(1, 0), glm::dvec2(-1, 0), glm::dvec2(0, 1),
                             glm::dvec2(0, -1), glm::normalize(glm::dvec2(1, 1))}) {
    const glm::dvec4 ink = inkOf({"1500", anchor, d, false}, style);
    ASSERT_LT(ink.x, ink.z);
    const glm::dvec2 mid(0.5 * (ink.x + ink.z), 0.5 * (ink.y + ink.w));
    // The box's centre lies along d from the anchor, and the box lies beyond the line through
    // the anchor across d, touching it: its nearest corner along d is on that line.
    const glm::dvec2 toMid = mid - anchor;
    EXPECT_GT(glm::dot(toMid, d), 0.0);
    EXPECT_NEAR(toMid.x * d.y - toMid.y * d.x, 0.0, 1.5);
    double nearest = 1e9;
    for (const glm::dvec2 c : {glm::dvec2(ink.x, ink.y), glm::dvec2(ink.z, ink.y),
                               glm::dvec2(ink.x, ink.w), glm::dvec2(ink.z, ink.w)})
      nearest = std::min(nearest, glm::dot(c - anchor, d));
    EXPECT_NEAR(nearest, 0.0, 1.5) << "direction " << d.x << ", " << d.y;
  }
}

// ------------------------------------------------------------------ in the render

scene::Scene smallBasin(bool axes) {
  scene::Scene s = scene::loadScene(fs::path(GT_EXAMPLES_DIR) / "basin.toml");
  s.output.width = 320;
  s.output.height = 180;
  s.output.samples = 2;
  s.output.filter = scene::PixelFilter::Box;
  s.output.filterRadius = 0.5;
  s.lighting.ao.samples = 0;
  s.lighting.light.shadows = false;
  s.colorbar.enabled = false;
  s.context.axes.enabled = axes;
  s.context.axes.radius = 0.6;
  s.context.axes.tickLength = 0.03;
  s.context.axes.fontSize = 10.0;
  s.context.axes.xUnits = "m";
  return s;
}

struct Image {
  std::vector<glm::vec4> rgba;
  const glm::vec4& at(int x, int y) const { return rgba[static_cast<std::size_t>(y * 320 + x)]; }
};

Image filmOf(const tracer::ImageFilm& film) {
  Image out;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) out.rgba.push_back(film.at(x, y).rgba);
  return out;
}

// The traced image alone (no overlay), and with the overlays.
std::pair<Image, Image> render(const frame::PreparedFrame& frame) {
  tracer::RenderControl control;
  control.threads = 2;
  tracer::FrameRenderer parts(frame, control);
  tracer::ImageFilm traced(frame.resolved.output.width, frame.resolved.output.height);
  parts.renderer().render(traced);
  tracer::ImageFilm overlaid(frame.resolved.output.width, frame.resolved.output.height);
  parts.renderer().render(parts.sinkFor(overlaid));
  return {filmOf(traced), filmOf(overlaid)};
}

bool differs(const glm::vec4& a, const glm::vec4& b) {
  for (int c = 0; c < 4; ++c)
    if (std::abs(a[c] - b[c]) > 1.0f / 255.0f) return true;
  return false;
}

double distanceToSegment(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 ab = b - a;
  const double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
  return glm::length(p - (a + t * ab));
}

TEST(AxesRender, TicksChangeOnlyPixelsNearTheBoxEdgesAndLabelsInkNearTheirAnchors) {
  const frame::PreparedFrame off = frame::prepareFrame(smallBasin(false));
  const frame::PreparedFrame on = frame::prepareFrame(smallBasin(true));
  ASSERT_EQ(on.context.size(), off.context.size() + 1);
  EXPECT_EQ(std::count_if(on.context.begin(), on.context.end(),
                          [](const frame::ContextObject& o) { return o.label == "context.axes"; }),
            1);
  const auto [plain, plainOverlaid] = render(off);
  const auto [traced, overlaid] = render(on);

  const tracer::Camera camera(on.resolved.camera, 320, 180);
  const auto bounds = frame::dataBounds(*on.data);
  ASSERT_TRUE(bounds);
  const frame::AxesLayout layout = *frame::axesLayoutFor(on.resolved, *on.data);
  // How far a tick reaches from its edge on the image, plus the tube's radius and a pixel.
  double reach = 0.0;
  for (const frame::AxisTicks& t : layout.axes)
    for (std::size_t i = 0; i < t.ticks.size(); ++i) {
      const glm::dvec3 foot = t.tickPoint(i);
      reach = std::max(reach, glm::length(glm::dvec2(*camera.project(glm::vec3(foot))) -
                                          glm::dvec2(*camera.project(
                                              glm::vec3(foot + layout.tickLength * t.outward)))));
    }
  reach += 3.0;
  std::vector<std::pair<glm::dvec2, glm::dvec2>> edges;
  const auto cornerAt = [&](int c) {
    return glm::dvec3(c & 1 ? (*bounds)[1].x : (*bounds)[0].x,
                      c & 2 ? (*bounds)[1].y : (*bounds)[0].y,
                      c & 4 ? (*bounds)[1].z : (*bounds)[0].z);
  };
  for (int a = 0; a < 8; ++a)
    for (int bit = 1; bit < 8; bit <<= 1)
      if ((a & bit) == 0)
        edges.emplace_back(glm::dvec2(*camera.project(glm::vec3(cornerAt(a)))),
                           glm::dvec2(*camera.project(glm::vec3(cornerAt(a | bit)))));
  int changed = 0;
  for (int y = 0; y < 180; ++y)
    for (int x = 0; x < 320; ++x) {
      if (!differs(plain.at(x, y), traced.at(x, y))) continue;
      ++changed;
      double nearest = 1e9;
      for (const auto& [a, b] : edges)
        nearest = std::min(nearest, distanceToSegment({x + 0.5, y + 0.5}, a, b));
      EXPECT_LE(nearest, reach) << "pixel " << x << ", " << y;
    }
  EXPECT_GT(changed, 20);
  // Without axes, the overlay is nothing (no legend here).
  for (std::size_t p = 0; p < plain.rgba.size(); ++p)
    ASSERT_EQ(plain.rgba[p], plainOverlaid.rgba[p]);

  // The labels: ink near each anchor inside the image, and a value label's ink on the side its
  // direction names (a title's neighbourhood holds the value labels, on the other side).
  const std::vector<annotate::AxisLabel> labels = tracer::axisLabelsFor(on);
  ASSERT_FALSE(labels.empty());
  const int font = frame::axisFontPixels(on.resolved);
  EXPECT_EQ(font, 10);
  int checked = 0;
  for (const annotate::AxisLabel& l : labels) {
    if (l.pixel.x < 2 * font || l.pixel.y < 2 * font || l.pixel.x > 320 - 2 * font ||
        l.pixel.y > 180 - 2 * font)
      continue;
    ++checked;
    double nearest = 1e9;
    glm::dvec2 sum(0.0);
    int count = 0;
    for (int y = 0; y < 180; ++y)
      for (int x = 0; x < 320; ++x) {
        if (!differs(traced.at(x, y), overlaid.at(x, y))) continue;
        const glm::dvec2 p(x + 0.5, y + 0.5);
        const double dist = glm::length(p - l.pixel);
        nearest = std::min(nearest, dist);
        if (dist < 0.8 * font) {
          sum += p - l.pixel;
          ++count;
        }
      }
    // A diagonal direction leaves the anchor off a wide box's corner by at most half the
    // difference of its sides (see axis_labels.h): within 0.3 em a character.
    EXPECT_LE(nearest, 0.3 * font * static_cast<double>(l.text.size()) + 2.0) << l.text;
    if (l.title) continue;
    ASSERT_GT(count, 0) << l.text;
    EXPECT_GT(glm::dot(sum / double(count), l.anchorDirection), 0.0) << l.text;
  }
  EXPECT_GE(checked, 4);
  // Each label's raster covers its own ink only: a wall print's labels cost what they cover.
  const annotate::OverlayList overlays = tracer::axisLabelOverlaysFor(on);
  EXPECT_EQ(overlays.size(), labels.size());
  for (const auto& overlay : overlays) {
    const annotate::OverlayRaster r = annotate::rasterizeOverlay(*overlay, 320, 180);
    EXPECT_FALSE(r.empty());  // every label has ink inside the image
    EXPECT_LE(r.rect.height(), 2 * font);
  }
}

// Ticks, grid and labels keep the brief's promise: the same bits for any thread count or tile.
TEST(AxesRender, TheImageIsTheSameForAnyThreadCountAndTileSize) {
  scene::Scene s = smallBasin(true);
  s.context.axes.grid = true;
  const frame::PreparedFrame frame = frame::prepareFrame(s);
  std::vector<glm::vec4> first;
  for (const auto& [threads, tile] : {std::pair{1, 16}, std::pair{2, 7}}) {
    tracer::RenderControl control;
    control.threads = threads;
    control.tileSize = tile;
    const tracer::RenderResult r = tracer::renderFrame(frame, control);
    std::vector<glm::vec4> rgba;
    for (int y = 0; y < 180; ++y)
      for (int x = 0; x < 320; ++x) rgba.push_back(r.film->at(x, y).rgba);
    if (first.empty()) {
      first = rgba;
      continue;
    }
    for (std::size_t p = 0; p < rgba.size(); ++p)
      ASSERT_EQ(std::memcmp(&rgba[p], &first[p], sizeof(glm::vec4)), 0) << "pixel " << p;
  }
}

TEST(AxesScene, PhysicalFontUnitsNeedADpiAndTheKeysRoundTrip) {
  const std::string base = "format = 1\n[data]\nsource = \"quake\"\n[context.axes]\n";
  EXPECT_THROW(scene::parseScene(base + "font_units = \"pt\"\n", "axes.toml"), scene::SceneError);
  const scene::Scene s = scene::parseScene(
      "format = 1\n[output]\ndpi = 300\n[data]\nsource = \"quake\"\n[context.axes]\n"
      "font_units = \"pt\"\nfont_size = 9\nx_units = \"km\"\nscale = 0.001\ngrid = true\n",
      "axes.toml");
  EXPECT_TRUE(s.context.axes.enabled);
  EXPECT_TRUE(s.context.axes.grid);
  EXPECT_EQ(s.context.axes.xUnits, "km");
  EXPECT_EQ(frame::axisFontPixels(s), 38);  // 9 pt at 300 dpi: 37.5 px
  EXPECT_THROW(scene::parseScene(base + "tick_count = 1\n", "axes.toml"), scene::SceneError);
  EXPECT_THROW(scene::parseScene(base + "scale = 0\n", "axes.toml"), scene::SceneError);
}

}  // namespace
}  // namespace gt
