#include "scene/filter_chain.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>

#include "scene/derived_fields.h"
#include "scene/field_reader.h"
#include "scene/glyph_subset.h"

namespace gt::scene {
namespace {

const GridGeometry& requireGrid(const VectorField& data, const std::string& what) {
  if (!data.grid)
    throw DataError("data: " + what +
                    " needs a regular grid (neighbours to difference); scattered points have "
                    "none; allowed with raw, npy grids, VTK STRUCTURED_POINTS and the quake");
  return *data.grid;
}

template <class F>
std::vector<float> perPoint(std::size_t n, F&& f) {
  std::vector<float> out(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) { out[i] = f(i); });
  return out;
}

float lengthOf(const glm::vec3& v) {
  return static_cast<float>(glm::length(glm::dvec3(v)));
}

std::vector<float> lengths(const std::vector<glm::vec3>& v) {
  return perPoint(v.size(), [&](std::size_t i) { return lengthOf(v[i]); });
}

}  // namespace

bool isSignedQuantity(const std::string& name) {
  return name == "x" || name == "y" || name == "z" || name == "divergence";
}

FilterChain::FilterChain(const Scene& scene)
    : scene_(scene), source_(makeDataSource(scene.data)), series_(*source_, scene.data) {}

FrameTime FilterChain::frameTime(std::optional<std::int64_t> timestep) const {
  DataSettings data = scene_.data;
  if (timestep) data.timestep = timestep;
  return resolveFrameTime(data, *source_);
}

std::vector<float> evaluateQuantity(const std::string& name, const VectorField& glyphs,
                                    const VectorField& data) {
  const std::vector<glm::vec3>& v = glyphs.vectors;
  if (name == "magnitude") return lengths(v);
  if (name == "x" || name == "y" || name == "z") {
    const int axis = name[0] - 'x';
    return perPoint(v.size(), [&](std::size_t i) { return v[i][axis]; });
  }
  if (name == "divergence") return divergence(requireGrid(data, "divergence"), data.vectors);
  if (name == "curl") return lengths(curl(requireGrid(data, "curl"), data.vectors));
  if (name == "gradient")
    return lengths(magnitudeGradient(requireGrid(data, "gradient"), data.vectors));
  for (const NamedScalar& s : data.scalars)
    if (s.name == name) return s.values;
  std::string present;
  for (const NamedScalar& s : data.scalars)
    present += (present.empty() ? "" : ", ") + ("\"" + s.name + "\"");
  throw DataError("glyphs: no quantity named \"" + name +
                  "\"; allowed: " + std::string(kQuantityNames) +
                  (present.empty() ? " (this file has none)" : " (this file has " + present + ")"));
}

FilteredField FilterChain::run(std::optional<std::int64_t> timestep) {
  return runAt(frameTime(timestep));
}

FilteredField FilterChain::runAtTime(double time) {
  DataSettings data = scene_.data;
  data.timestep.reset();
  data.time = time;
  return runAt(resolveFrameTime(data, *source_));
}

FilteredField FilterChain::runAt(const FrameTime& ft) {
  const std::shared_ptr<const VectorField> data = series_.data(ft);
  FilteredField out;
  out.time = ft;
  out.data = data;
  out.field = *data;
  VectorField& f = out.field;
  f.time = ft.time;

  const FilterSettings& filters = scene_.filters;
  switch (filters.orientation) {
    case OrientationSource::Velocity:
      break;
    case OrientationSource::Acceleration:
      f.vectors = series_.acceleration(ft);
      break;
    case OrientationSource::Displacement:
      f.vectors = series_.displacement(ft);
      break;
    case OrientationSource::Curl:
      f.vectors = curl(requireGrid(*data, "orientation = \"curl\""), data->vectors);
      break;
    case OrientationSource::MagnitudeGradient:
      f.vectors = magnitudeGradient(requireGrid(*data, "orientation = \"magnitude_gradient\""),
                                    data->vectors);
      break;
  }
  if (filters.displace > 0.0) {
    const std::vector<glm::vec3> displacement =
        filters.orientation == OrientationSource::Displacement ? f.vectors
                                                               : series_.displacement(ft);
    const float gain = static_cast<float>(filters.displace);
    tbb::parallel_for(std::size_t{0}, f.positions.size(),
                      [&](std::size_t i) { f.positions[i] += gain * displacement[i]; });
  }

  const GlyphSettings& g = scene_.glyphs;
  switch (g.scale) {
    case ScaleMapping::LinearHistory: {
      // §2.5.3 extrapolates the data's own history: all three steps read the data's vectors.
      out.scaleInput = evaluateQuantity(g.scaleBy, *data, *data);
      const auto two = series_.before(ft, 2);
      const auto one = series_.before(ft, 1);
      out.twoBack = evaluateQuantity(g.scaleBy, *two, *two);
      out.oneBack = evaluateQuantity(g.scaleBy, *one, *one);
      break;
    }
    case ScaleMapping::OrientationDifference: {
      const auto one = series_.before(ft, 1);
      out.scaleInput = evaluateQuantity(g.scaleBy, f, *data);
      out.history = perPoint(f.vectors.size(), [&](std::size_t i) {
        return orientationDifferenceVisibility(one->vectors[i], data->vectors[i],
                                               g.orientationDifference);
      });
      break;
    }
    default:
      out.scaleInput = evaluateQuantity(g.scaleBy, f, *data);
      break;
  }
  if (!subset_) {
    // Chosen once, from the points' indices and positions as read: a grid's positions are the
    // same at every timestep; moving scattered points are thinned as they are at timestep 0,
    // whichever frame comes first.
    const bool moving = !data->grid && g.subsample.method == SubsampleMethod::Uniform &&
                        source_->timestepCount().value_or(1) > 1;
    const auto geometry = moving ? series_.data(frameTime(0)) : data;
    subset_ =
        std::make_shared<const std::vector<std::uint8_t>>(glyphSubset(g, scene_.seed, *geometry));
  }
  if (!subset_->empty() && subset_->size() != f.positions.size())
    throw DataError("glyphs: the subset was chosen over " + std::to_string(subset_->size()) +
                    " points, but this frame has " + std::to_string(f.positions.size()) +
                    "; stride and subsample need the same points in every frame");
  out.subset = subset_;
  out.colorValue = g.colorBy == g.scaleBy && g.scale != ScaleMapping::LinearHistory
                       ? out.scaleInput
                       : evaluateQuantity(g.colorBy, f, *data);
  return out;
}

}  // namespace gt::scene
