add_executable(glyphtrace glyphtrace.cpp render_command.cpp gallery_command.cpp preview_command.cpp progress.cpp
  compare_command.cpp verify_command.cpp)
target_include_directories(glyphtrace PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(glyphtrace PRIVATE gt_preview_window gt_preview gt_tracer gt_scene CLI11::CLI11)
