// The data files that one frame of a resolved scene reads: what an image's provenance hashes
// (glyphtrace:data_files, tracer/image_output.h), so that `glyphtrace verify` can tell a changed
// or missing input from a changed renderer.
//
// | source          | files listed                                                          |
// |-----------------|-----------------------------------------------------------------------|
// | raw/npy/vtk/    | the files holding the timesteps the frame's filters read: the frame's |
// | table           | own timestep k; k−1 and k+1 for orientation = "acceleration"; 0 to k  |
// |                 | for a displacement (orientation = "displacement" or displace > 0);    |
// |                 | k−2 and k−1 for scale = "linear_history"; k−1 for                     |
// |                 | "orientation_difference"; every timestep for auto_range = "series"    |
// |                 | (clamped to the series, as scene/time_series.h clamps them). A file   |
// |                 | holding several timesteps (raw `timesteps`, npy (nt, ...)) is listed  |
// |                 | once; a raw source with one file per component lists each of them.   |
// |                 | A .pvd lists itself and the DataSet file of each timestep read.      |
// | quake           | none (analytic)                                                       |
// | [context.plane] | a map plane's image; a fault plane's file of the timestep it shows    |
//
// The neighbouring timesteps are derived from the same scene keys the filter chain reads, so
// the list is exact rather than the whole series (which may be thousands of files). Other files
// of a series are not listed: their headers are checked when the data is opened, so a changed
// one fails the render instead of changing it. The colour bar's font is not a data file: it is
// part of the installation, like the renderer itself.
#pragma once

#include <filesystem>
#include <vector>

#include "scene/scene.h"

namespace gt::scene {

// Absolute paths, each once: the data's files by timestep, then the context planes' files. Opens
// the data source (headers only) to learn how timesteps map to files; throws DataError
// (scene/field_reader.h) when that fails, as the render itself would.
std::vector<std::filesystem::path> dataFilesOf(const Scene& resolved);

}  // namespace gt::scene
