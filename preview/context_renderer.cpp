#include "preview/context_renderer.h"

#include <epoxy/gl.h>

#include <cmath>
#include <cstddef>
#include <numbers>

#include <glm/geometric.hpp>

#include "geometry/frame.h"
#include "materials/colormap.h"
#include "preview/gl_context.h"
#include "preview/gl_program.h"
#include "preview/glsl_sources.h"

namespace gt::preview {
namespace {

// Balls at tube vertices close the joints: this many rings of kTubeSides quads.
constexpr int kBallRings = 4;

void pushTriangle(std::vector<ContextVertex>& out, const ContextVertex& a, const ContextVertex& b,
                  const ContextVertex& c) {
  out.push_back(a);
  out.push_back(b);
  out.push_back(c);
}

void tube(std::vector<ContextVertex>& out, const glm::vec3& a, const glm::vec3& b, float radius,
          const glm::vec3& color) {
  const glm::vec3 axis = b - a;
  const float length = glm::length(axis);
  if (!(length > 0.0f)) return;
  const geometry::Frame f = geometry::frameAround(axis / length);
  const auto ring = [&](int k) {
    const float phi = 2.0f * std::numbers::pi_v<float> * static_cast<float>(k) / kTubeSides;
    return std::cos(phi) * f.tangent + std::sin(phi) * f.bitangent;
  };
  for (int k = 0; k < kTubeSides; ++k) {
    const glm::vec3 n0 = ring(k), n1 = ring(k + 1);
    const ContextVertex a0{a + radius * n0, n0, color, {}}, a1{a + radius * n1, n1, color, {}};
    const ContextVertex b0{b + radius * n0, n0, color, {}}, b1{b + radius * n1, n1, color, {}};
    pushTriangle(out, a0, b0, b1);
    pushTriangle(out, a0, b1, a1);
  }
}

void ball(std::vector<ContextVertex>& out, const glm::vec3& c, float radius,
          const glm::vec3& color) {
  const auto at = [&](int ring, int k) {
    const float theta = std::numbers::pi_v<float> * static_cast<float>(ring) / kBallRings;
    const float phi = 2.0f * std::numbers::pi_v<float> * static_cast<float>(k) / kTubeSides;
    const glm::vec3 n(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                      std::cos(theta));
    return ContextVertex{c + radius * n, n, color, {}};
  };
  for (int r = 0; r < kBallRings; ++r)
    for (int k = 0; k < kTubeSides; ++k) {
      pushTriangle(out, at(r, k), at(r + 1, k), at(r + 1, k + 1));
      pushTriangle(out, at(r, k), at(r + 1, k + 1), at(r, k + 1));
    }
}

}  // namespace

std::vector<ContextVertex> contextTriangles(const frame::ContextObject& o) {
  std::vector<ContextVertex> out;
  switch (o.kind) {
    case frame::ContextObject::Kind::Mesh: {
      const geometry::TriangleMesh& m = o.mesh;
      out.reserve(3 * m.triangleCount());
      for (const glm::uvec3& t : m.triangles) {
        const glm::vec3 facet = glm::normalize(
            glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]));
        for (int c = 0; c < 3; ++c) {
          const std::uint32_t v = t[c];
          const glm::vec3 n = m.normals.empty() ? facet : m.normals[v];
          const glm::vec3 color = o.vertexColors.empty() ? o.color : o.vertexColors[v];
          out.push_back({m.positions[v], n, color, {}});
        }
      }
      break;
    }
    case frame::ContextObject::Kind::Tubes: {
      const geometry::LatticeLines& l = o.tubes;
      for (const std::uint32_t s : l.segmentStarts)
        tube(out, l.vertices[s], l.vertices[s + 1], o.radius, o.color);
      for (const glm::vec3& v : l.vertices) ball(out, v, o.radius, o.color);
      break;
    }
    case frame::ContextObject::Kind::Quad: {
      const frame::ContextQuad& q = o.quad;
      const glm::vec3 n = glm::normalize(glm::cross(q.edgeU, q.edgeV));
      const ContextVertex v00{q.origin, n, o.color, {0, 0}};
      const ContextVertex v10{q.origin + q.edgeU, n, o.color, {1, 0}};
      const ContextVertex v11{q.origin + q.edgeU + q.edgeV, n, o.color, {1, 1}};
      const ContextVertex v01{q.origin + q.edgeV, n, o.color, {0, 1}};
      pushTriangle(out, v00, v10, v11);
      pushTriangle(out, v00, v11, v01);
      break;
    }
  }
  return out;
}

struct ContextRenderer::Batch {
  unsigned vertexArray = 0, buffer = 0, image = 0, colormap = 0;
  int vertices = 0;
  int colorSource = 0;
  glm::vec2 imageSize{1.0f};
  float colormapSize = 1.0f;
  glm::vec2 range{0.0f, 1.0f};
  bool lit = true;
  float opacity = 1.0f;
  ~Batch() {
    glDeleteTextures(1, &image);
    glDeleteTextures(1, &colormap);
    glDeleteBuffers(1, &buffer);
    glDeleteVertexArrays(1, &vertexArray);
  }
};

