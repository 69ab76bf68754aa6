include(GoogleTest)

# One executable per suite so suites compile in parallel and fail independently.
function(gt_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    GT_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
    GT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
    GT_BINARY="$<TARGET_FILE:glyphtrace>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endfunction()

gt_add_test(test_materials SOURCES test_materials.cpp LIBS gt_materials)
gt_add_test(test_geometry SOURCES test_geometry.cpp LIBS gt_geometry)
gt_add_test(test_geometry_shapes SOURCES test_geometry_shapes.cpp LIBS gt_geometry)
gt_add_test(test_geometry_prisms SOURCES test_geometry_prisms.cpp LIBS gt_geometry)
gt_add_test(test_quake SOURCES test_quake.cpp LIBS gt_scene)
gt_add_test(test_scene_parser SOURCES test_scene_parser.cpp LIBS gt_scene)
gt_add_test(test_scene_schema SOURCES test_scene_schema.cpp LIBS gt_scene)
gt_add_test(test_scene_file_edit SOURCES test_scene_file_edit.cpp LIBS gt_scene)
gt_add_test(test_print_units SOURCES test_print_units.cpp LIBS gt_tracer)
gt_add_test(test_filters SOURCES test_filters.cpp LIBS gt_scene)
gt_add_test(test_filters_parallel SOURCES test_filters_parallel.cpp LIBS gt_scene TBB::tbb)
gt_add_test(test_glyph_subset SOURCES test_glyph_subset.cpp LIBS gt_scene TBB::tbb)
gt_add_test(test_tracer SOURCES test_tracer.cpp LIBS gt_tracer)
gt_add_test(test_parallel SOURCES test_parallel.cpp LIBS gt_tracer)
gt_add_test(test_image_format SOURCES test_image_format.cpp LIBS gt_tracer OpenImageIO::OpenImageIO)
gt_add_test(test_ao SOURCES test_ao.cpp LIBS gt_tracer)
gt_add_test(test_cli SOURCES test_cli.cpp LIBS gt_tracer OpenImageIO::OpenImageIO)
add_dependencies(test_cli glyphtrace)
gt_add_test(test_wall_prints SOURCES test_wall_prints.cpp LIBS gt_tracer OpenImageIO::OpenImageIO)
add_dependencies(test_wall_prints glyphtrace)
gt_add_test(test_verify SOURCES test_verify.cpp LIBS gt_tracer OpenImageIO::OpenImageIO)
add_dependencies(test_verify glyphtrace)
gt_add_test(test_readers_binary SOURCES test_readers_binary.cpp LIBS gt_scene)
gt_add_test(test_readers_text SOURCES test_readers_text.cpp LIBS gt_scene)
# Writes its fixtures with python3-vtk9 (tests/fixtures/write_xml_vtk.py); renders in process.
gt_add_test(test_readers_xml_vtk SOURCES test_readers_xml_vtk.cpp LIBS gt_tracer)
gt_add_test(test_readers_hdf5 SOURCES test_readers_hdf5.cpp LIBS gt_scene OpenImageIO::OpenImageIO)
gt_add_test(test_visibility_functions SOURCES test_visibility_functions.cpp LIBS gt_scene)
gt_add_test(test_time_series SOURCES test_time_series.cpp LIBS gt_scene)
gt_add_test(test_isosurface SOURCES test_isosurface.cpp LIBS gt_geometry)
gt_add_test(test_lattice SOURCES test_lattice.cpp LIBS gt_geometry)
gt_add_test(test_colorbar SOURCES test_colorbar.cpp LIBS gt_tracer OpenImageIO::OpenImageIO)
gt_add_test(test_annotate SOURCES test_annotate.cpp LIBS gt_tracer OpenImageIO::OpenImageIO)
gt_add_test(test_figure SOURCES test_figure.cpp LIBS gt_tracer OpenImageIO::OpenImageIO)
add_dependencies(test_figure glyphtrace)
gt_add_test(test_context SOURCES test_context.cpp LIBS gt_tracer)
# Links Cairo itself: the label test reads the alpha of a label drawn alone.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GT_TEST_CAIRO REQUIRED IMPORTED_TARGET cairo)
gt_add_test(test_axes SOURCES test_axes.cpp LIBS gt_tracer PkgConfig::GT_TEST_CAIRO)
gt_add_test(test_transparency SOURCES test_transparency.cpp LIBS gt_tracer)
gt_add_test(test_context_render SOURCES test_context_render.cpp LIBS gt_tracer OpenImageIO::OpenImageIO)
gt_add_test(test_preview SOURCES test_preview.cpp LIBS gt_preview gt_tracer)
find_package(nlohmann_json REQUIRED)
gt_add_test(test_compare SOURCES test_compare.cpp LIBS gt_compare nlohmann_json::nlohmann_json)
add_dependencies(test_compare glyphtrace)
gt_add_test(test_preview_context SOURCES test_preview_context.cpp LIBS gt_preview gt_tracer)
gt_add_test(test_preview_window SOURCES test_preview_window.cpp LIBS gt_preview_window)
add_dependencies(test_preview_window glyphtrace)

# The installed layout works on its own (tools/command_line.h: the module is found relative to
# the executable).
# With the Python module, the installed package must import and render from the prefix too.
if(GLYPHTRACE_PYTHON)
  set(gt_install_python -DPYTHON=${GT_PYTHON_EXECUTABLE} -DPYTHON_DIR=${GLYPHTRACE_PYTHON_INSTALL_DIR})
endif()
add_test(NAME Install.RendersFromThePrefix
  COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/install-check
          -DSCENE=${PROJECT_SOURCE_DIR}/examples/quake.toml ${gt_install_python}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install_check.cmake)
set_tests_properties(Install.RendersFromThePrefix PROPERTIES TIMEOUT 300)

# The key tables of docs/scene-format.md, docs/data-sources.md and docs/figures.md are generated
# from the scene schema; this fails when one disagrees with it (tools/scene_docs.cpp says how to
# update).
add_test(NAME Docs.KeyTablesMatchTheSchema
  COMMAND scene_docs --check ${PROJECT_SOURCE_DIR}/docs/scene-format.md
          ${PROJECT_SOURCE_DIR}/docs/data-sources.md ${PROJECT_SOURCE_DIR}/docs/figures.md)

# The fuzzers' dictionary of scene keys (fuzz/scene.dict) is generated from the same schema.
add_test(NAME Docs.FuzzDictionaryMatchesTheSchema
  COMMAND scene_docs --check-dict ${PROJECT_SOURCE_DIR}/fuzz/scene.dict)

# The layers (docs/architecture.md), as CMake resolves every library's links: see
# tests/layers_check.cmake for what may not link what.
add_test(NAME Layers.DependenciesRunDownward
  COMMAND ${CMAKE_COMMAND} -DLAYERS=${CMAKE_BINARY_DIR}/layers.txt
          -P ${CMAKE_CURRENT_SOURCE_DIR}/layers_check.cmake)

# `import glyphtrace` (python/): the pytest suites, one ctest test per file, against the package in
# build/python. pytest and NumPy are requirements, not options: without them these fail.
if(GLYPHTRACE_PYTHON)
  foreach(suite scene arrays render interrupt preview_compare notebook xarray)
    add_test(NAME Python.${suite}
      COMMAND ${GT_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
              ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${suite}.py)
    set_tests_properties(Python.${suite} PROPERTIES TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GT_BINARY=$<TARGET_FILE:glyphtrace>;GT_EXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples")
  endforeach()
endif()
gt_add_test(test_camera_path SOURCES test_camera_path.cpp LIBS gt_scene)
# Movies read back with FFmpeg's own demuxer and decoder.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GT_TEST_LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libavutil)
gt_add_test(test_movie SOURCES test_movie.cpp LIBS gt_tracer OpenImageIO::OpenImageIO PkgConfig::GT_TEST_LIBAV)
add_dependencies(test_movie glyphtrace)
