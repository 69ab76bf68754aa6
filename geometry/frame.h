// An orthonormal frame around a unit vector, for textures that need a basis on the glyph
// (cross and ring textures, local axes of ellipsoids). geometry/frame.glsl is its GLSL twin
// (the GL preview's one copy; tests/test_preview.cpp compares the two).
#pragma once

#include <glm/vec3.hpp>

namespace gt::geometry {

struct Frame {
  glm::vec3 tangent;
  glm::vec3 bitangent;
  glm::vec3 axis;
};

// Branchless construction of Duff et al., "Building an Orthonormal Basis, Revisited" (JCGT 2017),
// continuous everywhere except where axis.z changes sign. `axis` must be unit length.
//
// −0 counts as +0 (axis.z >= 0 picks the northern branch, not the sign bit as Duff's copysign
// does): a frame is a function of the vector, and (x, y, −0) is the same vector as (x, y, +0),
// e.g. a normal negated to face the ray. The comparison also means the same in GLSL, which does
// not promise to keep the sign of a zero through arithmetic, so the twin agrees by construction.
Frame frameAround(const glm::vec3& axis);

}  // namespace gt::geometry
