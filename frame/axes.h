// [context.axes]: tick marks, an optional grid and their labels for the data's bounding box,
// chosen afresh for each frame's camera, as ParaView's Data Axes Grid and VTK's cube axes do.
//
// The rule (the "outer edges" of vtkCubeAxesActor, decided in 3-D):
//   - A box face is front-facing when the eye is strictly on its outer side (perspective), or
//     when the viewing direction points into it (orthographic: forward · n < 0).
//   - An edge parallel to axis a lies on the silhouette when exactly one of its two faces is
//     front-facing. Of the (up to four) silhouette edges parallel to a, the axis takes the one
//     whose midpoint is nearest the viewer (the eye's distance; the depth along the viewing
//     direction for orthographic views); a tie goes to the first in the order (lo, lo), (hi, lo),
//     (lo, hi), (hi, hi) of the two other coordinates. An axis with no silhouette edge (seen end
//     on, or the eye inside the box) or with no extent gets no ticks and no labels.
//   - Ticks sit at niceTicks' 1-2-5 multiples of the scaled range (world × scale) inside the
//     box, and point outwards along the normal of the edge's face that is not front-facing: they
//     lie in the visible face's plane, sticking out of the box.
//   - grid = true: on each face that faces away (its opposite face front-facing: the three far
//     walls of a box seen from outside its slabs), lines through the ticks of the face's two
//     axes, spanning the face.
// Ticks and grid lines are tubes (ContextObject::Kind::Tubes), traced like the box: they take
// AO, shadows and occlusion. The labels are data (annotate::AxisLabel) for any projection, drawn
// over the render by annotate/axis_labels.h: each tick's value at its projected tick point,
// pushed off along the screen-space normal of the projected edge that points away from the
// projected box centre, by the projected tick plus half an em; the title ("x (km)") beyond the
// value labels at the edge's midpoint.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "annotate/axis_labels.h"
#include "frame/context.h"
#include "scene/scene.h"
#include "scene/vector_field.h"

namespace gt::frame {

// Where the camera looks from: what the edge choice needs of it.
struct AxesView {
  glm::dvec3 eye{0.0};
  glm::dvec3 forward{0.0, 0.0, -1.0};  // unit
  bool orthographic = false;
};
AxesView axesViewOf(const scene::CameraSettings& resolvedCamera);

struct AxisTicks {
  int axis = 0;
  bool shown = false;     // false: no silhouette edge, or no extent
  glm::dvec3 start{0.0};  // the chosen edge, from its lo to its hi end along `axis`
  glm::dvec3 end{0.0};
  glm::dvec3 outward{0.0};  // unit: the way its ticks point
  // World coordinates along `axis`: filled whenever the axis has extent, shown or not (the grid
  // on the walls it spans needs them).
  std::vector<double> ticks;
  std::vector<std::string> labels;  // as drawn (U+2212), one per tick
  std::string title;                // "x (10⁻³ km)": the title, units and shared power of ten

  glm::dvec3 tickPoint(std::size_t i) const;  // the tick's foot on the edge
};

struct AxesLayout {
  glm::dvec3 lo{0.0}, hi{0.0};
  double tickLength = 0.0;  // world units
  std::array<AxisTicks, 3> axes;
  // For each axis a, the side (−1 lo, +1 hi) of the far wall perpendicular to a; 0: none.
  std::array<int, 3> farWall{0, 0, 0};
};

// Whether the face of `axis` at side (−1 lo, +1 hi) faces the viewer (see above).
bool frontFacing(const glm::dvec3& lo, const glm::dvec3& hi, int axis, int side,
                 const AxesView& view);

// The layout of `settings` for the box [lo, hi] seen from `view`. Throws nothing; a box with a
// non-finite corner gives no shown axis.
AxesLayout layoutAxes(const glm::dvec3& lo, const glm::dvec3& hi, const AxesView& view,
                      const scene::AxesSettings& settings);

// The bounding box of the data as [context.box] draws it: the grid's, or the finite points'.
// nullopt when there is no finite point.
std::optional<std::array<glm::dvec3, 2>> dataBounds(const scene::VectorField& data);

// The layout for a resolved scene's camera over its data; nullopt when the axes are off or the
// data have no bounds.
std::optional<AxesLayout> axesLayoutFor(const scene::Scene& resolved,
                                        const scene::VectorField& data);

// The tick tubes (label "context.axes") and, with grid, the grid tubes ("context.axes.grid").
std::vector<ContextObject> axesObjects(const AxesLayout& layout,
                                       const scene::AxesSettings& settings, double glyphSize);

// Image pixel of a world point, or nothing behind the camera.
using Projector = std::function<std::optional<glm::dvec2>(const glm::dvec3&)>;

// The labels of the shown axes for a projection; `fontPixels` sizes the title's offset. An axis
// whose edge ends project behind the camera or onto under a pixel gets no labels.
std::vector<annotate::AxisLabel> axisLabels(const AxesLayout& layout, const Projector& project,
                                            double fontPixels);

// font_size in pixels at the output's resolution (the parser has made sure a physical unit
// comes with output.dpi), at least one pixel.
int axisFontPixels(const scene::Scene& resolved);

}  // namespace gt::frame
