// raw: headerless binary grids, the AWP-ODC / SORD habit. float32 or float64 samples of either
// byte order on a regular grid with i (x) fastest, then j (y), then k (z); the vector components
// interleaved in one file (x y z x y z ...) or one file per component; each file holds one
// timestep (a numbered series, scene/file_series.h) or several back to back.
//
// | key          | default          | meaning                                                 |
// |--------------|------------------|---------------------------------------------------------|
// | file         | —                | one file, components interleaved (or a scalar volume)   |
// | files        | —                | one file per component, in x, y, z order (instead of    |
// |              |                  | `file`); each may be a printf pattern "vx_%04d.bin"     |
// | components   | 3                | 3: vectors; 1: a scalar volume                          |
// | type         | "float32"        | "float32" or "float64" (float64 is narrowed to float)   |
// | byte_order   | "little"         | "little" or "big"                                       |
// | dims         | —                | grid points [nx, ny, nz], each at least 1               |
// | spacing      | [1, 1, 1]        | distance between grid points                            |
// | origin       | [0, 0, 0]        | position of grid point (0, 0, 0)                        |
// | header_bytes | 0                | skipped at the start of every file                      |
// | timesteps    | file size / step | timesteps per file; by default the file's data bytes    |
// |              |                  | divided by one timestep's bytes, which must divide      |
// |              |                  | exactly; given, the file must hold at least that many   |
// | first        | 0                | number of the series' first file                        |
// | stride       | 1                | numbers advance by this per file                        |
// | count        | scan             | number of files; by default up to the last one present  |
// | time_start   | 0                | time of timestep 0 (common to all file sources)         |
// | time_step    | 1                | time between timesteps                                  |
// | time         | —                | render the timestep nearest this time ...               |
// | timestep     | 0                | ... or this timestep (0-based); the default without time |
//
// Timestep t of a series of files holding T timesteps each is slot t % T of file t / T. Every
// file of every component must hold the same number of timesteps, and every component series
// the same number of files. NaN and Inf samples are delivered as they are.
//
//   [data]
//   source = "raw"
//   files = ["vx_%04d.bin", "vy_%04d.bin", "vz_%04d.bin"]
//   type = "float32"
//   byte_order = "big"
//   dims = [400, 300, 100]
//   spacing = [200.0, 200.0, 200.0]
//   first = 100
//   stride = 100
//   time_step = 0.5
//   time = 12.0
#pragma once

#include <memory>

#include "scene/field_reader.h"
#include "scene/scene.h"

namespace gt::scene {

// Opens and checks every file of `settings` (paths already resolved); throws DataError.
std::unique_ptr<FieldReader> openRawReader(const RawSettings& settings);

}  // namespace gt::scene
