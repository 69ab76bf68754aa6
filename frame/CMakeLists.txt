# One frame prepared from a scene: the data at time t through the filters into the glyph set,
# the context objects, and the settings both renderers read (glyph geometry, shading). The
# tracer and the preview both depend on this library, and neither on the other.
add_library(gt_frame STATIC prepared_frame.cpp context.cpp axes.cpp glyph_geometry.cpp shading.cpp)
target_include_directories(gt_frame PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(gt_frame
  PUBLIC gt_scene gt_geometry gt_materials gt_annotate glm::glm
  PRIVATE OpenImageIO::OpenImageIO)  # map planes: any image OpenImageIO reads
