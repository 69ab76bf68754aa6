# Annotations drawn over the render, through Cairo and Pango, one drawing to an image surface and
# to PDF and SVG surfaces: the colour legend, text labels, scale bars and the orientation mark
# (overlay.h), the axes' labels (axis_labels.h) and the report page of `glyphtrace compare`
# (report_page.h). Above scene and materials; frame (the axes) and tracer use it.
find_package(PkgConfig REQUIRED)
# pangoft2 and fontconfig: the legend's private fontconfig configuration (annotate/text.h).
pkg_check_modules(GT_TEXT REQUIRED IMPORTED_TARGET pango pangocairo pangoft2 cairo cairo-svg cairo-pdf fontconfig)

add_library(gt_annotate STATIC ticks.cpp colorbar.cpp text.cpp drawing.cpp report_page.cpp
                               axis_labels.cpp overlay.cpp)
target_include_directories(gt_annotate PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gt_annotate PUBLIC gt_scene gt_materials glm::glm PRIVATE PkgConfig::GT_TEXT)
