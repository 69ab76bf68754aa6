// The glyph set on the GPU: one 28-byte instance per glyph, the scene::GlyphSet record
// interleaved as it is (centre, octahedral direction, |v|, size, sRGB8 + alpha8 colour), so the
// preview and the tracer draw the same glyphs from the same data with no second loader.
// GlyphSea needed 256 bytes per glyph (thesis §5.2.1); the issue asks for at most 32.
//
//   preview::GlyphBuffer buffer(frame.glyphs);  // needs a current GL context
//   buffer.draw();                              // 4-vertex strips, one per instance
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "scene/glyph_set.h"

namespace gt::preview {

struct GpuGlyph {
  glm::vec3 center;
  std::uint32_t direction;  // scene::encodeDirection
  float magnitude;
  float size;
  std::uint32_t color;  // scene::packColor
};
static_assert(sizeof(GpuGlyph) == 28, "the instance record is 28 bytes");
inline constexpr std::size_t kGpuBytesPerGlyph = sizeof(GpuGlyph);

// The interleaved records of a glyph set.
std::vector<GpuGlyph> interleave(const scene::GlyphSet& glyphs);

class GlyphBuffer {
 public:
  explicit GlyphBuffer(const scene::GlyphSet& glyphs);
  ~GlyphBuffer();
  GlyphBuffer(const GlyphBuffer&) = delete;
  GlyphBuffer& operator=(const GlyphBuffer&) = delete;

  // Replaces the instances (a new frame); reuses the buffer when it is large enough.
  void upload(const scene::GlyphSet& glyphs);
  void draw() const;  // binds the vertex array and draws every instance
  std::size_t count() const { return count_; }
  std::size_t gpuBytes() const { return count_ * kGpuBytesPerGlyph; }

 private:
  unsigned vertexArray_ = 0;
  unsigned buffer_ = 0;
  std::size_t count_ = 0;
  std::size_t capacity_ = 0;
};

}  // namespace gt::preview
