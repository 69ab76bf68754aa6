# Analytic glyph shapes: bounds, intersect, normal, local frame. No Embree types here.
# Also the context geometry: lattices, and isosurfaces (marching tetrahedra, then CGAL).
add_library(gt_geometry STATIC frame.cpp marching_tetrahedra.cpp isosurface.cpp lattice.cpp)
target_include_directories(gt_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gt_geometry PUBLIC glm::glm PRIVATE TBB::tbb)
# CGAL's templates stay in this one translation unit, so the rest of the build stays fast.
target_link_libraries(gt_geometry PRIVATE CGAL::CGAL)
