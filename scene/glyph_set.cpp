#include "scene/glyph_set.h"

namespace gt::scene {

void GlyphSet::reserve(std::size_t n) {
  center.reserve(n);
  direction.reserve(n);
  magnitude.reserve(n);
  size.reserve(n);
  color.reserve(n);
  sourceIndex.reserve(n);
}

void GlyphSet::push(const glm::vec3& c, const glm::vec3& dir, float mag, float sz,
                    const glm::vec3& col, std::uint32_t src) {
  center.push_back(c);
  direction.push_back(dir);
  magnitude.push_back(mag);
  size.push_back(sz);
  color.push_back(col);
  sourceIndex.push_back(src);
}

std::size_t GlyphSet::bytes() const {
  return center.capacity() * sizeof(glm::vec3) + direction.capacity() * sizeof(glm::vec3) +
         magnitude.capacity() * sizeof(float) + size.capacity() * sizeof(float) +
         color.capacity() * sizeof(glm::vec3) + sourceIndex.capacity() * sizeof(std::uint32_t);
}

}  // namespace gt::scene