ContextRenderer::ContextRenderer() {
  program_ = std::make_unique<GlProgram>(
      std::vector<ShaderPiece>{
          {"preview/shaders/context.vert", glsl::preview_shaders_context_vert}},
      std::vector<ShaderPiece>{
          {"preview/shaders/depth_cue.glsl", glsl::preview_shaders_depth_cue_glsl},
          {"preview/shaders/context.frag", glsl::preview_shaders_context_frag}});
}

ContextRenderer::~ContextRenderer() = default;

namespace {

unsigned floatTexture(GLint internal, GLenum format, int width, int height, const void* data,
                      GLenum filter) {
  unsigned t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, internal, width, height, 0, format, GL_FLOAT, data);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, static_cast<GLint>(filter));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, static_cast<GLint>(filter));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return t;
}

}  // namespace

void ContextRenderer::upload(std::span<const frame::ContextObject> objects) {
  batches_.clear();
  for (const frame::ContextObject& o : objects) {
    const std::vector<ContextVertex> triangles = contextTriangles(o);
    if (triangles.empty()) continue;
    auto b = std::make_unique<Batch>();
    b->vertices = static_cast<int>(triangles.size());
    b->lit = o.lit;
    b->opacity = o.opacity;
    glGenVertexArrays(1, &b->vertexArray);
    glGenBuffers(1, &b->buffer);
    glBindVertexArray(b->vertexArray);
    glBindBuffer(GL_ARRAY_BUFFER, b->buffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(triangles.size() * sizeof(ContextVertex)),
                 triangles.data(), GL_STATIC_DRAW);
    constexpr auto kStride = static_cast<GLsizei>(sizeof(ContextVertex));
    const auto at = [](std::size_t offset) { return reinterpret_cast<const void*>(offset); };
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, kStride, at(offsetof(ContextVertex, position)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, kStride, at(offsetof(ContextVertex, normal)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, kStride, at(offsetof(ContextVertex, color)));
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, kStride, at(offsetof(ContextVertex, st)));
    glBindVertexArray(0);

    const frame::ContextQuad& q = o.quad;
    if (o.kind == frame::ContextObject::Kind::Quad && !q.values.empty()) {
      b->colorSource = 1;
      b->image = floatTexture(GL_R32F, GL_RED, q.width, q.height, q.values.data(), GL_LINEAR);
      b->imageSize = {static_cast<float>(q.width), static_cast<float>(q.height)};
      std::vector<glm::vec3> table;
      for (const glm::vec3& srgb : q.mapping.colormap->table())
        table.push_back(materials::srgbToLinear(srgb));
      b->colormap = floatTexture(GL_RGB32F, GL_RGB, static_cast<int>(table.size()), 1, table.data(),
                                 GL_LINEAR);
      b->colormapSize = static_cast<float>(table.size());
      b->range = {q.mapping.lo, q.mapping.hi};
    } else if (o.kind == frame::ContextObject::Kind::Quad && !q.rgb.empty()) {
      b->colorSource = 2;
      b->image = floatTexture(GL_RGB32F, GL_RGB, q.width, q.height, q.rgb.data(), GL_LINEAR);
      b->imageSize = {static_cast<float>(q.width), static_cast<float>(q.height)};
    }
    batches_.push_back(std::move(b));
  }
  checkGl("uploading the context objects");
}

bool ContextRenderer::hasTransparent() const {
  for (const auto& b : batches_)
    if (b->opacity < 1.0f) return true;
  return false;
}

void ContextRenderer::draw(bool transparent) const {
  const GlProgram& p = *program_;
  glUniform1i(p.uniform("uBlended"), transparent ? 1 : 0);
  glUniform1i(p.uniform("uImage"), 0);
  glUniform1i(p.uniform("uColormap"), 1);
  for (const auto& b : batches_) {
    if ((b->opacity < 1.0f) != transparent) continue;
    glUniform1i(p.uniform("uColorSource"), b->colorSource);
    glUniform2f(p.uniform("uImageSize"), b->imageSize.x, b->imageSize.y);
    glUniform1f(p.uniform("uColormapSize"), b->colormapSize);
    glUniform2f(p.uniform("uRange"), b->range.x, b->range.y);
    glUniform1i(p.uniform("uLit"), b->lit ? 1 : 0);
    glUniform1f(p.uniform("uOpacity"), b->opacity);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, b->image);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, b->colormap);
    glBindVertexArray(b->vertexArray);
    glDrawArrays(GL_TRIANGLES, 0, b->vertices);
  }
  glBindVertexArray(0);
  glActiveTexture(GL_TEXTURE0);
  checkGl("drawing the context objects");
}

}  // namespace gt::preview
