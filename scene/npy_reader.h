// npy: NumPy .npy arrays (format versions 1.0, 2.0 and 3.0), as np.save writes them: float32 or
// float64 of either byte order, C or Fortran order. The array's shape says what it holds:
//
// | components | shape                | holds                                              |
// |------------|----------------------|----------------------------------------------------|
// | 3          | (nz, ny, nx, 3)      | one timestep of vectors on a grid, x fastest       |
// | 3          | (nt, nz, ny, nx, 3)  | nt timesteps of vectors on a grid                  |
// | 3          | (N, 6)               | one timestep of N scattered points x, y, z, vx, vy, vz |
// | 1          | (nz, ny, nx)         | one timestep of a scalar volume                    |
// | 1          | (nt, nz, ny, nx)     | nt timesteps of a scalar volume                    |
//
// A numbered series of files (scene/file_series.h) holds one file per timestep (or nt per
// file, the same nt in every file). Every grid file of a series must have the same shape; a
// point table may change its point count from file to file. Fortran order is read back as the
// same logical array (a[z, y, x, c] is a[z, y, x, c] either way); note that an (nt, ...) array in
// Fortran order interleaves its timesteps, so each timestep read streams the whole file.
//
// | key        | default   | meaning                                                       |
// |------------|-----------|---------------------------------------------------------------|
// | file       | —         | the .npy file, or a printf pattern "v_%04d.npy"               |
// | components | 3         | 3: vectors; 1: a scalar volume                                |
// | spacing    | [1, 1, 1] | grids: distance between grid points (.npy has no geometry)    |
// | origin     | [0, 0, 0] | grids: position of grid point (0, 0, 0)                       |
// | first      | 0         | number of the series' first file                              |
// | stride     | 1         | numbers advance by this per file                              |
// | count      | scan      | number of files; by default up to the last one present        |
// | time_start | 0         | time of timestep 0 (common to all file sources)               |
// | time_step  | 1         | time between timesteps                                        |
// | time       | —         | render the timestep nearest this time ...                     |
// | timestep   | 0         | ... or this timestep (0-based); the default without `time`    |
//
// float64 is narrowed to float; NaN and Inf samples are delivered as they are.
//
//   [data]
//   source = "npy"
//   file = "velocity_%03d.npy"
//   spacing = [50.0, 50.0, 25.0]
//   origin = [0.0, 0.0, -2000.0]
//   time_step = 0.1
//   timestep = 40
#pragma once

#include <memory>

#include "scene/field_reader.h"
#include "scene/scene.h"

namespace gt::scene {

// Opens and checks every file of `settings` (paths already resolved); throws DataError.
std::unique_ptr<FieldReader> openNpyReader(const NpySettings& settings);

}  // namespace gt::scene
