// The one Embree adapter: every glyph shape kind becomes one RTC_GEOMETRY_TYPE_USER geometry
// whose primitive count is the glyph count and whose callbacks index the glyph set by primID.
// One kernel per shape serves both rtcIntersect1 and rtcOccluded1, and every candidate crossing
// goes through rtcFilterIntersection / rtcFilterOcclusion, so the filters (transparency,
// halos) see every candidate without touching the shapes.
//
// Ties are broken by glyph index (a crossing at exactly the committed distance wins only if its
// glyph index is lower), so the closest hit never depends on BVH traversal order, and the image
// never depends on how Embree's parallel build happened to split the work.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <embree3/rtcore.h>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "frame/context.h"
#include "frame/glyph_geometry.h"
#include "geometry/arrow.h"
#include "geometry/ray.h"
#include "scene/glyph_set.h"
#include "scene/scene.h"

namespace gt::tracer {

inline constexpr std::uint32_t kNoGlyph = std::numeric_limits<std::uint32_t>::max();
inline constexpr std::uint32_t kNoObject = std::numeric_limits<std::uint32_t>::max();

// One surface primitive, for skip lists, self-intersection and transparency coins: a glyph (its
// index; its halo counts as the glyph) or primitive `prim` of context object `object`. The two
// ranges never overlap, since glyph indices stay below 2^32.
using SurfaceId = std::uint64_t;
inline constexpr SurfaceId kNoSurface = ~SurfaceId{0};
constexpr SurfaceId glyphSurface(std::uint32_t glyph) {
  return glyph;
}
constexpr SurfaceId contextSurface(std::uint32_t object, std::uint32_t prim) {
  return ((static_cast<SurfaceId>(object) + 1) << 32) | prim;
}

struct TraceHit {
  float t;
  glm::vec3 normal;     // unit geometric normal: outward on glyphs, as Embree gives it on context
  std::uint32_t glyph;  // kNoGlyph on a context object
  bool halo = false;    // the ray met the glyph's halo, not the glyph
  std::uint32_t object = kNoObject;  // the context object met, an index into context()
  std::uint32_t primitive = 0;       // its triangle, curve segment or quad
  glm::vec2 uv{0.0f};                // Embree's hit coordinates on that primitive

  SurfaceId surface() const {
    return object == kNoObject ? glyphSurface(glyph) : contextSurface(object, primitive);
  }
};

// Where a batch of secondary rays starts (the AO rays of one shading point, its shadow ray): on
// glyph `glyph` at `point`. spawnAt() works out once what each ray's kernel would otherwise work
// out again on a non-convex glyph: where on the arrow the point lies, so that a ray which
// cannot meet its own arrow again skips it without building it. For every other shape it is
// just the glyph to skip.
//
// On a context object the rays skip the primitive they start on and start a little off its
// surface instead (spawnAt(TraceHit, ...)): an Embree triangle or curve has no analytic
// "leaving" test like a glyph's.
struct SpawnPoint {
  std::uint32_t glyph = kNoGlyph;
  SurfaceId surface = kNoSurface;  // the context primitive to skip
  glm::vec3 point{0.0f};
  bool onArrow = false;  // `start` is filled in
  geometry::Arrow::Start start{};
};

// What the callbacks read: the glyphs and the shape parameters.
struct GeometryData {
  const scene::GlyphSet* glyphs;
  frame::GlyphGeometryParams params;
  bool filtersReadNormal = false;  // set when a filter function that reads Ng is installed
  // Every glyph's packed colour has opacity 1 (scene::GlyphSet::color): no transparency filter.
  bool opaque = true;
};

// What the context filters read: which object a geometry is, and how opaque.
struct ContextGeometryData {
  std::uint32_t object;
  float opacity;
};

// At most this many glyphs are composited along one camera ray; what lies behind them is seen
// through the remaining transmittance as background.
inline constexpr int kMaxTransparentLayers = 64;

class EmbreeScene {
 public:
  // `glyphs` and `context` must outlive the scene: callbacks read them by reference.
  // `buildThreads` 0 = all. Context objects become Embree's own geometry: triangle meshes,
  // round linear curves and quads, sharing the glyphs' BVH, AO, shadows and transparency.
  EmbreeScene(const scene::GlyphSet& glyphs, const frame::GlyphGeometryParams& params,
              int buildThreads = 0, std::span<const frame::ContextObject> context = {});
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // Nearest crossing in (tMin, tMax). `ignoreGlyph`: the glyph the ray starts on; a convex one
  // is skipped outright, a non-convex one (arrow) only within kSelfHitFraction of its size of
  // the origin, so its head can still shade its own shaft.
  // `skip`: surfaces (up to kMaxTransparentLayers) already composited along this ray, whose
  // crossings are passed over entirely.
  std::optional<TraceHit> intersect(const geometry::Ray& ray, float tMin, float tMax,
                                    std::uint32_t ignoreGlyph = kNoGlyph,
                                    const SurfaceId* skip = nullptr, int skipCount = 0,
                                    bool includeHalos = true) const;
  // Partially opaque glyphs occlude stochastically: glyph g blocks the ray when
  // hash(transmissionKey, g) < its opacity. The decision depends only on (key, glyph), never on
  // traversal order, so the expected visibility is the product of (1 − opacity) along the ray
  // and every result is reproducible.
  bool occluded(const geometry::Ray& ray, float tMin, float tMax,
                std::uint32_t ignoreGlyph = kNoGlyph, std::uint64_t transmissionKey = 0,
                bool includeHalos = false) const;
  // The same for a ray from a SpawnPoint (its origin must be from.point; another origin only
  // skips from.glyph): the same answer, with less work per ray on arrows.
  bool occluded(const geometry::Ray& ray, float tMin, float tMax, const SpawnPoint& from,
                std::uint64_t transmissionKey = 0, bool includeHalos = false) const;
  // For tests: `ray` four times over as one packet (rtcIntersect4), which the glyph kernels
  // refuse. Returns how many kernel calls refused it: each records the refusal and returns
  // rather than throwing through Embree; intersect() and occluded() throw std::logic_error
  // after Embree returns when any call of theirs did.
  int packetRefusalsForTest(const geometry::Ray& ray) const;
  SpawnPoint spawnAt(std::uint32_t glyph, const glm::vec3& point) const;
  // Where the secondary rays of the surface point `point` of `hit` start, on a glyph or a
  // context object; `facing` is the side they leave by (the geometric normal turned to the
  // viewer).
  SpawnPoint spawnAt(const TraceHit& hit, const glm::vec3& point, const glm::vec3& facing) const;

