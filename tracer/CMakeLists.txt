add_library(gt_tracer STATIC
  camera.cpp sampler.cpp pixel_filter.cpp embree_scene.cpp integrator.cpp film.cpp
  renderer.cpp image_output.cpp sha256.cpp pipeline.cpp colorbar.cpp context.cpp)
target_include_directories(gt_tracer PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(gt_tracer
  PUBLIC gt_scene gt_geometry gt_materials glm::glm embree TBB::tbb
  PRIVATE OpenImageIO::OpenImageIO OpenSSL::Crypto)
