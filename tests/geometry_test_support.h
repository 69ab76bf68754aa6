// Double-precision helpers shared by the geometry property suites (test_geometry*.cpp): seeded
// random directions and points, float/double conversion, and a Gram–Schmidt basis kept apart
// from geometry::frameAround so that a frame bug cannot hide a shape bug.
#pragma once

#include <array>
#include <cmath>
#include <random>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "geometry/ray.h"

namespace gt::geometry::reference {

using glm::dvec3;
using Rng = std::mt19937;

inline dvec3 toDouble(const glm::vec3& v) {
  return dvec3(v.x, v.y, v.z);
}

inline glm::vec3 toFloat(const dvec3& v) {
  return glm::vec3(static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z));
}

inline double uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline dvec3 randomUnit(Rng& rng) {
  std::normal_distribution<double> normal;
  for (;;) {
    const dvec3 v(normal(rng), normal(rng), normal(rng));
    const double length = glm::length(v);
    if (length > 1e-6) return v / length;
  }
}

inline dvec3 randomInBall(Rng& rng) {
  return randomUnit(rng) * std::cbrt(uniform(rng, 0.0, 1.0));
}

// Two unit vectors completing `axis` to an orthonormal basis.
inline std::array<dvec3, 2> perpendiculars(const dvec3& axis) {
  const dvec3 seed = std::abs(axis.x) < 0.6 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
  const dvec3 u = glm::normalize(seed - glm::dot(seed, axis) * axis);
  return {u, glm::cross(axis, u)};
}

inline dvec3 pointAt(const Ray& ray, double t) {
  return toDouble(ray.origin) + t * toDouble(ray.direction);
}

}  // namespace gt::geometry::reference
