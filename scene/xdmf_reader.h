// xdmf: XDMF 2 and 3 files (.xmf, .xdmf: XML light data, parsed with pugixml) and their heavy
// data, as SeisSol, many CFD codes and ParaView write them.
//
// - Grids: one Uniform grid, or a Temporal collection (GridType="Collection"
//   CollectionType="Temporal") whose grids are the timesteps, each with its <Time Value="t"/>
//   (or the collection's <Time TimeType="List"> values); those times are the timesteps' times.
//   A file pattern is a series of such files, each holding as many timesteps.
// - Topologies (TopologyType, or XDMF 3's Type) and their geometry (GeometryType or Type):
//
//   | topology      | geometry             | point-centred (Node) | cell-centred (Cell)      |
//   |---------------|----------------------|----------------------|--------------------------|
//   | 3DCoRectMesh  | ORIGIN_DXDYDZ        | a regular grid       | a grid at the cell centres |
//   | 3DRectMesh    | VXVYVZ               | scattered points     | points at cell centres   |
//   | Polyvertex    | XYZ or X_Y_Z         | scattered points     | the same points          |
//   | Tetrahedron,  | XYZ or X_Y_Z         | scattered points     | points at cell centroids |
//   | Hexahedron    |                      |                      | (mean of the corners)    |
//
//   XDMF orders Dimensions, origins and spacings z, y, x (the slowest axis first);
//   ORIGIN_DXDYDZ's two items are read that way, so origin = [x0, y0, z0] in the scene's terms.
// - DataItems: Format="XML" (inline numbers, the default) or Format="HDF" ("file.h5:/path",
//   relative to the .xmf), and ItemType="HyperSlab" over either (SeisSol's way of picking one
//   timestep of an (nt, ncells) dataset: start, stride and count per axis). HDF5 converts any
//   NumberType and Precision to float.
// - Vectors: the attribute named by `vectors` (AttributeType="Vector", n × 3), or three scalar
//   attributes named by `components` (SeisSol's u, v, w); by default the first Vector attribute.
//   Scalars: { name = "attribute", ... }, each one value per point at the vectors' centre.
//
// | key        | default  | meaning                                                          |
// |------------|----------|------------------------------------------------------------------|
// | file       | —        | the .xmf file, or a printf pattern                               |
// | vectors    | ""       | name of the Vector attribute; "": the first one                  |
// | components | —        | instead: three scalar attribute names [x, y, z]                  |
// | scalars    | {}       | { name = "attribute name", ... } for color_by and scale_by       |
// | first, stride, count, time_start, time_step, time, timestep | as for every file source    |
//
//   [data]
//   source = "xdmf"
//   file = "output/wavefield.xdmf"
//   components = ["v1", "v2", "v3"]   # SeisSol's particle velocities, cell-centred
//   time = 2.5                        # the Temporal collection's nearest <Time>
//
// XML errors give file:line:column; a problem in the light data names the element and its
// line; heavy-data errors name the .h5 file and dataset (scene/hdf5_file.h).
#pragma once

#include <memory>

#include "scene/field_reader.h"
#include "scene/scene.h"

namespace gt::scene {

// Parses and checks every file of `settings` (paths already resolved); throws DataError.
std::unique_ptr<FieldReader> openXdmfReader(const XdmfSettings& settings);

}  // namespace gt::scene
