// The one interface behind every data-file reader (raw, npy, vtk, table, hdf5, xdmf), and the data
// source that turns a reader's timesteps into the vector field the filters take.
//
// A reader opens and checks its files when it is constructed (headers, sizes, the series'
// numbering), so a bad file fails before any rendering starts; read(k) then loads one timestep
// and nothing else: a frame keeps only the timesteps it needs resident.
//
// Every problem is a DataError whose message starts with the file (and, for text formats, the
// line), says what is wrong and what was expected, e.g.
//   vx_%04d.bin: timestep 7 (vx_0007.bin) is missing; the series has numbers 0 to 12
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "scene/scene.h"
#include "scene/vector_field.h"

namespace gt::scene {

class DataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One timestep as a reader delivers it.
struct FieldFrame {
  std::optional<GridGeometry> grid;  // a regular grid: points implied, i fastest
  std::vector<glm::vec3> positions;  // scattered points (empty for grids)
  int components = 3;                // 3: vectors, 1: a scalar volume
  std::vector<float> values;         // pointCount() * components, point-major; float64 narrowed
  std::vector<NamedScalar> scalars;  // extra per-point scalars

  std::size_t pointCount() const { return grid ? grid->pointCount() : positions.size(); }
};

class FieldReader {
 public:
  virtual ~FieldReader() = default;
  // Number of timesteps the files hold (at least 1).
  virtual std::size_t timestepCount() const = 0;
  // Loads timestep k < timestepCount(); throws DataError for a bad or truncated file.
  virtual FieldFrame read(std::size_t timestep) const = 0;
  // The time of each timestep as the files record it (Gadget's Header/Time, an XDMF Temporal
  // collection's <Time>), or empty: the scene's clock, time_start + k * time_step.
  virtual std::vector<double> recordedTimes() const { return {}; }
};

// The reader that DataSettings names (source raw, npy, vtk, table, hdf5 or xdmf).
std::unique_ptr<FieldReader> makeFieldReader(const DataSettings& settings);

}  // namespace gt::scene
