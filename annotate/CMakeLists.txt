# Annotations drawn over the render: the colour legend, labels, scale bars and the orientation
# mark, through Cairo and Pango (one drawing to an image surface and to PDF and SVG surfaces).
# Above scene and materials, below tracer: nothing below tracer may depend on it.
find_package(PkgConfig REQUIRED)
# pangoft2 and fontconfig: the legend's private fontconfig configuration (annotate/text.h).
pkg_check_modules(GT_TEXT REQUIRED IMPORTED_TARGET pango pangocairo pangoft2 cairo cairo-svg cairo-pdf fontconfig)

add_library(gt_annotate STATIC ticks.cpp colorbar.cpp text.cpp overlay.cpp)
target_include_directories(gt_annotate PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gt_annotate PUBLIC gt_scene gt_materials glm::glm PRIVATE PkgConfig::GT_TEXT)
