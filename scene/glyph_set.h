// The glyph set: one record per drawn glyph, structure-of-arrays, built from a vector field by
// the filters in scene/filters.h. The tracer and the GL preview both consume it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace gt::scene {

struct GlyphSet {
  std::vector<glm::vec3> center;
  std::vector<glm::vec3> direction;  // unit, or exactly zero for a zero vector (isotropic glyph)
  std::vector<float> magnitude;      // |v|
  std::vector<float> size;           // major radius, world units
  std::vector<glm::vec3> color;      // linear RGB
  std::vector<std::uint32_t> sourceIndex;  // index of the data point it came from

  std::size_t count() const { return center.size(); }
  void reserve(std::size_t n);
  void push(const glm::vec3& c, const glm::vec3& dir, float mag, float sz, const glm::vec3& col,
            std::uint32_t src);
  std::size_t bytes() const;
};

}  // namespace gt::scene
