#include "frame/context.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "frame/axes.h"
#include "geometry/isosurface.h"
#include "scene/data_source.h"
#include "scene/field_reader.h"
#include "scene/filter_chain.h"

namespace gt::frame {
namespace {

// The low and high ends of a default colour range: the robust quantiles of the finite values
// (as the glyphs' ranges, scene/field_stats.h), so one outlier does not wash out the rest.
constexpr double kRangeQuantile = 0.995;

glm::dvec2 robustRange(std::vector<float> values, const std::string& field) {
  std::erase_if(values, [](float v) { return !std::isfinite(v); });
  if (values.empty()) return {0.0, 1.0};
  const auto at = [&](double q) {
    const auto k = static_cast<std::size_t>(std::floor(q * static_cast<double>(values.size() - 1)));
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
    return static_cast<double>(values[k]);
  };
  double lo = at(1.0 - kRangeQuantile);
  double hi = at(kRangeQuantile);
  if (scene::isSignedQuantity(field)) {
    const double m = std::max(std::abs(lo), std::abs(hi));
    lo = -m;
    hi = m;
  }
  if (!(lo < hi)) hi = lo + 1.0;
  return {lo, hi};
}

materials::ColorMapping mappingOf(const std::string& colormap, glm::dvec2 range) {
  materials::ColorMapping m;
  m.colormap = &materials::Colormap::byName(colormap);
  m.lo = static_cast<float>(range.x);
  m.hi = static_cast<float>(range.y);
  return m;
}

glm::vec3 linear(const glm::dvec3& srgb) {
  return materials::srgbToLinear(glm::vec3(srgb));
}

const scene::GridGeometry& requireGrid(const scene::VectorField& data, const std::string& label) {
  if (!data.grid)
    throw scene::DataError(label + ": needs a regular grid; the data are scattered points");
  return *data.grid;
}

// Trilinear interpolation of grid values at world point p (clamped to the grid).
float trilinear(const scene::GridGeometry& g, const std::vector<float>& values,
                const glm::vec3& p) {
  const glm::dvec3 f =
      glm::clamp((glm::dvec3(p) - g.origin) / g.spacing, glm::dvec3(0.0), glm::dvec3(g.dims - 1));
  const glm::ivec3 i0 = glm::min(glm::ivec3(glm::floor(f)), glm::max(g.dims - 2, 0));
  const glm::dvec3 w = f - glm::dvec3(i0);
  double sum = 0.0;
  for (int c = 0; c < 8; ++c) {
    const glm::ivec3 o(c & 1, (c >> 1) & 1, (c >> 2) & 1);
    const glm::ivec3 i = glm::min(i0 + o, g.dims - 1);
    const double weight =
        (o.x ? w.x : 1.0 - w.x) * (o.y ? w.y : 1.0 - w.y) * (o.z ? w.z : 1.0 - w.z);
    if (weight == 0.0) continue;
    const std::size_t index = (static_cast<std::size_t>(i.z) * static_cast<std::size_t>(g.dims.y) +
                               static_cast<std::size_t>(i.y)) *
                                  static_cast<std::size_t>(g.dims.x) +
                              static_cast<std::size_t>(i.x);
    sum += weight * static_cast<double>(values[index]);
  }
  return static_cast<float>(sum);
}

glm::vec3 gridUpper(const scene::GridGeometry& g) {
  return glm::vec3(g.position(g.dims.x - 1, g.dims.y - 1, g.dims.z - 1));
}

ContextObject isosurface(const scene::IsosurfaceSettings& s, const std::string& label,
                         const scene::VectorField& data, const scene::VectorField& glyphs) {
  const scene::GridGeometry& g = requireGrid(data, label);
  const std::vector<float> values = scene::evaluateQuantity(s.field, glyphs, data);
  geometry::ScalarGrid grid{g.dims, g.origin, g.spacing, values};
  geometry::IsosurfaceOptions options;
  options.isovalue = s.value;
  options.smoothingIterations = s.smoothing;
  if (s.targetFaces) options.targetFaces = static_cast<std::size_t>(*s.targetFaces);
  ContextObject o;
  o.kind = ContextObject::Kind::Mesh;
  o.label = label;
  o.color = linear(s.color);
  o.opacity = static_cast<float>(s.opacity);
  o.lit = s.texture == scene::ContextTexture::Diffuse;
  o.mesh = geometry::extractIsosurface(grid, options);
  if (s.colorBy && !o.mesh.empty()) {
    const std::vector<float> by = scene::evaluateQuantity(*s.colorBy, glyphs, data);
    std::vector<float> atVertices(o.mesh.positions.size());
    for (std::size_t v = 0; v < atVertices.size(); ++v)
      atVertices[v] = trilinear(g, by, o.mesh.positions[v]);
    const materials::ColorMapping m =
        mappingOf(s.colormap, s.colorRange.value_or(robustRange(atVertices, *s.colorBy)));
    o.vertexColors.resize(atVertices.size());
    for (std::size_t v = 0; v < atVertices.size(); ++v) o.vertexColors[v] = m(atVertices[v]);
  }
  return o;
}

ContextObject lattice(const scene::LatticeSettings& s, const std::string& label,
                      const scene::VectorField& data, const scene::VectorField& glyphs,
                      double glyphSize) {
  const scene::GridGeometry& g = requireGrid(data, label);
  geometry::LatticeOptions options;
  options.kind = s.kind;
  options.density = s.density;
  ContextObject o;
  o.kind = ContextObject::Kind::Tubes;
  o.label = label;
  o.color = linear(s.color);
  o.opacity = static_cast<float>(s.opacity);
  o.lit = s.texture == scene::ContextTexture::Diffuse;
  o.tubes = geometry::buildLattice(g.dims, glyphs.positions, options);
  o.radius = static_cast<float>(s.radius * glyphSize);
  return o;
}

ContextObject box(const scene::BoxSettings& s, const scene::VectorField& data, double glyphSize) {
  const std::optional<std::array<glm::dvec3, 2>> bounds = dataBounds(data);
  ContextObject o;
  o.kind = ContextObject::Kind::Tubes;
  o.label = "context.box";
  o.color = linear(s.color);
  o.lit = s.texture == scene::ContextTexture::Diffuse;
  o.radius = static_cast<float>(s.radius * glyphSize);
  if (!bounds) return o;
  const glm::vec3 lo((*bounds)[0]);
  const glm::vec3 hi((*bounds)[1]);
  const auto corner = [&](int c) {
    return glm::vec3(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
  };
  // The 12 edges: corners that differ in exactly one bit.
  for (int a = 0; a < 8; ++a)
    for (int bit = 1; bit < 8; bit <<= 1)
      if ((a & bit) == 0) {
        o.tubes.segmentStarts.push_back(static_cast<std::uint32_t>(o.tubes.vertices.size()));
        o.tubes.vertices.push_back(corner(a));
        o.tubes.vertices.push_back(corner(a | bit));
        o.tubes.gridIndex.push_back(0);
        o.tubes.gridIndex.push_back(0);
      }
  return o;
}

ContextObject slice(const scene::SliceSettings& s, const std::string& label,
                    const scene::VectorField& data, const scene::VectorField& glyphs) {
  const scene::GridGeometry& g = requireGrid(data, label);
  const std::vector<float> field = scene::evaluateQuantity(s.field, glyphs, data);
  const int a = s.axis;
  const int u = a == 0 ? 1 : 0;
  const int v = a == 2 ? 1 : 2;
  const double lo = std::min(g.origin[a], static_cast<double>(gridUpper(g)[a]));
  const double hi = std::max(g.origin[a], static_cast<double>(gridUpper(g)[a]));
  const double position = s.position.value_or(0.5 * (lo + hi));
  if (position < lo || position > hi)
    throw scene::DataError(label + ".position: " + std::to_string(position) +
                           " is outside the grid; allowed: " + std::to_string(lo) + " to " +
                           std::to_string(hi));
  const double f = g.dims[a] > 1 ? (position - g.origin[a]) / g.spacing[a] : 0.0;
  const int k0 = std::clamp(static_cast<int>(std::floor(f)), 0, std::max(g.dims[a] - 2, 0));
  const int k1 = std::min(k0 + 1, g.dims[a] - 1);
  const double w = std::clamp(f - k0, 0.0, 1.0);
  ContextObject o;
  o.kind = ContextObject::Kind::Quad;
  o.label = label;
  o.opacity = static_cast<float>(s.opacity);
  o.lit = s.texture == scene::ContextTexture::Diffuse;
  ContextQuad& q = o.quad;
  q.width = g.dims[u];
  q.height = g.dims[v];
  q.values.resize(static_cast<std::size_t>(q.width) * static_cast<std::size_t>(q.height));
  for (int jv = 0; jv < q.height; ++jv) {
    for (int iu = 0; iu < q.width; ++iu) {
      glm::ivec3 i0(0), i1(0);
      i0[a] = k0;
      i1[a] = k1;
      i0[u] = i1[u] = iu;
      i0[v] = i1[v] = jv;
      const auto at = [&](const glm::ivec3& i) {
        return static_cast<double>(
            field[(static_cast<std::size_t>(i.z) * static_cast<std::size_t>(g.dims.y) +
                   static_cast<std::size_t>(i.y)) *
                      static_cast<std::size_t>(g.dims.x) +
                  static_cast<std::size_t>(i.x)]);
      };
      q.values[static_cast<std::size_t>(jv) * static_cast<std::size_t>(q.width) +
               static_cast<std::size_t>(iu)] = static_cast<float>((1.0 - w) * at(i0) + w * at(i1));
    }
  }
  glm::dvec3 origin = g.origin;
  origin[a] = position;
  q.origin = glm::vec3(origin);
  glm::dvec3 eu(0.0), ev(0.0);
  eu[u] = g.spacing[u] * (g.dims[u] - 1);
  ev[v] = g.spacing[v] * (g.dims[v] - 1);
  q.edgeU = glm::vec3(eu);
  q.edgeV = glm::vec3(ev);
  q.mapping = mappingOf(s.colormap, s.colorRange.value_or(robustRange(q.values, s.field)));
  return o;
}

ContextObject plane(const scene::PlaneSettings& s, const std::string& label, double frameTime) {
  ContextObject o;
  o.kind = ContextObject::Kind::Quad;
  o.label = label;
  o.color = linear(s.color);
  o.opacity = static_cast<float>(s.opacity);
  o.lit = s.texture == scene::ContextTexture::Diffuse;
  ContextQuad& q = o.quad;
  q.origin = glm::vec3(s.origin);
  q.edgeU = glm::vec3(s.edgeU);
  q.edgeV = glm::vec3(s.edgeV);
  if (s.kind == scene::PlaneKind::Map) {
    OIIO::ImageBuf image(s.image.string());
    if (!image.read(0, 0, true, OIIO::TypeDesc::FLOAT))
      throw scene::DataError(s.image.string() + ": cannot read the map image (" + label +
                             "): " + image.geterror());
    const OIIO::ImageSpec& spec = image.spec();
    // The file's own sample type: spec() already says float, since we asked for floats.
    const OIIO::TypeDesc stored = image.nativespec().format;
    if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1)
      throw scene::DataError(s.image.string() + ": the map image is empty (" + label + ")");
    // 8- and 16-bit images are sRGB-encoded; float images (EXR) are linear already.
    const bool encoded = stored != OIIO::TypeDesc::FLOAT && stored != OIIO::TypeDesc::HALF;
    q.width = spec.width;
    q.height = spec.height;
    q.rgb.resize(static_cast<std::size_t>(spec.width) * static_cast<std::size_t>(spec.height));
    std::vector<float> pixel(static_cast<std::size_t>(spec.nchannels));
    for (int y = 0; y < spec.height; ++y) {
      for (int x = 0; x < spec.width; ++x) {
        image.getpixel(x, y, pixel.data(), spec.nchannels);
        glm::vec3 c(pixel[0], pixel[std::min(1, spec.nchannels - 1)],
                    pixel[std::min(2, spec.nchannels - 1)]);
        if (encoded) c = materials::srgbToLinear(c);
        // Row 0 is the image's top: it lies along t = 1, so north is up when edge_v is north.
        q.rgb[static_cast<std::size_t>(spec.height - 1 - y) * static_cast<std::size_t>(spec.width) +
              static_cast<std::size_t>(x)] = c;
      }
    }
  } else if (s.kind == scene::PlaneKind::Fault) {
    // The fault's own series on the same clock: the timestep nearest the frame's time (ties to
    // the earlier, as for the data), held at its first or last outside the series.
    const std::unique_ptr<scene::FieldReader> reader = scene::makeFieldReader(s.data);
    const auto count = static_cast<std::int64_t>(reader->timestepCount());
    const auto k = static_cast<std::size_t>(std::clamp<std::int64_t>(
        scene::nearestTimestep(frameTime, s.data.timeStart, s.data.timeStep), 0, count - 1));
    const scene::FieldFrame frame = reader->read(k);
    if (!frame.grid || frame.grid->dims.z != 1 || frame.components != 1)
      throw scene::DataError(label +
                             ".data: a fault plane needs one scalar per cell of a "
                             "nx × ny × 1 grid");
    q.width = frame.grid->dims.x;
    q.height = frame.grid->dims.y;
    q.values = frame.values;
    q.mapping = mappingOf(s.colormap, s.colorRange.value_or(robustRange(q.values, "")));
  }
  return o;
}

}  // namespace

namespace {

// Bilinear interpolation of a width × height image at continuous sample coordinates (fx, fy),
// each already clamped to [0, size − 1].
template <class T>
T bilinear(const std::vector<T>& image, int width, int height, float fx, float fy) {
  const int x0 = std::min(static_cast<int>(fx), std::max(width - 2, 0));
  const int y0 = std::min(static_cast<int>(fy), std::max(height - 2, 0));
  const int x1 = std::min(x0 + 1, width - 1);
  const int y1 = std::min(y0 + 1, height - 1);
  const float wx = fx - static_cast<float>(x0);
  const float wy = fy - static_cast<float>(y0);
  const auto at = [&](int x, int y) {
    return image[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                 static_cast<std::size_t>(x)];
  };
  return (1.0f - wy) * ((1.0f - wx) * at(x0, y0) + wx * at(x1, y0)) +
         wy * ((1.0f - wx) * at(x0, y1) + wx * at(x1, y1));
}

}  // namespace

glm::vec3 ContextQuad::colorAt(glm::vec2 st, const glm::vec3& fallback) const {
  st = glm::clamp(st, glm::vec2(0.0f), glm::vec2(1.0f));
  if (!values.empty()) {
    // Corner samples: sample i sits at s = i / (width − 1).
    const float value = bilinear(values, width, height, st.x * static_cast<float>(width - 1),
                                 st.y * static_cast<float>(height - 1));
    return std::isfinite(value) ? mapping(value) : fallback;
  }
  if (!rgb.empty()) {
    // Texel-centred: texel i covers s in [i / width, (i + 1) / width].
    const auto centred = [](float s, int size) {
      return std::clamp(s * static_cast<float>(size) - 0.5f, 0.0f, static_cast<float>(size - 1));
    };
    return bilinear(rgb, width, height, centred(st.x, width), centred(st.y, height));
  }
  return fallback;
}

glm::vec2 quadCoordinates(const ContextQuad& quad, const glm::vec3& p) {
  // The normal equations of p − origin = s·u + t·v, exact for edges at any angle.
  const glm::vec3 d = p - quad.origin;
  const float uu = glm::dot(quad.edgeU, quad.edgeU);
  const float uv = glm::dot(quad.edgeU, quad.edgeV);
  const float vv = glm::dot(quad.edgeV, quad.edgeV);
  const float du = glm::dot(d, quad.edgeU);
  const float dv = glm::dot(d, quad.edgeV);
  const float det = uu * vv - uv * uv;
  if (!(det > 0.0f)) return glm::vec2(0.0f);
  return {(du * vv - dv * uv) / det, (dv * uu - du * uv) / det};
}

glm::vec3 ContextObject::colorAt(std::uint32_t primitive, glm::vec2 uv, const glm::vec3& p) const {
  switch (kind) {
    case Kind::Mesh:
      if (!vertexColors.empty() && primitive < mesh.triangles.size()) {
        const glm::uvec3& t = mesh.triangles[primitive];
        return (1.0f - uv.x - uv.y) * vertexColors[t.x] + uv.x * vertexColors[t.y] +
               uv.y * vertexColors[t.z];
      }
      return color;
    case Kind::Quad:
      return quad.colorAt(quadCoordinates(quad, p), color);
    case Kind::Tubes:
      break;
  }
  return color;
}

glm::vec3 ContextObject::shadingNormal(std::uint32_t primitive, glm::vec2 uv,
                                       const glm::vec3& geometricNormal) const {
  if (kind != Kind::Mesh || mesh.normals.empty() || primitive >= mesh.triangles.size())
    return geometricNormal;
  const glm::uvec3& t = mesh.triangles[primitive];
  const glm::vec3 n = (1.0f - uv.x - uv.y) * mesh.normals[t.x] + uv.x * mesh.normals[t.y] +
                      uv.y * mesh.normals[t.z];
  const float length = glm::length(n);
  if (!(length > 0.0f)) return geometricNormal;
  // The interpolated normal on the side the geometric one faces, so that turning the geometric
  // normal towards the viewer turns this one too.
  return glm::dot(n, geometricNormal) < 0.0f ? -n / length : n / length;
}

std::vector<ContextObject> buildContext(const scene::Scene& resolved,
                                        const scene::VectorField& data,
                                        const scene::VectorField& glyphs) {
  const scene::ContextSettings& c = resolved.context;
  const double glyphSize = resolved.glyphs.size.value_or(1.0);
  std::vector<ContextObject> out;
  for (std::size_t i = 0; i < c.isosurfaces.size(); ++i)
    out.push_back(isosurface(c.isosurfaces[i], "context.isosurface[" + std::to_string(i) + "]",
                             data, glyphs));
  for (std::size_t i = 0; i < c.lattices.size(); ++i)
    out.push_back(lattice(c.lattices[i], "context.lattice[" + std::to_string(i) + "]", data, glyphs,
                          glyphSize));
  if (c.box.enabled) out.push_back(box(c.box, data, glyphSize));
  if (const std::optional<AxesLayout> axes = axesLayoutFor(resolved, data))
    for (ContextObject& o : axesObjects(*axes, c.axes, glyphSize)) out.push_back(std::move(o));
  for (std::size_t i = 0; i < c.slices.size(); ++i)
    out.push_back(slice(c.slices[i], "context.slice[" + std::to_string(i) + "]", data, glyphs));
  for (std::size_t i = 0; i < c.planes.size(); ++i)
    out.push_back(plane(c.planes[i], "context.plane[" + std::to_string(i) + "]", data.time));
  return out;
}

}  // namespace gt::frame
