#include "tracer/embree_scene.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vec4.hpp>

#include "geometry/arrow.h"
#include "geometry/comet.h"
#include "geometry/ellipsoid.h"
#include "geometry/sphere.h"
#include "geometry/square.h"
#include "geometry/triglyph.h"
#include "geometry/twig.h"

namespace gt::tracer {
namespace {

// The context every query passes: Embree's own first, so callbacks can cast back to it.
struct GlyphQueryContext {
  RTCIntersectContext embree;
  std::uint32_t ignoreGlyph;
  bool includeHalos;
  const SurfaceId* skip;
  int skipCount;
  std::uint64_t transmissionKey;
  const SpawnPoint* spawn;  // where on ignoreGlyph the ray starts, if known (arrows)
  SurfaceId ignoreSurface;  // the context primitive the ray starts on
  // Calls of a glyph kernel that refused their rays (a packet, not one ray). A callback must not
  // throw: unwinding through rtcIntersect1 is not part of Embree's contract. So a kernel counts
  // here and returns, and the query throws once Embree has returned (reportRefusals).
  int refusedPackets;
};

void reportRefusals(const GlyphQueryContext& ctx) {
  if (ctx.refusedPackets > 0)
    throw std::logic_error("Embree called the glyph kernels with a packet of rays " +
                           std::to_string(ctx.refusedPackets) +
                           " times; they take single rays (rtcIntersect1, rtcOccluded1)");
}

bool skipped(const GlyphQueryContext& ctx, SurfaceId surface) {
  for (int i = 0; i < ctx.skipCount; ++i) {
    if (ctx.skip[i] == surface) return true;
  }
  return false;
}

// Context objects are attached under these ids, after the glyphs (0) and their halos (1), so a
// hit's geomID says what it met.
constexpr unsigned kGlyphGeometry = 0;
constexpr unsigned kFirstContextGeometry = 2;

// SplitMix64's finaliser: the per-(ray, glyph) coin of stochastic transparency.
std::uint64_t mixBits(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Whether surface `surface` of opacity `alpha` stops the secondary ray of `transmissionKey`.
bool blocks(std::uint64_t transmissionKey, SurfaceId surface, float alpha) {
  const std::uint64_t bits = mixBits(transmissionKey ^ mixBits(surface + 0x9e3779b97f4a7c15ULL));
  const double coin = static_cast<double>(bits >> 11) * 0x1p-53;
  return coin < alpha;
}

// Occlusion filter for partially opaque glyphs (installed only when some glyph can be).
void transparencyFilter(const RTCFilterFunctionNArguments* args) {
  if (args->valid[0] == 0) return;
  const auto* data = static_cast<const GeometryData*>(args->geometryUserPtr);
  const auto* ctx = reinterpret_cast<const GlyphQueryContext*>(args->context);
  const unsigned prim = RTCHitN_primID(args->hit, args->N, 0);
  const float alpha = scene::opacityOf(data->glyphs->color[prim]);
  // This ray passes through this glyph.
  if (!blocks(ctx->transmissionKey, glyphSurface(prim), alpha)) args->valid[0] = 0;
}

// Every candidate on a context object (Embree's triangles, curves and quads call it for each):
// the primitive a secondary ray starts on and those already composited are passed over, and a
// partially opaque object stops occlusion rays by the same coin as a glyph.
template <bool Occlusion>
void contextFilter(const RTCFilterFunctionNArguments* args) {
  if (args->valid[0] == 0) return;
  const auto* object = static_cast<const ContextGeometryData*>(args->geometryUserPtr);
  const auto* ctx = reinterpret_cast<const GlyphQueryContext*>(args->context);
  const SurfaceId surface = contextSurface(object->object, RTCHitN_primID(args->hit, args->N, 0));
  if (surface == ctx->ignoreSurface || (ctx->skipCount > 0 && skipped(*ctx, surface))) {
    args->valid[0] = 0;
    return;
  }
  if constexpr (Occlusion) {
    if (object->opacity < 1.0f && !blocks(ctx->transmissionKey, surface, object->opacity))
      args->valid[0] = 0;
  }
}

// Per-shape knowledge the adapter needs: how to build the analytic shape of glyph i.
struct SphereTraits {
  // A ray that leaves a convex glyph's surface cannot meet that glyph again.
  static constexpr bool kConvex = true;
  static geometry::Sphere make(const GeometryData& d, unsigned i, float scale = 1.0f) {
    return {d.glyphs->center[i], scale * d.glyphs->size[i]};
  }
};

struct EllipsoidTraits {
  static constexpr bool kConvex = true;
  static geometry::Ellipsoid make(const GeometryData& d, unsigned i, float scale = 1.0f) {
    const float major = scale * d.glyphs->size[i];
    return {d.glyphs->center[i], d.glyphs->directionOf(i), major, major * d.params.ellipsoidRatio};
  }
};

struct CometTraits {
  static constexpr bool kConvex = true;
  static geometry::Comet make(const GeometryData& d, unsigned i, float scale = 1.0f) {
    return {d.glyphs->center[i], d.glyphs->directionOf(i), scale * d.glyphs->size[i],
            d.params.cometHeadRatio};
  }
};

struct ArrowTraits {
  // Shaft and head form a non-convex solid: a ray leaving the shaft can meet the head.
  static constexpr bool kConvex = false;
  static float boundingRadius(const GeometryData& d, unsigned i) {
    const frame::GlyphGeometryParams& p = d.params;
    return geometry::Arrow::BoundingRadius(
        d.glyphs->size[i], p.arrowShaftRatio, p.arrowHeadRadiusRatio,
        p.arrowBaseAtCentre ? geometry::ArrowBase::AtCentre : geometry::ArrowBase::Centred);
  }
  static geometry::Arrow make(const GeometryData& d, unsigned i, float scale = 1.0f) {
    const frame::GlyphGeometryParams& p = d.params;
    return {d.glyphs->center[i],
            d.glyphs->directionOf(i),
            scale * d.glyphs->size[i],
            p.arrowShaftRatio,
            p.arrowHeadLengthRatio,
            p.arrowHeadRadiusRatio,
            p.arrowBaseAtCentre ? geometry::ArrowBase::AtCentre : geometry::ArrowBase::Centred};
  }
};

struct TriglyphTraits {
  static constexpr bool kConvex = true;
  static float boundingRadius(const GeometryData& d, unsigned i) {
    return geometry::Triglyph::BoundingRadius(d.glyphs->size[i], d.params.triglyphRadiusRatio,
                                              d.params.triglyphTaper);
  }
  static geometry::Triglyph make(const GeometryData& d, unsigned i, float scale = 1.0f) {
    return {d.glyphs->center[i], d.glyphs->directionOf(i), scale * d.glyphs->size[i],
            d.params.triglyphRadiusRatio, d.params.triglyphTaper};
  }
};

// A twig is the capsule around its segment (geometry/twig.h), convex like Embree's round
// linear curve of the same radius, which it replaced: as user geometry its own glyph is skipped
// by the kernel instead of by a filter on every candidate, for 1.5× the AO throughput
// (docs/performance.md).
struct TwigTraits {
  static constexpr bool kConvex = true;
  static geometry::Twig make(const GeometryData& d, unsigned i, float scale = 1.0f) {
    const scene::GlyphSet& g = *d.glyphs;
    return {g.center[i], g.directionOf(i), d.params.twigLengthScale * g.magnitude[i],
            scale * g.size[i] * d.params.twigRadiusRatio};
  }
};

struct SquareTraits {
  // Flat: a ray leaving it cannot meet it again.
  static constexpr bool kConvex = true;
  static geometry::Square make(const GeometryData& d, unsigned i, float scale = 1.0f) {
    const glm::vec3& c = d.glyphs->center[i];
    const glm::vec3 facing = d.params.squaresFaceDirection
                                 ? d.params.towardsViewer
                                 : geometry::Square::facingFrom(c, d.params.eye);
    return {c, scale * d.glyphs->size[i], facing, d.params.cameraUp};
  }
};

// The scale that takes glyph i's shape out by the halo width.
float haloScale(const GeometryData& d, unsigned i) {
  const float size = d.glyphs->size[i];
  if (!(size > 0.0f)) return 1.0f;
  float width = d.params.haloWidth * size;
  if (d.params.haloInPixels) {
    const float distance =
        d.params.orthographic ? 1.0f : glm::length(d.glyphs->center[i] - d.params.eye);
    width = d.params.haloWidth * d.params.pixelFootprint * distance;
  }
  return 1.0f + width / size;
}

// The halo of a shape: the same shape scaled out by the halo width.
template <class Base>
struct HaloTraits {
  static constexpr bool kConvex = Base::kConvex;
  static constexpr bool kHalo = true;
  static auto make(const GeometryData& d, unsigned i) { return Base::make(d, i, haloScale(d, i)); }
  static auto glyph(const GeometryData& d, unsigned i) { return Base::make(d, i); }
};

template <class Traits>
constexpr bool isHalo() {
  if constexpr (requires { Traits::kHalo; }) {
    return Traits::kHalo;
  } else {
    return false;
  }
}

// Bisection on the scale between the glyph (0) and its halo (1): the smallest one the ray meets.
template <class Base>
float haloDepthOf(const GeometryData& d, unsigned i, const geometry::Ray& ray) {
  constexpr int kBisections = 16;  // 1/65536 of the halo width: below any visible step
  const float outer = haloScale(d, i);
  float lo = 1.0f, hi = outer;
  for (int k = 0; k < kBisections; ++k) {
    const float mid = 0.5f * (lo + hi);
    if (Base::make(d, i, mid).IntersectP(ray, 0.0f, std::numeric_limits<float>::infinity())) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return outer > 1.0f ? std::clamp((hi - 1.0f) / (outer - 1.0f), 0.0f, 1.0f) : 1.0f;
}

// A ray spawned on a non-convex glyph ignores that glyph's crossings this close to its origin
// (as a fraction of the glyph size, plus float resolution at the origin's magnitude): the
// rounding of the spawn point, which can lie a few ulps inside the surface.
constexpr float kSelfHitFraction = 1e-4f;
constexpr float kSelfHitUlps = 64.0f * std::numeric_limits<float>::epsilon();

// Slack of the bounding-ball test, in ulps of the distances it subtracts: the test must never
// reject a ray the shape's own intersector, with its own rounding, would find.
constexpr float kBallSlackUlps = 64.0f * std::numeric_limits<float>::epsilon();

// How far from its origin a ray spawned on a non-convex glyph ignores that glyph's crossings.
float selfHitDistance(const GeometryData& d, unsigned prim, const glm::vec3& origin) {
  const glm::vec3 o = glm::abs(origin);
  return kSelfHitFraction * d.glyphs->size[prim] + kSelfHitUlps * std::max({o.x, o.y, o.z});
}

// Whether the ray meets the ball of `radius` about `centre` within (tNear, tFar), in the same
// distance-to-centre form as the shapes: the cheap test that spares a candidate glyph the
// decoding of its axis and the building of its shape when its box, not the glyph, was hit.
inline bool meetsBall(const geometry::Ray& r, float tNear, float tFar, const glm::vec3& centre,
                      float radius) {
  const glm::vec3 rel = r.origin - centre;
  const float b = glm::dot(rel, r.direction);
  const glm::vec3 closest = rel - b * r.direction;
  const float reach = radius + kBallSlackUlps * (std::abs(b) + radius);
  const float disc = reach * reach - glm::dot(closest, closest);
  if (disc < 0.0f) return false;
  const float half = std::sqrt(disc);
  return -b + half >= tNear && -b - half <= tFar;
}

template <class Traits>
void boundsCallback(const RTCBoundsFunctionArguments* args) {
  const auto* data = static_cast<const GeometryData*>(args->geometryUserPtr);
  const geometry::Bounds3 b = Traits::make(*data, args->primID).Bounds();
  RTCBounds* out = args->bounds_o;
  out->lower_x = b.lower.x;
  out->lower_y = b.lower.y;
  out->lower_z = b.lower.z;
  out->upper_x = b.upper.x;
  out->upper_y = b.upper.y;
  out->upper_z = b.upper.z;
}

// The one kernel behind both queries. `Occluded` only changes what an accepted crossing does.
template <class Traits, bool Occluded, class Args>
void kernel(const Args* args, RTCRay& ray, RTCHit* committed) noexcept {
  if (args->N != 1) {
    ++reinterpret_cast<GlyphQueryContext*>(args->context)->refusedPackets;
    return;
  }
  if (args->valid[0] == 0) return;
  const auto* data = static_cast<const GeometryData*>(args->geometryUserPtr);
  const auto* ctx = reinterpret_cast<const GlyphQueryContext*>(args->context);
  const unsigned prim = args->primID;
  if (Traits::kConvex && prim == ctx->ignoreGlyph) return;
  if (ctx->skipCount > 0 && skipped(*ctx, glyphSurface(prim))) return;

  const geometry::Ray r{{ray.org_x, ray.org_y, ray.org_z}, {ray.dir_x, ray.dir_y, ray.dir_z}};
  if constexpr (isHalo<Traits>()) {
    if (!ctx->includeHalos) return;
    // The halo is only the band around the silhouette: a ray that meets the glyph itself
    // sees the glyph there, not its halo.
    if (Traits::glyph(*data, prim).IntersectP(r, ray.tnear, std::numeric_limits<float>::infinity()))
      return;
  }
  const bool own = prim == ctx->ignoreGlyph;
  // From a known start on its own arrow, a ray that can reach none of it is done here.
  [[maybe_unused]] auto reach = geometry::Arrow::Reach::Everything;
  if constexpr (std::is_same_v<Traits, ArrowTraits>) {
    if (own && ctx->spawn != nullptr) {
      reach = geometry::Arrow::Reachable(ctx->spawn->start, r);
      if (reach == geometry::Arrow::Reach::Nothing) return;
    }
  }
  if constexpr (requires { Traits::boundingRadius(*data, prim); }) {
    if (!own && !meetsBall(r, ray.tnear, ray.tfar, data->glyphs->center[prim],
                           Traits::boundingRadius(*data, prim))) {
      return;
    }
  }
  const auto shape = Traits::make(*data, prim);
  constexpr float kNoLimit = std::numeric_limits<float>::infinity();
  const auto crossings = [&] {
    if constexpr (!Traits::kConvex) {
      if (own) {
        // The ray leaves this glyph's surface: only the parts it can still reach are solved,
        // and crossings within the spawn point's rounding of its origin are not its own.
        const float selfHit = selfHitDistance(*data, prim, r.origin);
        const float tMin = std::max(ray.tnear, selfHit);
        if constexpr (std::is_same_v<Traits, ArrowTraits>) {
          if (ctx->spawn != nullptr) return shape.IntersectReaching(r, tMin, kNoLimit, reach);
        }
        return shape.IntersectFromSurface(r, tMin, kNoLimit, selfHit);
      }
    }
    return shape.Intersect(r, ray.tnear, kNoLimit);
  }();

  for (int k = 0; k < crossings.count; ++k) {
    const float t = crossings.t[k];
    // A tie goes to the lower glyph index, and to a glyph over a context object (whose own
    // test is strict), whatever order traversal found them in.
    const bool nearer =
        t < ray.tfar ||
        (!Occluded && t == ray.tfar && committed->geomID != RTC_INVALID_GEOMETRY_ID &&
         (committed->geomID >= kFirstContextGeometry || prim < committed->primID));
    if (!nearer) return;  // crossings are sorted: the rest are farther still

    RTCHit candidate{};
    // Occlusion rays need no normal unless a filter reads it: skipping it is worth 20% of the
    // AO throughput. Nearest-hit rays keep it in the hit (measured faster than recomputing the
    // committed glyph's normal after traversal; docs/performance.md).
    if (!Occluded || data->filtersReadNormal) {
      const glm::vec3 n = shape.Normal(r.origin + t * r.direction);
      candidate.Ng_x = n.x;
      candidate.Ng_y = n.y;
      candidate.Ng_z = n.z;
    }
    candidate.primID = prim;
    candidate.geomID = args->geomID;
    candidate.instID[0] = args->context->instID[0];

    const float savedTfar = ray.tfar;
    ray.tfar = t;
    int valid = -1;
    RTCFilterFunctionNArguments filter{&valid,
                                       args->geometryUserPtr,
                                       args->context,
                                       reinterpret_cast<RTCRayN*>(&ray),
                                       reinterpret_cast<RTCHitN*>(&candidate),
                                       1};
    if constexpr (Occluded) {
      rtcFilterOcclusion(args, &filter);
      if (valid != 0) {
        ray.tfar = -std::numeric_limits<float>::infinity();  // Embree's "occluded" mark
        return;
      }
    } else {
      rtcFilterIntersection(args, &filter);
      if (valid != 0) {
        *committed = candidate;
        return;
      }
    }
    ray.tfar = savedTfar;
  }
}

template <class Traits>
void intersectCallback(const RTCIntersectFunctionNArguments* args) noexcept {
  auto* rayhit = reinterpret_cast<RTCRayHit*>(args->rayhit);
  kernel<Traits, false>(args, rayhit->ray, &rayhit->hit);
}

template <class Traits>
void occludedCallback(const RTCOccludedFunctionNArguments* args) noexcept {
  kernel<Traits, true>(args, *reinterpret_cast<RTCRay*>(args->ray), nullptr);
}

template <class Traits>
void attach(RTCDevice device, RTCScene scene, GeometryData* data, unsigned count) {
  const bool transparent = !data->opaque;
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(geom, count);
  rtcSetGeometryUserData(geom, data);
  rtcSetGeometryBoundsFunction(geom, boundsCallback<Traits>, data);
  rtcSetGeometryIntersectFunction(geom, intersectCallback<Traits>);
  rtcSetGeometryOccludedFunction(geom, occludedCallback<Traits>);
  if (transparent) rtcSetGeometryOccludedFilterFunction(geom, transparencyFilter);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
}

template <class T>
T* newBuffer(RTCGeometry geom, RTCBufferType type, RTCFormat format, std::size_t count) {
  return static_cast<T*>(rtcSetNewGeometryBuffer(geom, type, 0, format, sizeof(T), count));
}

// An Embree geometry of one context object, or nullptr when it has nothing to draw.
RTCGeometry newContextGeometry(RTCDevice device, const frame::ContextObject& o) {
  RTCGeometry geom = nullptr;
  switch (o.kind) {
    case frame::ContextObject::Kind::Mesh: {
      if (o.mesh.empty()) return nullptr;
      geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* v = newBuffer<glm::vec3>(geom, RTC_BUFFER_TYPE_VERTEX, RTC_FORMAT_FLOAT3,
                                     o.mesh.vertexCount());
      std::ranges::copy(o.mesh.positions, v);
      auto* t = newBuffer<glm::uvec3>(geom, RTC_BUFFER_TYPE_INDEX, RTC_FORMAT_UINT3,
                                      o.mesh.triangleCount());
      std::ranges::copy(o.mesh.triangles, t);
      break;
    }
    case frame::ContextObject::Kind::Tubes: {
      if (o.tubes.segmentStarts.empty() || !(o.radius > 0.0f)) return nullptr;
      geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_ROUND_LINEAR_CURVE);
      auto* v = newBuffer<glm::vec4>(geom, RTC_BUFFER_TYPE_VERTEX, RTC_FORMAT_FLOAT4,
                                     o.tubes.vertices.size());
      for (std::size_t i = 0; i < o.tubes.vertices.size(); ++i)
        v[i] = glm::vec4(o.tubes.vertices[i], o.radius);
      const std::vector<std::uint32_t>& starts = o.tubes.segmentStarts;
      auto* s =
          newBuffer<std::uint32_t>(geom, RTC_BUFFER_TYPE_INDEX, RTC_FORMAT_UINT, starts.size());
      std::ranges::copy(starts, s);
      // Consecutive segments of one polyline share a vertex: with its neighbours flagged,
      // Embree draws the joint once, so a ray through it is not composited (or occluded) by
      // both segments' end caps.
      auto* flags =
          newBuffer<std::uint8_t>(geom, RTC_BUFFER_TYPE_FLAGS, RTC_FORMAT_UCHAR, starts.size());
      for (std::size_t k = 0; k < starts.size(); ++k) {
        std::uint8_t f = 0;
        if (k > 0 && starts[k - 1] + 1 == starts[k]) f |= RTC_CURVE_FLAG_NEIGHBOR_LEFT;
        if (k + 1 < starts.size() && starts[k] + 1 == starts[k + 1])
          f |= RTC_CURVE_FLAG_NEIGHBOR_RIGHT;
        flags[k] = f;
      }
      break;
    }
    case frame::ContextObject::Kind::Quad: {
      geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_QUAD);
      const frame::ContextQuad& q = o.quad;
      auto* v = newBuffer<glm::vec3>(geom, RTC_BUFFER_TYPE_VERTEX, RTC_FORMAT_FLOAT3, 4);
      v[0] = q.origin;
      v[1] = q.origin + q.edgeU;
      v[2] = q.origin + q.edgeU + q.edgeV;
      v[3] = q.origin + q.edgeV;
      auto* i = newBuffer<glm::uvec4>(geom, RTC_BUFFER_TYPE_INDEX, RTC_FORMAT_UINT4, 1);
      i[0] = glm::uvec4(0, 1, 2, 3);
      break;
    }
  }
  return geom;
}

RTCRay toEmbree(const geometry::Ray& ray, float tMin, float tMax) {
  RTCRay r{};
  r.org_x = ray.origin.x;
  r.org_y = ray.origin.y;
  r.org_z = ray.origin.z;
  r.dir_x = ray.direction.x;
  r.dir_y = ray.direction.y;
  r.dir_z = ray.direction.z;
  r.tnear = tMin;
  r.tfar = tMax;
  r.mask = 0xffffffffu;
  r.flags = 0;
  return r;
}

}  // namespace

float EmbreeScene::edgeDistance(std::uint32_t glyph, const glm::vec3& p) const {
  if (params_.shape != scene::GlyphShape::Triglyph) return std::numeric_limits<float>::infinity();
  return TriglyphTraits::make(*geometryData_, glyph).EdgeDistance(p);
}

glm::vec3 EmbreeScene::textureDirection(std::uint32_t glyph, const glm::vec3& p,
                                        const glm::vec3& normal) const {
  const GeometryData& d = *geometryData_;
  switch (params_.shape) {
    case scene::GlyphShape::Arrow:
      return ArrowTraits::make(d, glyph).TextureDirection(p);
    case scene::GlyphShape::Triglyph:
      return TriglyphTraits::make(d, glyph).TextureDirection(p);
    case scene::GlyphShape::Twig:
      return TwigTraits::make(d, glyph).TextureDirection(p);
    case scene::GlyphShape::Sphere:
    case scene::GlyphShape::Ellipsoid:
    case scene::GlyphShape::Comet:
    case scene::GlyphShape::Square:
      break;
  }
  // Their TextureDirection() is Normal(), which the kernel evaluated at this very point.
  return normal;
}

void throwOnEmbreeError(RTCDevice device, const char* what) {
  const RTCError err = rtcGetDeviceError(device);
  if (err != RTC_ERROR_NONE) {
    throw std::runtime_error(std::string("Embree error while ") + what + " (code " +
                             std::to_string(static_cast<int>(err)) + ")");
  }
}

bool EmbreeScene::memoryMonitor(void* self, ssize_t bytes, bool /*post*/) {
  auto* s = static_cast<EmbreeScene*>(self);
  const std::int64_t now = s->currentBytes_.fetch_add(bytes) + bytes;
  std::int64_t peak = s->peakBytes_.load();
  while (now > peak && !s->peakBytes_.compare_exchange_weak(peak, now)) {
  }
  return true;
}

EmbreeScene::EmbreeScene(const scene::GlyphSet& glyphs, const frame::GlyphGeometryParams& params,
                         int buildThreads, std::span<const frame::ContextObject> context)
    : glyphs_(glyphs), params_(params), context_(context) {
  // Up to three glyphs per BVH leaf (Embree's default for user geometry is one): fewer inner
  // nodes, so a 1M-glyph BVH8 peaks at 96 instead of 112 bytes per glyph during the build at
  // about the same speed (docs/performance.md). Each glyph of a leaf still gets its own callback.
  std::string config = "object_accel_max_leaf_size=3";
  if (buildThreads > 0) config += ",threads=" + std::to_string(buildThreads);
  device_ = rtcNewDevice(config.c_str());
  if (device_ == nullptr) throw std::runtime_error("Embree: cannot create a device");
  rtcSetDeviceMemoryMonitorFunction(device_, &EmbreeScene::memoryMonitor, this);

  const auto start = std::chrono::steady_clock::now();
  scene_ = rtcNewScene(device_);
  // No RTC_SCENE_FLAG_COMPACT: for user geometry its only effect is BVH4 instead of BVH8 on AVX
  // CPUs, which cost 15% of the primary and 20% of the AO throughput for 14 bytes per glyph;
  // leaves of up to three glyphs (above) save more than that (docs/performance.md).
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_NONE);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_MEDIUM);

  const bool opaque = std::ranges::all_of(
      glyphs_.color, [](std::uint32_t c) { return scene::opacityOf(c) >= 1.0f; });
  geometryData_ = std::make_unique<GeometryData>(GeometryData{&glyphs_, params_, false, opaque});
  GeometryData* data = geometryData_.get();
  const auto count = static_cast<unsigned>(glyphs_.count());
  if (count > 0) {
    switch (params_.shape) {
      case scene::GlyphShape::Sphere:
        attach<SphereTraits>(device_, scene_, data, count);
        break;
      case scene::GlyphShape::Ellipsoid:
        attach<EllipsoidTraits>(device_, scene_, data, count);
        break;
      case scene::GlyphShape::Comet:
        attach<CometTraits>(device_, scene_, data, count);
        break;
      case scene::GlyphShape::Arrow:
        attach<ArrowTraits>(device_, scene_, data, count);
        break;
      case scene::GlyphShape::Triglyph:
        attach<TriglyphTraits>(device_, scene_, data, count);
        break;
      case scene::GlyphShape::Square:
        attach<SquareTraits>(device_, scene_, data, count);
        break;
      case scene::GlyphShape::Twig:
        attach<TwigTraits>(device_, scene_, data, count);
        break;
    }
    if (params_.halo) attachHalos(data, count);
  }
  opaque_ = opaque && std::ranges::all_of(context_, [](const frame::ContextObject& o) {
              return o.opacity >= 1.0f;
            });
  attachContext();
  rtcCommitScene(scene_);
  throwOnEmbreeError(device_, "building the glyph BVH");
  buildSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void EmbreeScene::attachHalos(GeometryData* data, unsigned count) {
  // The halo geometry is attached second, so its id tells a halo hit from a glyph hit.
  const auto attachHalo = [&]<class Base>() {
    haloGeometry_ = count > 0 ? kGlyphGeometry + 1 : RTC_INVALID_GEOMETRY_ID;
    attach<HaloTraits<Base>>(device_, scene_, data, count);
    haloDepth_ = &haloDepthOf<Base>;
  };
  switch (params_.shape) {
    case scene::GlyphShape::Sphere:
      attachHalo.template operator()<SphereTraits>();
      break;
    case scene::GlyphShape::Ellipsoid:
      attachHalo.template operator()<EllipsoidTraits>();
      break;
    case scene::GlyphShape::Comet:
      attachHalo.template operator()<CometTraits>();
      break;
    case scene::GlyphShape::Arrow:
      attachHalo.template operator()<ArrowTraits>();
      break;
    case scene::GlyphShape::Triglyph:
      attachHalo.template operator()<TriglyphTraits>();
      break;
    case scene::GlyphShape::Square:
      attachHalo.template operator()<SquareTraits>();
      break;
    case scene::GlyphShape::Twig:
      break;  // twigs are lines: no silhouette shell
  }
}

