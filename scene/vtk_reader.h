// VTK legacy files (.vtk, "# vtk DataFile Version x.y"), ASCII or BINARY (big-endian, as the
// format specifies), one file per timestep or a numbered series of them (scene/file_series.h).
//
// Datasets: STRUCTURED_POINTS (DIMENSIONS, SPACING or ASPECT_RATIO, ORIGIN: a regular grid,
// FieldFrame::grid) and, as scattered points (FieldFrame::positions), POLYDATA,
// UNSTRUCTURED_GRID, STRUCTURED_GRID (POINTS) and RECTILINEAR_GRID (X/Y/Z_COORDINATES).
// Cells (CELLS, CELL_TYPES, VERTICES, LINES, POLYGONS, TRIANGLE_STRIPS, in the classic and the
// 5.x OFFSETS/CONNECTIVITY layout), CELL_DATA, METADATA and other attributes are skipped.
//
// The vector (components = 3) or scalar (components = 1) comes from one POINT_DATA array; every
// other one-component point array (SCALARS, or a FIELD array with one tuple per point) is
// delivered by name in FieldFrame::scalars. Any numeric VTK type is read (bit, char ... long,
// vtktypeint64, float, double) and narrowed to float; binary `long` is 8 bytes, as VTK writes it
// on 64-bit Linux and macOS, and `vtkIdType` 4 bytes, as the legacy writer stores ids.
//
// The keys: docs/scene-format.md (generated from the schema), [data] with source = "vtk"; an
// example scene: docs/data-sources.md.
//
// Opening checks the series' numbering and scans the whole first file: header, geometry, the
// size of every section, that the array exists (skipped ASCII values are only checked to start
// like numbers). read(k) parses file k alone, and allocates an array only once the file is
// known to be long enough for it, so a corrupt count is an error, not a huge allocation.
#pragma once

#include <memory>

#include "scene/field_reader.h"
#include "scene/scene.h"

namespace gt::scene {

// Throws DataError ("file:line: what is wrong; what was expected") for a bad file or series.
std::unique_ptr<FieldReader> openVtkReader(const VtkSettings& settings);

}  // namespace gt::scene
