add_library(gt_tracer STATIC
  camera.cpp sampler.cpp pixel_filter.cpp embree_scene.cpp integrator.cpp film.cpp
  renderer.cpp image_output.cpp sha256.cpp pipeline.cpp colorbar.cpp axis_labels.cpp annotations.cpp figure.cpp tile_queue.cpp checkpoint.cpp render_job.cpp memory_estimate.cpp parallel.cpp verify.cpp video_writer.cpp)
# Movies (tracer/video_writer.h): Debian's FFmpeg libraries, found through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GT_LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libavutil)
target_include_directories(gt_tracer PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(gt_tracer
  PUBLIC gt_frame gt_annotate gt_scene gt_geometry gt_materials glm::glm embree TBB::tbb OpenImageIO::OpenImageIO
  PRIVATE OpenSSL::Crypto ZLIB::ZLIB PkgConfig::GT_LIBAV)

if(GLYPHTRACE_MPI)
  target_sources(gt_tracer PRIVATE distributed.cpp)
  target_link_libraries(gt_tracer PRIVATE MPI::MPI_CXX)
  target_compile_definitions(gt_tracer PUBLIC GLYPHTRACE_HAVE_MPI=1)
else()
  target_sources(gt_tracer PRIVATE distributed_off.cpp)
endif()
