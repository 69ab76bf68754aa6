// Marching tetrahedra over z-slabs; see marching_tetrahedra.h for the conventions this keeps.
#include "geometry/marching_tetrahedra.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace gt::geometry {
namespace {

// Cube corners are numbered by their offset bits: corner c sits at (c & 1, c >> 1 & 1, c >> 2 & 1).
constexpr int kCubeCorners = 8;
constexpr int kAllInside = (1 << kCubeCorners) - 1;
constexpr int kTetsPerCube = 6;
constexpr int kTetCorners = 4;
constexpr int kTetEdges = 6;
constexpr int kTetCases = 1 << kTetCorners;
constexpr int kMaxPolygonCorners = 4;

// Edges of the Kuhn triangulation run from a corner to a corner whose offset bits are a superset,
// so an edge is its lower sample plus a direction d in 1..7 (the bits added). Directions 1..3 lie
// in the z = const plane and are shared with the cell layer above.
constexpr int kEdgeDirections = 7;
constexpr int kInPlaneDirections = 3;
constexpr int kZBit = 4;

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// Slabs per thread when slabLayers is 0: a few tasks per thread, because slabs cut by
// much surface take longer than empty ones and dynamic scheduling needs spare tasks to balance.
constexpr int kSlabsPerThread = 4;

struct TetPolygon {
  int count = 0;                                // 0, 3 (triangle) or 4 (quad)
  std::array<int, kMaxPolygonCorners> edges{};  // tet edge indices, counter-clockwise from outside
};

struct Tables {
  // Cube corner of each tet corner, per tet; tet corner 0 is cube corner 0, tet corner 3 is 7.
  std::array<std::array<int, kTetCorners>, kTetsPerCube> tetCorner{};
  // Tet edge -> (lower, upper) tet corners.
  std::array<std::array<int, 2>, kTetEdges> edgeCorners{};
  std::array<std::array<TetPolygon, kTetCases>, kTetsPerCube> polygon{};
};

glm::dvec3 cornerPosition(int c) {
  return {c & 1, (c >> 1) & 1, (c >> 2) & 1};
}

// The polygon's orientation is fixed once, on the cube's midpoint geometry: moving its vertices
// along their edges (any t in (0, 1)) never passes a triangle through a tetrahedron corner, so the
// side facing the outside corners stays the same for every field. See the proof in the
// quad-triangulation comment below.
Tables buildTables() {
  Tables tables;
  constexpr std::array<std::array<int, 3>, kTetsPerCube> kAxisOrders{
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  for (int t = 0; t < kTetsPerCube; ++t) {
    const auto& order = kAxisOrders[t];
    const int c1 = 1 << order[0];
    const int c2 = c1 | (1 << order[1]);
    tables.tetCorner[t] = {0, c1, c2, kCubeCorners - 1};
  }
  int e = 0;
  for (int a = 0; a < kTetCorners; ++a) {
    for (int b = a + 1; b < kTetCorners; ++b) tables.edgeCorners[e++] = {a, b};
  }
  auto edgeBetween = [&](int a, int b) {
    for (int i = 0; i < kTetEdges; ++i) {
      const auto& ec = tables.edgeCorners[i];
      if ((ec[0] == a && ec[1] == b) || (ec[0] == b && ec[1] == a)) return i;
    }
    throw std::logic_error("marching tetrahedra: no edge between tet corners");
  };

  for (int t = 0; t < kTetsPerCube; ++t) {
    for (int caseBits = 1; caseBits < kTetCases - 1; ++caseBits) {
      std::array<int, kTetCorners> in{}, out{};
      int nIn = 0, nOut = 0;
      for (int c = 0; c < kTetCorners; ++c) {
        if (caseBits & (1 << c)) {
          in[nIn++] = c;
        } else {
          out[nOut++] = c;
        }
      }
      TetPolygon poly;
      if (nIn == 1 || nOut == 1) {
        const bool loneIn = nIn == 1;
        const int lone = loneIn ? in[0] : out[0];
        const auto& others = loneIn ? out : in;
        poly.count = 3;
        for (int i = 0; i < 3; ++i) poly.edges[i] = edgeBetween(lone, others[i]);
      } else {
        // Consecutive quad edges share a corner, so the four crossings go round the tetrahedron.
        poly.count = 4;
        poly.edges = {edgeBetween(in[0], out[0]), edgeBetween(in[0], out[1]),
                      edgeBetween(in[1], out[1]), edgeBetween(in[1], out[0])};
      }

      auto midpoint = [&](int edge) {
        const auto& ec = tables.edgeCorners[edge];
        return 0.5 * (cornerPosition(tables.tetCorner[t][ec[0]]) +
                      cornerPosition(tables.tetCorner[t][ec[1]]));
      };
      glm::dvec3 normal(0.0);  // Newell's method: exact for the planar midpoint polygons
      for (int i = 0; i < poly.count; ++i) {
        const glm::dvec3 p = midpoint(poly.edges[i]);
        const glm::dvec3 q = midpoint(poly.edges[(i + 1) % poly.count]);
        normal += glm::dvec3((p.y - q.y) * (p.z + q.z), (p.z - q.z) * (p.x + q.x),
                             (p.x - q.x) * (p.y + q.y));
      }
      glm::dvec3 inCentre(0.0), outCentre(0.0);
      for (int i = 0; i < nIn; ++i) inCentre += cornerPosition(tables.tetCorner[t][in[i]]);
      for (int i = 0; i < nOut; ++i) outCentre += cornerPosition(tables.tetCorner[t][out[i]]);
      const glm::dvec3 inToOut = outCentre / double(nOut) - inCentre / double(nIn);
      const double facing = normal.x * inToOut.x + normal.y * inToOut.y + normal.z * inToOut.z;
      if (facing < 0.0) std::reverse(poly.edges.begin(), poly.edges.begin() + poly.count);
      tables.polygon[t][caseBits] = poly;
    }
  }
  return tables;
}

const Tables& tables() {
  static const Tables kTables = buildTables();
  return kTables;
}

// A vertex on a z = const plane edge (direction 1..3), by its key within the plane, and the
// slab-local index it got.
struct PlaneEntry {
  std::uint64_t key;
  std::uint32_t local;
};

struct SlabResult {
  std::vector<glm::vec3> vertices;
  std::vector<glm::uvec3> triangles;
  std::vector<PlaneEntry> bottom;  // vertices on the slab's lowest sample plane, by key
  std::vector<PlaneEntry> top;     // vertices on the plane above its last cell layer, by key
  std::size_t skippedCells = 0;
};

class SlabMarcher {
 public:
  SlabMarcher(const ScalarGrid& grid, const MarchingTetrahedraOptions& options)
      : grid_(grid),
        options_(options),
        nx_(static_cast<std::size_t>(grid.dims.x)),
        nxy_(static_cast<std::size_t>(grid.dims.x) * static_cast<std::size_t>(grid.dims.y)) {}

  SlabResult run(int z0, int z1) const {
    SlabResult result;
    // Vertex slots of the edges starting on sample plane k (all seven directions) and on plane
    // k + 1 (in-plane directions only: the others belong to the next cell layer).
    std::vector<std::uint32_t> lower(kEdgeDirections * nxy_, kNone);
    std::vector<std::uint32_t> upper(kInPlaneDirections * nxy_, kNone);
    const std::size_t inPlaneSlots = kInPlaneDirections * nxy_;

    for (int k = z0; k < z1; ++k) {
      marchLayer(k, lower, upper, result);
      if (k == z0) result.bottom = planeEntries(lower);
      std::copy(upper.begin(), upper.end(), lower.begin());
      std::fill(lower.begin() + static_cast<std::ptrdiff_t>(inPlaneSlots), lower.end(), kNone);
      std::fill(upper.begin(), upper.end(), kNone);
    }
    result.top = planeEntries(lower);
    return result;
  }

 private:
  bool inside(float v) const {
    const double value = v;
    return options_.insideAbove ? value > options_.isovalue : value < options_.isovalue;
  }

  std::vector<PlaneEntry> planeEntries(const std::vector<std::uint32_t>& slots) const {
    std::vector<PlaneEntry> entries;
    const std::size_t inPlaneSlots = kInPlaneDirections * nxy_;
    for (std::size_t key = 0; key < inPlaneSlots; ++key) {
      if (slots[key] != kNone) entries.push_back({key, slots[key]});
    }
    return entries;
  }

  void marchLayer(int k, std::vector<std::uint32_t>& lower, std::vector<std::uint32_t>& upper,
                  SlabResult& result) const {
    const Tables& tab = tables();
    const int nx = grid_.dims.x, ny = grid_.dims.y;
    std::array<float, kCubeCorners> v{};
    for (int j = 0; j + 1 < ny; ++j) {
      for (int i = 0; i + 1 < nx; ++i) {
        int mask = 0;
        bool finite = true;
        for (int c = 0; c < kCubeCorners; ++c) {
          v[c] = grid_.at(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          finite = finite && std::isfinite(v[c]);
          if (inside(v[c])) mask |= 1 << c;
        }
        if (!finite) {
          ++result.skippedCells;
          continue;
        }
        if (mask == 0 || mask == kAllInside) continue;

        for (int t = 0; t < kTetsPerCube; ++t) {
          int caseBits = 0;
          for (int c = 0; c < kTetCorners; ++c) {
            if (mask & (1 << tab.tetCorner[t][c])) caseBits |= 1 << c;
          }
          const TetPolygon& poly = tab.polygon[t][caseBits];
          if (poly.count == 0) continue;
          std::array<std::uint32_t, kMaxPolygonCorners> ids{};
          for (int p = 0; p < poly.count; ++p) {
            const auto& ec = tab.edgeCorners[poly.edges[p]];
            ids[p] = vertexOn(i, j, k, tab.tetCorner[t][ec[0]], tab.tetCorner[t][ec[1]], v, lower,
                              upper, result);
          }
          emit(poly.count, ids, result);
        }
      }
    }
  }

  // A quad is split along its shorter diagonal, for better-shaped triangles. Either split keeps
  // the orientation: with crossings q_i = I + t_i (O - I) (I inside, O outside corners, t_i in
  // (0, 1)), orient(q0, q1, q2, I1) = t0 · t1 · (1 - t2) · orient(O1, O2, I2, I1) up to sign, never
  // zero, and likewise for the other three triangles; so the midpoint table's orientation holds.
  static void emit(int count, const std::array<std::uint32_t, kMaxPolygonCorners>& ids,
                   SlabResult& result) {
    if (count == 3) {
      result.triangles.emplace_back(ids[0], ids[1], ids[2]);
      return;
    }
    const auto& pos = result.vertices;
    const glm::vec3 d02 = pos[ids[2]] - pos[ids[0]];
    const glm::vec3 d13 = pos[ids[3]] - pos[ids[1]];
    const float len02 = d02.x * d02.x + d02.y * d02.y + d02.z * d02.z;
    const float len13 = d13.x * d13.x + d13.y * d13.y + d13.z * d13.z;
    if (len02 <= len13) {
      result.triangles.emplace_back(ids[0], ids[1], ids[2]);
      result.triangles.emplace_back(ids[0], ids[2], ids[3]);
    } else {
      result.triangles.emplace_back(ids[1], ids[2], ids[3]);
      result.triangles.emplace_back(ids[1], ids[3], ids[0]);
    }
  }

  std::uint32_t vertexOn(int i, int j, int k, int cLow, int cHigh,
                         const std::array<float, kCubeCorners>& v,
                         std::vector<std::uint32_t>& lower, std::vector<std::uint32_t>& upper,
                         SlabResult& result) const {
    const int direction = cHigh & ~cLow;
    const int ox = i + (cLow & 1);
    const int oy = j + ((cLow >> 1) & 1);
    const bool onUpperPlane = (cLow & kZBit) != 0;
    const std::size_t slot = static_cast<std::size_t>(direction - 1) * nxy_ +
                             static_cast<std::size_t>(oy) * nx_ + static_cast<std::size_t>(ox);
    std::uint32_t& id = onUpperPlane ? upper[slot] : lower[slot];
    if (id != kNone) return id;

    if (result.vertices.size() >= kNone) {
      throw std::length_error("isosurface: more vertices than 32-bit indices can address");
    }
    // Interpolated from the edge's lower sample, so an edge met by several cells, tets or slabs
    // gets the same bits every time.
    const double a = v[cLow], b = v[cHigh];
    const double t = (options_.isovalue - a) / (b - a);
    const glm::dvec3 sample(ox, oy, k + (onUpperPlane ? 1 : 0));
    const glm::dvec3 step((direction & 1), (direction >> 1) & 1, (direction >> 2) & 1);
    const glm::dvec3 p = grid_.origin + grid_.spacing * (sample + t * step);
    id = static_cast<std::uint32_t>(result.vertices.size());
    result.vertices.emplace_back(p);
    return id;
  }

  const ScalarGrid& grid_;
  const MarchingTetrahedraOptions& options_;
  std::size_t nx_;
  std::size_t nxy_;
};

void validate(const ScalarGrid& grid, const MarchingTetrahedraOptions& options) {
  if (grid.dims.x < 0 || grid.dims.y < 0 || grid.dims.z < 0) {
    throw std::invalid_argument("isosurface: negative grid dimension");
  }
  const std::size_t expected = static_cast<std::size_t>(grid.dims.x) *
                               static_cast<std::size_t>(grid.dims.y) *
                               static_cast<std::size_t>(grid.dims.z);
  if (grid.values.size() != expected) {
    throw std::invalid_argument("isosurface: grid has " + std::to_string(grid.values.size()) +
                                " values, dimensions need " + std::to_string(expected));
  }
  for (int a = 0; a < 3; ++a) {
    if (!(grid.spacing[a] > 0.0) || !std::isfinite(grid.spacing[a])) {
      throw std::invalid_argument("isosurface: grid spacing must be positive and finite");
    }
    if (!std::isfinite(grid.origin[a])) {
      throw std::invalid_argument("isosurface: grid origin must be finite");
    }
  }
  if (!std::isfinite(options.isovalue)) {
    throw std::invalid_argument("isosurface: isovalue must be finite");
  }
  if (options.slabLayers < 0) {
    throw std::invalid_argument("isosurface: slabLayers must be 0 (automatic) or positive");
  }
}

// Slab s + 1 re-creates the vertices on the plane it shares with slab s; those take slab s's
// global index, the rest are numbered in slab-local (= serial scan) order.
PolygonSoup mergeSlabs(std::vector<SlabResult>& slabs) {
  PolygonSoup soup;
  std::size_t vertexBound = 0, triangleCount = 0;
  for (const SlabResult& s : slabs) {
    vertexBound += s.vertices.size();
    triangleCount += s.triangles.size();
    soup.skippedCells += s.skippedCells;
  }
  soup.vertices.reserve(vertexBound);
  soup.triangles.reserve(triangleCount);

  std::vector<std::uint32_t> previousGlobal;
  for (std::size_t s = 0; s < slabs.size(); ++s) {
    SlabResult& slab = slabs[s];
    std::vector<std::uint32_t> global(slab.vertices.size(), kNone);
    if (s > 0) {
      const std::vector<PlaneEntry>& below = slabs[s - 1].top;
      auto it = below.begin();
      for (const PlaneEntry& entry : slab.bottom) {
        while (it != below.end() && it->key < entry.key) ++it;
        if (it != below.end() && it->key == entry.key)
          global[entry.local] = previousGlobal[it->local];
      }
    }
    for (std::size_t l = 0; l < slab.vertices.size(); ++l) {
      if (global[l] != kNone) continue;
      if (soup.vertices.size() >= kNone) {
        throw std::length_error("isosurface: more vertices than 32-bit indices can address");
      }
      global[l] = static_cast<std::uint32_t>(soup.vertices.size());
      soup.vertices.push_back(slab.vertices[l]);
    }
    for (const glm::uvec3& tri : slab.triangles) {
      soup.triangles.emplace_back(global[tri.x], global[tri.y], global[tri.z]);
    }
    if (s > 0) slabs[s - 1] = SlabResult{};  // its top plane was the last thing needed from it
    previousGlobal = std::move(global);
  }
  return soup;
}

}  // namespace

PolygonSoup marchingTetrahedra(const ScalarGrid& grid, const MarchingTetrahedraOptions& options) {
  validate(grid, options);
  if (grid.dims.x < 2 || grid.dims.y < 2 || grid.dims.z < 2) return {};

  const int cellLayers = grid.dims.z - 1;
  int layersPerSlab = options.slabLayers;
  if (layersPerSlab == 0) {
    const int slabsWanted = std::max(1, tbb::this_task_arena::max_concurrency() * kSlabsPerThread);
    layersPerSlab = std::max(1, (cellLayers + slabsWanted - 1) / slabsWanted);
  }
  const int slabCount = (cellLayers + layersPerSlab - 1) / layersPerSlab;

  std::vector<SlabResult> slabs(static_cast<std::size_t>(slabCount));
  const SlabMarcher marcher(grid, options);
  tbb::parallel_for(0, slabCount, [&](int s) {
    const int z0 = s * layersPerSlab;
    const int z1 = std::min(cellLayers, z0 + layersPerSlab);
    slabs[static_cast<std::size_t>(s)] = marcher.run(z0, z1);
  });
  return mergeSlabs(slabs);
}

}  // namespace gt::geometry