void EmbreeScene::attachContext() {
  if (context_.empty()) return;
  // Secondary rays leave a context surface this far off it (and skip the primitive they left):
  // 2^-16 of the scene's extent is far above float rounding at that scale and far below
  // anything visible.
  constexpr float kSpawnOffsetPerExtent = 0x1p-16f;
  glm::vec3 lo(std::numeric_limits<float>::infinity());
  glm::vec3 hi(-std::numeric_limits<float>::infinity());
  const auto include = [&](const glm::vec3& p) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return;
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  };
  for (const glm::vec3& c : glyphs_.center) include(c);
  for (const frame::ContextObject& o : context_) {
    for (const glm::vec3& p : o.mesh.positions) include(p);
    for (const glm::vec3& p : o.tubes.vertices) include(p);
    if (o.kind == frame::ContextObject::Kind::Quad) {
      include(o.quad.origin);
      include(o.quad.origin + o.quad.edgeU + o.quad.edgeV);
    }
  }
  // The larger of the extent and the coordinates' magnitude, which sets their rounding.
  float scale = 1.0f;
  if (lo.x <= hi.x) {
    const glm::vec3 magnitude = glm::max(glm::abs(lo), glm::abs(hi));
    scale = std::max({glm::length(hi - lo), magnitude.x, magnitude.y, magnitude.z});
  }
  spawnOffset_ = kSpawnOffsetPerExtent * scale;

  // The filters' user data must not move once Embree holds pointers to it.
  contextGeometry_.reserve(context_.size());
  for (std::size_t i = 0; i < context_.size(); ++i) {
    RTCGeometry geom = newContextGeometry(device_, context_[i]);
    throwOnEmbreeError(device_, ("building " + context_[i].label).c_str());
    if (geom == nullptr) continue;
    contextGeometry_.push_back({static_cast<std::uint32_t>(i), context_[i].opacity});
    rtcSetGeometryUserData(geom, &contextGeometry_.back());
    rtcSetGeometryIntersectFilterFunction(geom, contextFilter<false>);
    rtcSetGeometryOccludedFilterFunction(geom, contextFilter<true>);
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(scene_, geom, kFirstContextGeometry + static_cast<unsigned>(i));
    rtcReleaseGeometry(geom);
    throwOnEmbreeError(device_, ("building " + context_[i].label).c_str());
  }
}

