// A vector field sampled at one instant: what a data source hands to the filters.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace gt::scene {

// A regular grid: point (i, j, k) sits at origin + (i, j, k) * spacing, with i fastest in memory.
struct GridGeometry {
  glm::ivec3 dims{0};
  glm::dvec3 origin{0.0};
  glm::dvec3 spacing{1.0};

  std::size_t pointCount() const {
    return static_cast<std::size_t>(dims.x) * static_cast<std::size_t>(dims.y) *
           static_cast<std::size_t>(dims.z);
  }
  glm::dvec3 position(int i, int j, int k) const { return origin + glm::dvec3(i, j, k) * spacing; }
  glm::ivec3 index(std::size_t linear) const {
    const auto nx = static_cast<std::size_t>(dims.x);
    const auto ny = static_cast<std::size_t>(dims.y);
    return {static_cast<int>(linear % nx), static_cast<int>((linear / nx) % ny),
            static_cast<int>(linear / (nx * ny))};
  }
};

// A named per-point scalar that comes with the data: a VTK SCALARS array, a table column.
struct NamedScalar {
  std::string name;
  std::vector<float> values;  // one per point

  bool operator==(const NamedScalar&) const = default;
};

struct VectorField {
  std::vector<glm::vec3> positions;  // one per sample point
  std::vector<glm::vec3> vectors;    // same length; may hold NaN, Inf or zero
  std::optional<GridGeometry> grid;  // set for regular grids (jitter needs the cell size)
  std::vector<NamedScalar> scalars;  // extra per-point scalars from the file, same length
  double time = 0.0;
};

// The source of a time-dependent vector field. Time runs on the axis
// time(k) = data.time_start + k * data.time_step: a file source holds timesteps 0 .. count-1
// of it; an analytic source is defined at every time and has no count.
class DataSource {
 public:
  virtual ~DataSource() = default;
  // Number of timesteps; nullopt for an analytic source.
  virtual std::optional<std::size_t> timestepCount() const = 0;
  // Timestep k: for a file source k < timestepCount(), for an analytic one any k.
  virtual VectorField timestep(std::int64_t k) const = 0;
  // The field at any time: analytic sources only (file sources throw std::logic_error).
  virtual VectorField sample(double time) const = 0;
  // File sources whose files record each timestep's time: those times (FieldReader).
  virtual std::vector<double> recordedTimes() const { return {}; }
};

}  // namespace gt::scene
