// hdf5: vectors from HDF5 datasets (HDF5's C library decodes them, scene/hdf5_file.h): particle
// snapshots (Gadget, AREPO, SWIFT) and gridded fields.
//
// Whether the data is points or a grid follows from `positions`: with it (or the gadget preset)
// every dataset holds one value per point, without it one per grid point, x fastest.
//
// | data              | points                       | grid                               |
// |-------------------|------------------------------|------------------------------------|
// | vectors           | (N, 3) or (nt, N, 3)         | (nz, ny, nx, 3) or (nt, nz, ny, nx, 3) |
// | each of components | (N,) or (nt, N)             | (nz, ny, nx) or (nt, nz, ny, nx)   |
// | positions         | (N, 3) or (nt, N, 3)         | —                                  |
// | each scalar       | (N,) or (nt, N)              | (nz, ny, nx) or (nt, nz, ny, nx)   |
//
// A leading nt axis is the time series (positions and scalars may have it or not: without, they
// hold for every timestep); a file pattern is one too (every file the same nt, and for grids the
// same shape; a snapshot's N may change from file to file). Only the drawn timestep is read, as
// a hyperslab. Any integer or float type of either byte order, in any layout or filter the
// library reads (contiguous, chunked, gzip, shuffle), is converted to float by HDF5.
//
// | key               | default      | meaning                                                |
// |-------------------|--------------|--------------------------------------------------------|
// | file              | —            | the .h5/.hdf5 file, or a printf pattern "snap_%03d.hdf5" |
// | vectors           | —            | dataset path of the vectors                            |
// | components        | —            | instead: three scalar dataset paths [x, y, z]          |
// | positions         | ""           | dataset path of the points' positions; "": a grid       |
// | scalars           | {}           | { name = "dataset path", ... } for color_by/scale_by   |
// | spacing, origin   | [1,1,1], [0,0,0] | grids: the geometry, unless named by attributes    |
// | spacing_attribute | ""           | "name" of the vectors' dataset, or "/object@name":     |
// | origin_attribute  | ""           | an attribute of 3 numbers, x y z, that gives it        |
// | preset            | "none"       | "gadget": Gadget/AREPO/SWIFT snapshots (below)         |
// | particles         | 1            | gadget: the particle type N (group /PartTypeN)         |
// | first, stride, count, time_start, time_step, time, timestep | as for every file source |
//
// With preset = "gadget", positions and vectors default to PartTypeN/Coordinates and
// PartTypeN/Velocities, a path without a leading '/' is inside /PartTypeN (scalars = { mass =
// "Masses" }), and each snapshot's Header attribute Time is its timestep's time (time_start
// and time_step are then unused); a snapshot holds one timestep.
//
//   [data]
//   source = "hdf5"
//   preset = "gadget"
//   file = "output/snapshot_%03d.hdf5"
//   particles = 1
//   scalars = { mass = "Masses" }
//
// Errors name the file and the dataset: a missing path lists the members of the nearest group
// that exists, a wrong rank or shape says which shapes are allowed, and a truncated or corrupt
// file is one line summarising HDF5's error stack.
#pragma once

#include <memory>

#include "scene/field_reader.h"
#include "scene/scene.h"

namespace gt::scene {

// Opens and checks every file of `settings` (paths already resolved); throws DataError.
std::unique_ptr<FieldReader> openHdf5Reader(const Hdf5Settings& settings);

}  // namespace gt::scene