float EmbreeScene::opacityOf(const TraceHit& hit) const {
  if (hit.object != kNoObject) return context_[hit.object].opacity;
  return scene::opacityOf(glyphs_.color[hit.glyph]);
}

float EmbreeScene::haloDepth(std::uint32_t glyph, const geometry::Ray& ray) const {
  return haloDepth_ != nullptr ? haloDepth_(*geometryData_, glyph, ray) : 1.0f;
}

EmbreeScene::~EmbreeScene() {
  if (scene_ != nullptr) rtcReleaseScene(scene_);
  if (device_ != nullptr) rtcReleaseDevice(device_);
}

std::optional<TraceHit> EmbreeScene::intersect(const geometry::Ray& ray, float tMin, float tMax,
                                               std::uint32_t ignoreGlyph, const SurfaceId* skip,
                                               int skipCount, bool includeHalos) const {
  GlyphQueryContext ctx{};
  rtcInitIntersectContext(&ctx.embree);
  ctx.ignoreGlyph = ignoreGlyph;
  ctx.ignoreSurface = kNoSurface;
  ctx.includeHalos = includeHalos;
  ctx.skip = skip;
  ctx.skipCount = skipCount;
  RTCRayHit rayhit{};
  rayhit.ray = toEmbree(ray, tMin, tMax);
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &ctx.embree, &rayhit);
  reportRefusals(ctx);
  if (rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  const glm::vec3 n(rayhit.hit.Ng_x, rayhit.hit.Ng_y, rayhit.hit.Ng_z);  // unit: the kernels'
  if (rayhit.hit.geomID >= kFirstContextGeometry) {
    // Embree's own geometry: Ng is not normalised (and on a degenerate primitive may vanish).
    const float length = glm::length(n);
    TraceHit hit{rayhit.ray.tfar, length > 0.0f ? n / length : -ray.direction, kNoGlyph};
    hit.object = rayhit.hit.geomID - kFirstContextGeometry;
    hit.primitive = rayhit.hit.primID;
    hit.uv = {rayhit.hit.u, rayhit.hit.v};
    return hit;
  }
  return TraceHit{rayhit.ray.tfar, n, rayhit.hit.primID, rayhit.hit.geomID == haloGeometry_};
}

