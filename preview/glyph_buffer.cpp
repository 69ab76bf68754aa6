#include "preview/glyph_buffer.h"

#include <epoxy/gl.h>

#include <cstddef>

#include "preview/gl_context.h"

namespace gt::preview {

std::vector<GpuGlyph> interleave(const scene::GlyphSet& glyphs) {
  std::vector<GpuGlyph> out(glyphs.count());
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = {glyphs.center[i], glyphs.direction[i], glyphs.magnitude[i], glyphs.size[i],
              glyphs.color[i]};
  }
  return out;
}

GlyphBuffer::GlyphBuffer(const scene::GlyphSet& glyphs) {
  glGenVertexArrays(1, &vertexArray_);
  glGenBuffers(1, &buffer_);
  glBindVertexArray(vertexArray_);
  glBindBuffer(GL_ARRAY_BUFFER, buffer_);
  constexpr auto kStride = static_cast<GLsizei>(sizeof(GpuGlyph));
  const auto at = [](std::size_t offset) { return reinterpret_cast<const void*>(offset); };
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, kStride, at(offsetof(GpuGlyph, center)));
  glEnableVertexAttribArray(1);
  glVertexAttribIPointer(1, 1, GL_UNSIGNED_INT, kStride, at(offsetof(GpuGlyph, direction)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, kStride, at(offsetof(GpuGlyph, magnitude)));
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 1, GL_FLOAT, GL_FALSE, kStride, at(offsetof(GpuGlyph, size)));
  glEnableVertexAttribArray(4);
  glVertexAttribIPointer(4, 1, GL_UNSIGNED_INT, kStride, at(offsetof(GpuGlyph, color)));
  for (GLuint a = 0; a < 5; ++a) glVertexAttribDivisor(a, 1);
  glBindVertexArray(0);
  upload(glyphs);
  checkGl("creating the glyph buffer");
}

GlyphBuffer::~GlyphBuffer() {
  glDeleteBuffers(1, &buffer_);
  glDeleteVertexArrays(1, &vertexArray_);
}

void GlyphBuffer::upload(const scene::GlyphSet& glyphs) {
  const std::vector<GpuGlyph> records = interleave(glyphs);
  glBindBuffer(GL_ARRAY_BUFFER, buffer_);
  const auto bytes = static_cast<GLsizeiptr>(records.size() * sizeof(GpuGlyph));
  if (records.size() > capacity_) {
    glBufferData(GL_ARRAY_BUFFER, bytes, records.data(), GL_STATIC_DRAW);
    capacity_ = records.size();
  } else if (!records.empty()) {
    glBufferSubData(GL_ARRAY_BUFFER, 0, bytes, records.data());
  }
  count_ = records.size();
  checkGl("uploading the glyphs");
}

void GlyphBuffer::draw() const {
  if (count_ == 0) return;
  glBindVertexArray(vertexArray_);
  glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(count_));
  glBindVertexArray(0);
}

}  // namespace gt::preview
