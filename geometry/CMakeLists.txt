# Analytic glyph shapes: bounds, intersect, normal, local frame. No Embree types here.
add_library(gt_geometry STATIC frame.cpp)
target_include_directories(gt_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gt_geometry PUBLIC glm::glm)