bool EmbreeScene::occluded(const geometry::Ray& ray, float tMin, float tMax,
                           std::uint32_t ignoreGlyph, std::uint64_t transmissionKey,
                           bool includeHalos) const {
  SpawnPoint from;
  from.glyph = ignoreGlyph;
  return occluded(ray, tMin, tMax, from, transmissionKey, includeHalos);
}

bool EmbreeScene::occluded(const geometry::Ray& ray, float tMin, float tMax, const SpawnPoint& from,
                           std::uint64_t transmissionKey, bool includeHalos) const {
  GlyphQueryContext ctx{};
  rtcInitIntersectContext(&ctx.embree);
  ctx.ignoreGlyph = from.glyph;
  ctx.ignoreSurface = from.surface;
  ctx.includeHalos = includeHalos;
  ctx.transmissionKey = transmissionKey;
  ctx.spawn = from.onArrow && ray.origin == from.point ? &from : nullptr;
  RTCRay r = toEmbree(ray, tMin, tMax);
  rtcOccluded1(scene_, &ctx.embree, &r);
  reportRefusals(ctx);
  return r.tfar == -std::numeric_limits<float>::infinity();
}

int EmbreeScene::packetRefusalsForTest(const geometry::Ray& ray) const {
  GlyphQueryContext ctx{};
  rtcInitIntersectContext(&ctx.embree);
  ctx.ignoreGlyph = kNoGlyph;
  ctx.ignoreSurface = kNoSurface;
  RTCRayHit4 packet{};
  const RTCRay one = toEmbree(ray, 0.0f, std::numeric_limits<float>::infinity());
  for (int lane = 0; lane < 4; ++lane) {
    packet.ray.org_x[lane] = one.org_x;
    packet.ray.org_y[lane] = one.org_y;
    packet.ray.org_z[lane] = one.org_z;
    packet.ray.dir_x[lane] = one.dir_x;
    packet.ray.dir_y[lane] = one.dir_y;
    packet.ray.dir_z[lane] = one.dir_z;
    packet.ray.tnear[lane] = one.tnear;
    packet.ray.tfar[lane] = one.tfar;
    packet.ray.mask[lane] = one.mask;
    packet.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
  }
  const int valid[4] = {-1, -1, -1, -1};
  rtcIntersect4(valid, scene_, &ctx.embree, &packet);
  return ctx.refusedPackets;
}

SpawnPoint EmbreeScene::spawnAt(std::uint32_t glyph, const glm::vec3& point) const {
  SpawnPoint from;
  from.glyph = glyph;
  from.point = point;
  if (params_.shape == scene::GlyphShape::Arrow && glyph < glyphs_.count()) {
    const GeometryData& d = *geometryData_;
    from.start = ArrowTraits::make(d, glyph).StartAt(point, selfHitDistance(d, glyph, point));
    from.onArrow = true;
  }
  return from;
}

SpawnPoint EmbreeScene::spawnAt(const TraceHit& hit, const glm::vec3& point,
                                const glm::vec3& facing) const {
  if (hit.object == kNoObject) return spawnAt(hit.glyph, point);
  SpawnPoint from;
  from.surface = hit.surface();
  from.point = point + spawnOffset_ * facing;
  return from;
}

geometry::Bounds3 EmbreeScene::bounds() const {
  RTCBounds b{};
  rtcGetSceneBounds(scene_, &b);
  return {{b.lower_x, b.lower_y, b.lower_z}, {b.upper_x, b.upper_y, b.upper_z}};
}

}  // namespace gt::tracer
