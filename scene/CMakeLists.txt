add_library(gt_scene STATIC
  scene.cpp
  output_file.cpp
  tick_format.cpp
  scene_parser.cpp
  toml_text.cpp
  scene_schema.cpp
  label_text.cpp
  scene_file_edit.cpp
  figure_file.cpp
  data_source.cpp
  file_series.cpp
  data_files.cpp
  time_series.cpp
  filter_chain.cpp
  camera_path.cpp
  raw_reader.cpp
  npy_reader.cpp
  vtk_reader.cpp
  vtk_xml_reader.cpp
  table_reader.cpp
  hdf5_file.cpp
  hdf5_reader.cpp
  xdmf_reader.cpp
  quake_source.cpp
  field_stats.cpp
  scene_defaults.cpp
  depth_cue.cpp
  glyph_builder.cpp
  glyph_subset.cpp
  visibility_functions.cpp
  derived_fields.cpp
  glyph_set.cpp
  memory_source.cpp)
target_include_directories(gt_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gt_scene PUBLIC gt_materials glm::glm TBB::tbb)

# The XML VTK reader (vtk_xml_reader.cpp): pugixml parses the XML; zlib, LZ4 and LZMA are the
# three compressors VTK's XML writers offer.
find_package(pugixml REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GT_XML_VTK REQUIRED IMPORTED_TARGET liblz4 liblzma)
target_link_libraries(gt_scene PRIVATE pugixml::pugixml ZLIB::ZLIB PkgConfig::GT_XML_VTK)
# The hdf5 and xdmf readers: HDF5's serial C library and pugixml, both private (nothing outside
# scene/ includes their headers). HDF5 comes by pkg-config: CMake's FindHDF5 needs the C language
# enabled, and hdf5-serial.pc names the serial build even where libhdf5-openmpi-dev's is the
# `hdf5` alternative (MPI is installed here for distributed rendering).
pkg_check_modules(GT_HDF5 REQUIRED IMPORTED_TARGET hdf5-serial)
target_link_libraries(gt_scene PRIVATE PkgConfig::GT_HDF5)

# toml++ is used header-only in the three files that include it (the parser, the in-place
# editor of scene files and the label templates' scene-key lookup), so that floats are written with std::to_chars (shortest round-trip
# form: 0.35, not 0.34999999999999998). Debian's compiled libtomlplusplus is built without
# TOML_FLOAT_CHARCONV, which GCC 12 supports.
target_include_directories(gt_scene PRIVATE
  $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>)
set_source_files_properties(scene_parser.cpp scene_file_edit.cpp label_text.cpp figure_file.cpp PROPERTIES
  COMPILE_DEFINITIONS "TOML_HEADER_ONLY=1;TOML_FLOAT_CHARCONV=1;TOML_INT_CHARCONV=1")
