// ParaView's XML VTK files (source = "vtk" with a .vti, .vts, .vtr, .vtu, .vtp or .pvd file),
// one file per timestep, a numbered series of them (scene/file_series.h), or a .pvd collection.
//
// | file | dataset          | delivered as                                                   |
// |------|------------------|----------------------------------------------------------------|
// | .vti | ImageData        | a grid (FieldFrame::grid); points when Direction rotates it    |
// | .vtr | RectilinearGrid  | a grid when the coordinates are exactly evenly spaced, else    |
// | .vts | StructuredGrid   | points; likewise for points that are exactly an axis grid      |
// | .vtu | UnstructuredGrid | scattered points                                               |
// | .vtp | PolyData         | scattered points                                               |
// | .pvd | Collection       | a time series: one DataSet (any of the above) per timestep     |
//
// The array: `vectors` names it (point data first, then cell data); "" takes the point data's
// active Vectors (components = 1: Scalars) attribute, else its first array of that many
// components, else the same in the cell data. Cell data sits at cell centres: the grid of cell
// centres for .vti/.vtr/.vts, the mean of each cell's points for .vtu/.vtp (the centroid for
// simplices and parallelepipeds). Every other one-component array of the same association
// comes in FieldFrame::scalars. Any numeric type (Int8 ... UInt64, Float32, Float64) of either
// byte_order; ascii, binary (base64) and appended (raw or base64) data; header_type UInt32 or
// UInt64; no compressor, vtkZLibDataCompressor, vtkLZ4DataCompressor or vtkLZMADataCompressor.
// A grid file holds one Piece; .vtu and .vtp files may hold several, which are concatenated.
//
// A .pvd's `timestep` values are the timesteps' times: when the scene sets neither time_start
// nor time_step, they set that clock (scene_parser.cpp, readVtk), which needs them evenly
// spaced. DataSets are ordered by time; `part` is not supported (one DataSet per timestep).
//
// Errors are DataErrors starting "file:line:col:" (line and column of the element at fault), for
// an XML syntax error, a base64 block cut short, a compressed block whose sizes lie, an array of
// the wrong number of tuples, or a .pvd naming a missing file. Sizes from a header are checked
// against what the file can hold before anything is allocated (for compressed data: against the
// compressor's largest possible ratio), so a corrupt size is an error, not an allocation.
// Opening parses the first file and checks the chosen array's headers and sizes without
// decompressing it; read(k) parses and decodes file k alone.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "scene/field_reader.h"
#include "scene/scene.h"

namespace gt::scene {

// Whether `file` (a path or series pattern) names an XML VTK file, by its extension.
bool isXmlVtkFile(const std::filesystem::path& file);
// Whether it names a .pvd collection.
bool isPvdFile(const std::filesystem::path& file);

// Throws DataError for a bad file, series or collection.
std::unique_ptr<FieldReader> openVtkXmlReader(const VtkSettings& settings);

// A .pvd collection's DataSets, ordered by time: their files (resolved against the .pvd's
// folder, each checked to exist) and times. Throws DataError.
struct PvdEntry {
  std::filesystem::path file;
  double time = 0.0;
};
std::vector<PvdEntry> readPvd(const std::filesystem::path& pvd);

// The clock (time_start, time_step) that a .pvd's timesteps define, when they are evenly spaced
// (to 1e-6 of a step); nullopt when they are not. One timestep: its time and a step of 1.
struct PvdClock {
  double start = 0.0;
  double step = 1.0;
};
std::optional<PvdClock> pvdClock(const std::vector<PvdEntry>& entries);

}  // namespace gt::scene
