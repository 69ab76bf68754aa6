// Lattice lines: the context wires of thesis §3.1 (Figure 3.1b full lattice, 3.1c kelp
// lattice) that tie every glyph to its grid neighbourhood, so that glyphs moved by an
// exaggerated displacement can still be read against where they came from.
//
// A pure function of the grid's dimensions and one position per grid point (i fastest, the
// layout of scene::GridGeometry): hand it the displaced glyph centres and the lines bend with
// the wave, hand it the undisplaced grid and they are straight. No scene/ or Embree types, so
// the tracer, the GL preview and the tests share it.
//
// What a line is. A lattice line runs along one grid axis through *every* grid point of its
// row or column, one polyline vertex per grid point, so a line follows the displaced glyphs
// exactly ("lines follow the displaced glyph positions": a straight segment between sampled
// nodes would cut through the wave and leave the glyphs between them floating off the wire).
// The density parameter chooses which rows/columns carry a line, never the vertex spacing
// along one:
//   - full lattice: for each axis a with dim(a) >= 2, one line along a at every combination
//     of sampled indices of the two other axes (Figure 3.1b, "a grid where neighboring glyphs
//     are interconnected by lines");
//   - kelp lattice: only the lines along the vertical axis, at every combination of sampled
//     indices of the two horizontal axes ("the connecting lines are perpendicular to the
//     ground surface", Figure 3.1c "kelp-like vertical lines"). The thesis never names the
//     axis; glyphtrace scenes are x east, y north, z up (docs/data-sources.md), so the default
//     is z. Whether the ground is the z = 0 or the z = max face does not matter: a kelp line
//     spans the whole column either way, and its vertices run from index 0 upwards.
//
// Sampling (thesis §3.1). Per axis,
//     samples(axis) = max(floor(density * dim(axis) / max(dims)), 2)
// exactly as the thesis ("samples each axis proportionally compared to the largest axis",
// "a minimum of two sampling points per dimension that would construct a bounding box"), then
// clamped to dim(axis): an axis cannot carry more distinct lines than it has grid points, and
// an axis with a single grid point has a single sample (and no lines along it). The thesis
// spaces the samples by resolution = dim / samples, which read as index floor(k * resolution)
// would never reach the last face (dim 24, 2 samples: indices 0 and 12), contradicting its own
// "bounding box". The samples are therefore spread equally over [0, dim - 1] with both faces
// included:
//     index(k) = round(k * (dim - 1) / (samples - 1)),   k = 0 .. samples - 1,
// rounding halves up, in exact integer arithmetic. Their spacing, (dim - 1) / (samples - 1)
// grid intervals, is the thesis's "equally sized samples" measured between the first and the
// last grid point; the indices are distinct and increasing whenever samples <= dim.
//
// Holes. A segment touching a non-finite position (NaN or Inf: a point the data has no value
// for) is skipped, which splits its line into separate polylines; a vertex no finite segment
// uses is not emitted. Every emitted vertex is therefore finite.
//
// Output, ready for Embree's RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE: `vertices` is the vertex
// buffer (the tracer appends the radius), `segmentStarts` the RTC_FORMAT_UINT index buffer (the
// first vertex of each two-vertex segment). The vertices of one polyline are contiguous, so
// segment s of a polyline has a left neighbour iff it is not the polyline's first segment and a
// right neighbour iff it is not its last (what RTC_CURVE_FLAG_NEIGHBOR_LEFT/RIGHT want).
// `gridIndex` names each vertex's source grid point, for colouring or texturing the wire by
// the data.
//
// Order is deterministic: lines along x, then y, then z; within an axis, the slower of the two
// other axes' samples outer, the faster inner; along a line, increasing grid index.
//
// Parameters (the scene's [[context.lattice]] table, one per lattice):
//
// | key       | type   | default           | allowed                | meaning                     |
// | --------- | ------ | ----------------- | ---------------------- | --------------------------- |
// | `kind`    | enum   | `"kelp"`          | `"kelp"`, `"full"`     | Figure 3.1c or 3.1b.        |
// | `density` | number | `12`              | finite, `> 0`          | §3.1 `density`: lines       |
// |           |        |                   |                        | across the longest axis;    |
// |           |        |                   |                        | huge values clamp to every  |
// |           |        |                   |                        | grid point.                 |
// | `axis`    | enum   | `"z"`             | `"x"`, `"y"`, `"z"`    | Kelp lines' vertical axis.  |
// | `radius`  | number | `0.05`            | `> 0`                  | Wire radius, fraction of    |
// |           |        |                   |                        | the glyph size (tracer).    |
// | `color`   | vec3   | `[0.2, 0.5, 0.3]` | each in `[0, 1]`       | Wire colour (tracer).       |
// | `texture` | enum   | `"diffuse"`       | the glyph textures     | Wire shading (tracer).      |
//
// The thesis gives no default density; 12 lines across the longest axis keeps the wires sparse
// next to glyphs, which is the clutter trade-off §3.1 describes. `radius`, `color` and
// `texture` are the renderer's business and do not reach this module.
//
//   [[context.lattice]]
//   kind = "kelp"
//   density = 12
//   radius = 0.05
//   color = [0.2, 0.5, 0.3]
//   texture = "diffuse"
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "geometry/glyph_kinds.h"

