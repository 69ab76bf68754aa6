// An orthonormal frame around a unit vector, for textures that need a basis on the glyph
// (cross and ring textures, local axes of ellipsoids).
#pragma once

#include <glm/vec3.hpp>

namespace gt::geometry {

struct Frame {
  glm::vec3 tangent;
  glm::vec3 bitangent;
  glm::vec3 axis;
};

// Branchless construction of Duff et al., "Building an Orthonormal Basis, Revisited" (JCGT 2017),
// continuous everywhere except across axis.z = 0's sign change. `axis` must be unit length.
Frame frameAround(const glm::vec3& axis);

}  // namespace gt::geometry
