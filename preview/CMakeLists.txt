# The GL preview: ray-cast glyph impostors, SSAO, the headless (EGL) and windowed (GLFW) paths.
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)

# GLSL twins live beside their C++ (geometry/frame.glsl, materials/textures.glsl) or here
# (shaders/); all are compiled into the library.
set(GT_GLSL_SOURCES
  geometry/frame.glsl
  materials/textures.glsl
  preview/shaders/shapes.glsl
  preview/shaders/depth_cue.glsl
  preview/shaders/glyph.vert
  preview/shaders/glyph.frag
  preview/shaders/fullscreen.vert
  preview/shaders/composite.frag
  preview/shaders/ssao_common.glsl
  preview/shaders/ssao_depth.frag
  preview/shaders/ssao_thesis.frag
  preview/shaders/ssao_hemisphere.frag
  preview/shaders/ssao_blur.frag
  preview/shaders/context.vert
  preview/shaders/context.frag
  preview/shaders/display.frag)
set(GT_GLSL_HEADER ${CMAKE_BINARY_DIR}/generated/preview/glsl_sources.h)
list(TRANSFORM GT_GLSL_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/ OUTPUT_VARIABLE GT_GLSL_PATHS)
# A ';' would split the command line: the script gets the list joined by ','.
list(JOIN GT_GLSL_SOURCES "," GT_GLSL_SOURCE_ARG)
add_custom_command(
  OUTPUT ${GT_GLSL_HEADER}
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DSOURCES=${GT_GLSL_SOURCE_ARG}
          -DOUT=${GT_GLSL_HEADER} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_glsl.cmake
  DEPENDS ${GT_GLSL_PATHS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_glsl.cmake
  COMMENT "Embedding the preview's GLSL")

add_library(gt_preview STATIC
  gl_context.cpp gl_program.cpp glyph_buffer.cpp preview_renderer.cpp image_metrics.cpp context_renderer.cpp
  ${GT_GLSL_HEADER})
target_include_directories(gt_preview PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(gt_preview PUBLIC gt_frame PRIVATE PkgConfig::EPOXY)
# SSAO (`glyphtrace compare`'s report, which needs the tracer too, is tools/occlusion_compare).
target_sources(gt_preview PRIVATE ssao_pass.cpp)

# The interactive window (preview/window.h): GLFW and Dear ImGui (Debian's static libimgui.a,
# which holds the GLFW and OpenGL 3 backends); only `glyphtrace preview` links it.
find_package(glfw3 REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
add_library(gt_preview_window STATIC
  window.cpp window_edits.cpp window_panels.cpp window_background.cpp window_model.cpp
  key_widgets.cpp)
# The window's tracer render is a callback from tools/ (WindowOptions::trace): no gt_tracer here.
target_link_libraries(gt_preview_window PUBLIC gt_preview PRIVATE glfw PkgConfig::IMGUI PkgConfig::EPOXY)
