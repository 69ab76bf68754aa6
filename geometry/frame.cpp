#include "geometry/frame.h"

#include <cmath>

namespace gt::geometry {

Frame frameAround(const glm::vec3& axis) {
  const float sign = std::copysign(1.0f, axis.z);
  const float a = -1.0f / (sign + axis.z);
  const float b = axis.x * axis.y * a;
  return {glm::vec3(1.0f + sign * axis.x * axis.x * a, sign * b, -sign * axis.x),
          glm::vec3(b, sign + axis.y * axis.y * a, -axis.y), axis};
}

}  // namespace gt::geometry
