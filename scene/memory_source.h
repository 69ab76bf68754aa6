// memory: a vector field handed over as arrays in memory rather than read from files (the Python
// module's Scene.set_grid and set_points, docs/python.md). The arrays are what the npy reader
// would deliver from the same data (scene/npy_reader.h): float32 samples, C order, x fastest,
// NaN and Inf as they are. A float32 C-order array is referenced, not copied; the caller keeps
// it alive through `owner`. Anything else (float64, Fortran order, strided views) is narrowed
// or gathered once into a buffer that MemoryArray owns.
//
// | key     | default   | meaning                                        |
// |---------|-----------|------------------------------------------------|
// | spacing | [1, 1, 1] | grids: distance between grid points            |
// | origin  | [0, 0, 0] | grids: position of grid point (0, 0, 0)        |
//
// plus the time keys common to all file sources (time_start, time_step, time, timestep). A scene
// file cannot hold the arrays: toToml writes `source = "memory"` under a comment that says so,
// and rendering such a file without the arrays attached fails with a DataError.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "scene/field_reader.h"
#include "scene/scene.h"

namespace gt::scene {

// `count` floats at `data`, valid while `owner` lives.
struct MemoryArray {
  const float* data = nullptr;
  std::size_t count = 0;
  std::shared_ptr<const void> owner;

  // The one copy: `values` moved into an array that owns them.
  static MemoryArray owning(std::vector<float> values);
};

struct MemoryScalar {
  std::string name;
  MemoryArray values;  // one per point
};

// One timestep: 3 floats a point of vectors, and for scattered points 3 of positions.
struct MemoryTimestep {
  MemoryArray vectors;
  MemoryArray positions;  // empty for a grid
  std::vector<MemoryScalar> scalars;
};

class MemoryField {
 public:
  // Every timestep holds dims.x * dims.y * dims.z points. Throws std::invalid_argument when
  // a size disagrees (the caller has already checked its arguments' shapes).
  static std::shared_ptr<const MemoryField> grid(glm::ivec3 dims,
                                                 std::vector<MemoryTimestep> timesteps);
  // Scattered points; the point count may change from timestep to timestep, as in a series of
  // point tables.
  static std::shared_ptr<const MemoryField> points(std::vector<MemoryTimestep> timesteps);

  bool isGrid() const { return isGrid_; }
  glm::ivec3 dims() const { return dims_; }
  std::size_t timestepCount() const { return timesteps_.size(); }
  const std::vector<MemoryTimestep>& timesteps() const { return timesteps_; }
  // Timestep k as a reader delivers it; the grid placed by `settings`.
  FieldFrame read(std::size_t k, const MemorySettings& settings) const;
  // "a 8 x 6 x 4 grid, 3 timesteps": what toToml's comment says the scene was given.
  std::string description() const;

 private:
  MemoryField() = default;
  bool isGrid_ = false;
  glm::ivec3 dims_{0};
  std::vector<MemoryTimestep> timesteps_;
};

// The reader behind makeFieldReader for source = "memory"; throws DataError when no arrays are
// attached (a scene file that says source = "memory").
std::unique_ptr<FieldReader> openMemoryReader(const MemorySettings& settings);

}  // namespace gt::scene
