// Point tables: CSV or whitespace-separated text, one point per row (the thesis's "Galaxy"
// data: irregular points with a vector each), one file per timestep or a numbered series.
//
// - The delimiter is detected on the first line that is not a comment: a comma if it holds
//   one, else runs of spaces and tabs. Around commas, spaces and tabs are ignored.
// - Lines whose first non-blank character is '#', and blank lines, are skipped anywhere.
// - Without `columns`, the first line names the columns (a header). With `columns`, those are
//   the names in file order; the file may still start with a header (a first line that is not
//   all numbers), which must then name the same columns.
// - x, y, z name the position columns and vx, vy, vz the vector's (with components = 1, vx
//   names the scalar and vy, vz are ignored). Every other column is delivered by name in
//   FieldFrame::scalars.
// - Numbers are decimal or scientific, with "nan", "inf" and "infinity" in any case; they are
//   narrowed to float, so a value beyond float's range becomes ±inf. The filters skip points
//   whose vector is not finite.
// - CRLF line ends and a UTF-8 byte-order mark are accepted.
//
// | setting    | default          | meaning                                                   |
// |------------|------------------|-----------------------------------------------------------|
// | file       | —                | path, or printf pattern of a series ("galaxy_%03d.csv")   |
// | columns    | [] (the header)  | column names in file order                                |
// | x, y, z    | "x", "y", "z"    | the position columns                                      |
// | vx, vy, vz | "vx", "vy", "vz" | the vector columns (components = 1: vx is the scalar)     |
// | components | 3                | 3: vectors; 1: a scalar per point                         |
// | first      | 0                | file number of timestep 0                                 |
// | stride     | 1                | file numbers advance by this per timestep                 |
// | count      | scan             | number of timesteps (default: every file present)         |
// | time_start | 0                | time of timestep 0 (common to file sources)               |
// | time_step  | 1                | time between timesteps                                    |
//
//   [data]
//   source = "table"
//   file = "galaxy/stars_%03d.txt"
//   columns = ["x", "y", "z", "u", "v", "w", "mass"]   # the files have no header line
//   x = "x"
//   y = "y"
//   z = "z"
//   vx = "u"
//   vy = "v"
//   vz = "w"
//   components = 3
//   first = 1
//   stride = 1
//   count = 20                 # else every file present from `first` on
//
// Opening checks the series' numbering and the first file's header, column mapping and first
// row; read(k) reads file k alone, in one buffer, without per-row allocation.
#pragma once

#include <memory>

#include "scene/field_reader.h"
#include "scene/scene.h"

namespace gt::scene {

// Throws DataError ("file:line[:column]: what is wrong; what was expected") for a bad file.
std::unique_ptr<FieldReader> openTableReader(const TableSettings& settings);

}  // namespace gt::scene
