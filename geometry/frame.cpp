#include "geometry/frame.h"

namespace gt::geometry {

Frame frameAround(const glm::vec3& axis) {
  const float sign = axis.z >= 0.0f ? 1.0f : -1.0f;  // −0 as +0: see frame.h
  const float a = -1.0f / (sign + axis.z);
  const float b = axis.x * axis.y * a;
  return {glm::vec3(1.0f + sign * axis.x * axis.x * a, sign * b, -sign * axis.x),
          glm::vec3(b, sign + axis.y * axis.y * a, -axis.y), axis};
}

}  // namespace gt::geometry