namespace gt::geometry {

struct LatticeOptions {
  LatticeKind kind = LatticeKind::Kelp;
  // Thesis §3.1 `density`: lines across the longest axis. Finite and > 0, else
  // std::invalid_argument; anything at or above max(dims) means every grid point.
  double density = 12.0;
  // 0 = x, 1 = y, 2 = z: the axis kelp lines run along (Full ignores it, but it is still
  // checked, so a typo never hides until someone switches the kind).
  int verticalAxis = 2;
};

// One polyline: `vertexCount` (>= 2) consecutive entries of LatticeLines::vertices from
// `firstVertex`, running along grid axis `axis` (0 = x, 1 = y, 2 = z).
struct LatticePolyline {
  std::uint32_t firstVertex = 0;
  std::uint32_t vertexCount = 0;
  int axis = 0;

  bool operator==(const LatticePolyline&) const = default;
};

struct LatticeLines {
  std::vector<glm::vec3> vertices;           // the positions given, copied bit for bit
  std::vector<std::uint32_t> gridIndex;      // per vertex: linear grid index, i fastest
  std::vector<std::uint32_t> segmentStarts;  // per segment: its first vertex; it ends at +1
  std::vector<LatticePolyline> polylines;    // the runs of vertices, in output order

  bool operator==(const LatticeLines&) const = default;
};

// samples(axis) of thesis §3.1 for an axis of `dim` grid points when the longest axis has
// `maxDim`, clamped to [1, dim]. Throws std::invalid_argument unless 1 <= dim <= maxDim and
// density is finite and > 0.
int latticeSamples(int dim, int maxDim, double density);

// The grid indices along an axis of `dim` points that carry lattice lines: round(k * (dim - 1)
// / (samples - 1)), halves up, both faces included; a single sample is {0}. Throws
// std::invalid_argument unless 1 <= samples <= dim.
std::vector<int> latticeSampleIndices(int dim, int samples);

// The lattice of `options.kind` over a dims.x × dims.y × dims.z grid whose point (i, j, k) sits
// at positions[i + dims.x * (j + dims.y * k)]. Throws std::invalid_argument when a dimension is
// < 1, positions.size() is not their product, or an option is out of range; std::length_error
// when grid or lattice vertices would outgrow the 32-bit indices.
LatticeLines buildLattice(glm::ivec3 dims, std::span<const glm::vec3> positions,
                          const LatticeOptions& options);

}  // namespace gt::geometry
