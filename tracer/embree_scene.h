// The one Embree adapter: every glyph shape kind becomes one RTC_GEOMETRY_TYPE_USER geometry
// whose primitive count is the glyph count and whose callbacks index the glyph set by primID.
// One kernel per shape serves both rtcIntersect1 and rtcOccluded1, and every candidate crossing
// goes through rtcFilterIntersection / rtcFilterOcclusion, so later filters (transparency,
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

#include <embree3/rtcore.h>
#include <glm/vec3.hpp>

#include "geometry/ray.h"
#include "scene/glyph_set.h"
#include "scene/scene.h"

namespace gt::tracer {

inline constexpr std::uint32_t kNoGlyph = std::numeric_limits<std::uint32_t>::max();

struct GlyphGeometryParams {
  scene::GlyphShape shape = scene::GlyphShape::Ellipsoid;
  float ellipsoidRatio = 0.35f;
  float cometHeadRatio = 0.35f;
  float arrowShaftRatio = 0.12f;
  float arrowHeadLengthRatio = 0.6f;
  float arrowHeadRadiusRatio = 0.3f;
  bool arrowBaseAtCentre = false;
  float triglyphRadiusRatio = 0.3f;
  float twigLengthScale = 1.0f;
  float twigRadiusRatio = 0.05f;
  float triglyphTaper = 0.5f;
  // Squares face the camera: towards `eye` (perspective), or along `towardsViewer`
  // (orthographic), with edges along the camera's up.
  bool squaresFaceDirection = false;
  glm::vec3 eye{0.0f};
  glm::vec3 towardsViewer{0.0f, 0.0f, 1.0f};
  glm::vec3 cameraUp{0.0f, 0.0f, 1.0f};
  // Halos (§2.2.3): a silhouette shell, the glyph scaled so that it reaches haloWidth further
  // (world units, or pixels at the glyph's distance when haloInPixels), hit only by rays that
  // miss the glyph itself: a band around the silhouette, exact at any resolution.
  bool halo = false;
  float haloWidth = 0.1f;
  bool haloInPixels = false;
  float pixelFootprint = 0.0f;  // world units per pixel: per unit distance (perspective) or flat
  bool orthographic = false;
};

// A glyph's opacity (thesis §2.7): a constant, times the visibility of its magnitude when the
// scene sends visibility to opacity. Evaluated when a ray meets the glyph, so the glyph set
// stores nothing for it.
struct OpacityMapping {
  float constant = 1.0f;
  bool fromVisibility = false;
  scene::ScaleMapping mapping = scene::ScaleMapping::Linear;
  float scaleFactor = 1.0f;
  float magnitudeMax = 1.0f;

  bool opaque() const { return constant >= 1.0f && !fromVisibility; }
  float operator()(float magnitude) const;
};

// The geometry parameters and opacity of a resolved scene's glyphs.
GlyphGeometryParams geometryParamsFor(const scene::Scene& resolved);
OpacityMapping opacityMappingFor(const scene::GlyphSettings& glyphs);

struct TraceHit {
  float t;
  glm::vec3 normal;  // outward unit normal of the glyph surface
  std::uint32_t glyph;
  bool halo = false;  // the ray met the glyph's halo, not the glyph
};

// What the callbacks read: the glyphs and the shape parameters.
struct GeometryData {
  const scene::GlyphSet* glyphs;
  GlyphGeometryParams params;
  bool filtersReadNormal = false;  // set when a filter function that reads Ng is installed
  OpacityMapping opacity;
};

// At most this many glyphs are composited along one camera ray; what lies behind them is seen
// through the remaining transmittance as background.
inline constexpr int kMaxTransparentLayers = 64;

class EmbreeScene {
 public:
  // `glyphs` must outlive the scene: callbacks read it by reference. `buildThreads` 0 = all.
  EmbreeScene(const scene::GlyphSet& glyphs, const GlyphGeometryParams& params,
              int buildThreads = 0, const OpacityMapping& opacity = {});
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // Nearest crossing in (tMin, tMax). `ignoreGlyph`: the glyph the ray starts on; a convex one
  // is skipped outright, a non-convex one (arrow) only within kSelfHitFraction of its size of
  // the origin, so its head can still shade its own shaft.
  // `skip`: glyphs (up to kMaxTransparentLayers) already composited along this ray, whose
  // crossings are passed over entirely.
  std::optional<TraceHit> intersect(const geometry::Ray& ray, float tMin, float tMax,
                                    std::uint32_t ignoreGlyph = kNoGlyph,
                                    const std::uint32_t* skip = nullptr, int skipCount = 0,
                                    bool includeHalos = true) const;
  // Partially opaque glyphs occlude stochastically: glyph g blocks the ray when
  // hash(transmissionKey, g) < its opacity. The decision depends only on (key, glyph), never on
  // traversal order, so the expected visibility is the product of (1 − opacity) along the ray
  // and every result is reproducible.
  bool occluded(const geometry::Ray& ray, float tMin, float tMax,
                std::uint32_t ignoreGlyph = kNoGlyph, std::uint64_t transmissionKey = 0,
                bool includeHalos = false) const;

  // How far into its halo a ray passes glyph `glyph`: 0 at the silhouette, 1 at the halo's
  // outer edge (for soft halos).
  float haloDepth(std::uint32_t glyph, const geometry::Ray& ray) const;
  const OpacityMapping& opacity() const { return geometryData_->opacity; }

  // Distance from a point on glyph `glyph` to the nearest edge of its face, as a fraction of
  // its size, for shapes with edges (triglyphs); +inf for smooth shapes.
  float edgeDistance(std::uint32_t glyph, const glm::vec3& p) const;

  const scene::GlyphSet& glyphs() const { return glyphs_; }
  const GlyphGeometryParams& params() const { return params_; }

  // Bytes Embree held at its peak while building, and now (the BVH and its scene).
  std::size_t peakEmbreeBytes() const { return peakBytes_.load(); }
  std::size_t currentEmbreeBytes() const { return currentBytes_.load(); }
  double buildSeconds() const { return buildSeconds_; }
  geometry::Bounds3 bounds() const;

 private:
  static bool memoryMonitor(void* self, ssize_t bytes, bool post);
  void attachHalos(GeometryData* data, unsigned count);

  const scene::GlyphSet& glyphs_;
  GlyphGeometryParams params_;
  std::unique_ptr<GeometryData> geometryData_;
  unsigned haloGeometry_ = RTC_INVALID_GEOMETRY_ID;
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
