include(GNUInstallDirs)

# The executable finds the module at the same place relative to itself in the build tree
# (build/bin, build/lib...) and once installed (<prefix>/bin, <prefix>/lib...).
file(RELATIVE_PATH commands_module_dir "/${CMAKE_INSTALL_BINDIR}"
  "/${CMAKE_INSTALL_LIBDIR}/glyphtrace")

# SSAO against true AO (`glyphtrace compare`): the one library besides the commands that links
# both renderers.
add_library(gt_compare STATIC occlusion_compare.cpp)
target_include_directories(gt_compare PUBLIC ${PROJECT_SOURCE_DIR})
# nlohmann-json writes its metrics file (header-only).
find_package(nlohmann_json REQUIRED)
target_link_libraries(gt_compare PUBLIC gt_preview gt_tracer
  PRIVATE OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)

# The commands module: every subcommand and the whole rendering stack (tools/command_line.h).
add_library(glyphtrace_commands MODULE commands_module.cpp render_command.cpp
  gallery_command.cpp preview_command.cpp progress.cpp compare_command.cpp verify_command.cpp
  figure_command.cpp)
target_include_directories(glyphtrace_commands PRIVATE ${PROJECT_SOURCE_DIR}
  ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(glyphtrace_commands PRIVATE gt_compare gt_preview_window gt_preview gt_tracer gt_scene
  CLI11::CLI11)
set_target_properties(glyphtrace_commands PROPERTIES
  PREFIX "" OUTPUT_NAME glyphtrace-commands
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${commands_module_dir}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Only the entry point is exported: a small dynamic symbol table loads faster.
target_link_options(glyphtrace_commands PRIVATE -Wl,--exclude-libs,ALL)

# The executable: the command line alone, linked against nothing heavier than libstdc++.
add_executable(glyphtrace glyphtrace.cpp command_line.cpp)
target_include_directories(glyphtrace PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(glyphtrace PRIVATE CLI11::CLI11 ${CMAKE_DL_LIBS})
target_compile_definitions(glyphtrace PRIVATE GT_COMMANDS_MODULE_DIR="${commands_module_dir}")
add_dependencies(glyphtrace glyphtrace_commands)

install(TARGETS glyphtrace RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS glyphtrace_commands LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/glyphtrace)

# The docs' key tables, generated from the scene schema (not installed: a developer's tool).
add_executable(scene_docs scene_docs.cpp)
target_include_directories(scene_docs PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(scene_docs PRIVATE gt_scene)
