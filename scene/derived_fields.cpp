// Derived fields of thesis §1.2.4; the stencils, boundary rule and NaN rule are in the header.
#include "scene/derived_fields.h"

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>

#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>

namespace gt::scene {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Axis {
  std::size_t stride;  // distance between neighbours along the axis, in samples
  int n;               // samples along the axis
  double h;            // spacing
};

std::array<Axis, 3> axesOf(const GridGeometry& grid) {
  const auto nx = static_cast<std::size_t>(grid.dims.x);
  const auto ny = static_cast<std::size_t>(grid.dims.y);
  return {Axis{1, grid.dims.x, grid.spacing.x}, Axis{nx, grid.dims.y, grid.spacing.y},
          Axis{nx * ny, grid.dims.z, grid.spacing.z}};
}

void checkInput(const GridGeometry& grid, std::size_t size, const char* function) {
  if (grid.dims.x < 0 || grid.dims.y < 0 || grid.dims.z < 0) {
    throw std::invalid_argument(std::string(function) + ": negative grid dimensions");
  }
  if (size != grid.pointCount()) {
    throw std::invalid_argument(std::string(function) + ": " + std::to_string(size) +
                                " samples for a grid of " + std::to_string(grid.pointCount()) +
                                " points");
  }
}

// ∂f/∂x along `a` at linear index c, which sits at index q along the axis (header's table).
// T is double or glm::dvec3; `at(i)` reads sample i as T.
template <class T, class At>
T partial(const At& at, std::size_t c, int q, const Axis& a) {
  const std::size_t s = a.stride;
  if (a.n == 1) return T(0.0);
  if (a.n == 2) return (q == 0 ? at(c + s) - at(c) : at(c) - at(c - s)) / a.h;
  if (q == 0) return (-3.0 * at(c) + 4.0 * at(c + s) - at(c + 2 * s)) / (2.0 * a.h);
  if (q == a.n - 1) return (3.0 * at(c) - 4.0 * at(c - s) + at(c - 2 * s)) / (2.0 * a.h);
  return (at(c + s) - at(c - s)) / (2.0 * a.h);
}

// Calls out(c, d/dx, d/dy, d/dz) for every point with the partials of `at`, z-planes in
// parallel: each point's result depends on its own stencil only and lands in its own slot, so
// the output is the same for any thread count.
template <class T, class At, class Out>
void forEachPartials(const GridGeometry& grid, const At& at, const Out& out) {
  const std::array<Axis, 3> axes = axesOf(grid);
  const auto plane = static_cast<std::size_t>(grid.dims.x) * static_cast<std::size_t>(grid.dims.y);
  tbb::parallel_for(0, grid.dims.z, [&](int k) {
    std::size_t c = static_cast<std::size_t>(k) * plane;
    for (int j = 0; j < grid.dims.y; ++j) {
      for (int i = 0; i < grid.dims.x; ++i, ++c) {
        out(c, partial<T>(at, c, i, axes[0]), partial<T>(at, c, j, axes[1]),
            partial<T>(at, c, k, axes[2]));
      }
    }
  });
}

bool finite3(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

std::vector<glm::mat3> jacobian(const GridGeometry& grid, std::span<const glm::vec3> vectors) {
  checkInput(grid, vectors.size(), "jacobian");
  std::vector<glm::mat3> result(vectors.size());
  const auto at = [&](std::size_t i) { return glm::dvec3(vectors[i]); };
  forEachPartials<glm::dvec3>(
      grid, at,
      [&](std::size_t c, const glm::dvec3& dx, const glm::dvec3& dy, const glm::dvec3& dz) {
        result[c] = finite3(vectors[c]) ? glm::mat3(glm::vec3(dx), glm::vec3(dy), glm::vec3(dz))
                                        : glm::mat3(glm::vec3(static_cast<float>(kNaN)),
                                                    glm::vec3(static_cast<float>(kNaN)),
                                                    glm::vec3(static_cast<float>(kNaN)));
      });
  return result;
}

std::vector<glm::vec3> curl(const GridGeometry& grid, std::span<const glm::vec3> vectors) {
  checkInput(grid, vectors.size(), "curl");
  std::vector<glm::vec3> result(vectors.size());
  const auto at = [&](std::size_t i) { return glm::dvec3(vectors[i]); };
  forEachPartials<glm::dvec3>(
      grid, at,
      [&](std::size_t c, const glm::dvec3& dx, const glm::dvec3& dy, const glm::dvec3& dz) {
        result[c] = finite3(vectors[c])
                        ? glm::vec3(glm::dvec3(dy.z - dz.y, dz.x - dx.z, dx.y - dy.x))
                        : glm::vec3(static_cast<float>(kNaN));
      });
  return result;
}

std::vector<float> divergence(const GridGeometry& grid, std::span<const glm::vec3> vectors) {
  checkInput(grid, vectors.size(), "divergence");
  std::vector<float> result(vectors.size());
  const auto at = [&](std::size_t i) { return glm::dvec3(vectors[i]); };
  forEachPartials<glm::dvec3>(
      grid, at,
      [&](std::size_t c, const glm::dvec3& dx, const glm::dvec3& dy, const glm::dvec3& dz) {
        result[c] = static_cast<float>(finite3(vectors[c]) ? dx.x + dy.y + dz.z : kNaN);
      });
  return result;
}

std::vector<glm::vec3> gradient(const GridGeometry& grid, std::span<const float> scalars) {
  checkInput(grid, scalars.size(), "gradient");
  std::vector<glm::vec3> result(scalars.size());
  const auto at = [&](std::size_t i) { return static_cast<double>(scalars[i]); };
  forEachPartials<double>(grid, at, [&](std::size_t c, double dx, double dy, double dz) {
    result[c] = std::isfinite(scalars[c]) ? glm::vec3(glm::dvec3(dx, dy, dz))
                                          : glm::vec3(static_cast<float>(kNaN));
  });
  return result;
}

std::vector<glm::vec3> magnitudeGradient(const GridGeometry& grid,
                                         std::span<const glm::vec3> vectors) {
  checkInput(grid, vectors.size(), "magnitudeGradient");
  // In double: squaring float components leaves float range below ~1e-19 and above ~1e19
  // (filters.cpp's magnitudeOf has the same reason).
  std::vector<double> magnitude(vectors.size());
  for (std::size_t i = 0; i < vectors.size(); ++i) {
    magnitude[i] = glm::length(glm::dvec3(vectors[i]));
  }
  std::vector<glm::vec3> result(vectors.size());
  const auto at = [&](std::size_t i) { return magnitude[i]; };
  forEachPartials<double>(grid, at, [&](std::size_t c, double dx, double dy, double dz) {
    result[c] = std::isfinite(magnitude[c]) ? glm::vec3(glm::dvec3(dx, dy, dz))
                                            : glm::vec3(static_cast<float>(kNaN));
  });
  return result;
}

}  // namespace gt::scene