  // How far into its halo a ray passes glyph `glyph`: 0 at the silhouette, 1 at the halo's
  // outer edge (for soft halos).
  float haloDepth(std::uint32_t glyph, const geometry::Ray& ray) const;
  // Whether every glyph (its packed colour's alpha byte is 255) and every context object is
  // fully opaque.
  bool opaque() const { return opaque_; }
  std::span<const frame::ContextObject> context() const { return context_; }
  // The opacity of the surface a hit met.
  float opacityOf(const TraceHit& hit) const;

  // Distance from a point on glyph `glyph` to the nearest edge of its face, as a fraction of
  // its size, for shapes with edges (triglyphs); +inf for smooth shapes.
  float edgeDistance(std::uint32_t glyph, const glm::vec3& p) const;

  // The unit direction the textures read at point `p` of glyph `glyph` (the shape's
  // TextureDirection(), geometry/texture_direction.h): the axial projection on arrows,
  // triglyphs and twigs, the outward `normal` of the hit at `p` on the smooth shapes.
  glm::vec3 textureDirection(std::uint32_t glyph, const glm::vec3& p,
                             const glm::vec3& normal) const;

  const scene::GlyphSet& glyphs() const { return glyphs_; }
  const frame::GlyphGeometryParams& params() const { return params_; }

  // Bytes Embree held at its peak while building, and now (the BVH and its scene).
  std::size_t peakEmbreeBytes() const { return peakBytes_.load(); }
  std::size_t currentEmbreeBytes() const { return currentBytes_.load(); }
  double buildSeconds() const { return buildSeconds_; }
  geometry::Bounds3 bounds() const;

 private:
  static bool memoryMonitor(void* self, ssize_t bytes, bool post);
  void attachHalos(GeometryData* data, unsigned count);
  void attachContext();

  const scene::GlyphSet& glyphs_;
  frame::GlyphGeometryParams params_;
  std::unique_ptr<GeometryData> geometryData_;
  unsigned haloGeometry_ = RTC_INVALID_GEOMETRY_ID;
  std::span<const frame::ContextObject> context_;
  std::vector<ContextGeometryData> contextGeometry_;  // the context filters' user data
  float spawnOffset_ = 0.0f;  // how far off a context surface its secondary rays start
  bool opaque_ = true;
  float (*haloDepth_)(const GeometryData&, unsigned, const geometry::Ray&) = nullptr;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::atomic<std::int64_t> currentBytes_{0};
  std::atomic<std::int64_t> peakBytes_{0};
  double buildSeconds_ = 0.0;
};

// Turns Embree's errors into exceptions with Embree's own message.
void throwOnEmbreeError(RTCDevice device, const char* what);

}  // namespace gt::tracer
