add_executable(bench_glyphs bench_glyphs.cpp)
target_link_libraries(bench_glyphs PRIVATE gt_tracer)

# A CI-sized run (a few seconds): it fails when hit or occlusion counts change between runs or
# thread counts, or when the glyph path and Embree's built-in spheres disagree. The figures it
# prints are not checked; docs/performance.md has the full-size ones.
if(GLYPHTRACE_BUILD_TESTS)
  add_test(NAME bench_glyphs_quick COMMAND bench_glyphs --quick)
  set_tests_properties(bench_glyphs_quick PROPERTIES LABELS bench TIMEOUT 120)
endif()

add_executable(bench_load bench_load.cpp)
target_link_libraries(bench_load PRIVATE gt_tracer)

# A CI-sized run (a few seconds): it fails when the values read back differ from those written,
# when the glyph count changes between runs or configurations, or when the skipped points are not
# the NaN samples written. docs/performance.md has the full-size figures.
if(GLYPHTRACE_BUILD_TESTS)
  add_test(NAME bench_load_quick COMMAND bench_load --quick)
  set_tests_properties(bench_load_quick PROPERTIES LABELS bench TIMEOUT 120)
endif()

# The hdf5 reader against the npy one; it writes its HDF5 files with the library itself.
find_package(PkgConfig REQUIRED)
pkg_check_modules(GT_BENCH_HDF5 REQUIRED IMPORTED_TARGET hdf5-serial)
add_executable(bench_hdf5 bench_hdf5.cpp)
target_link_libraries(bench_hdf5 PRIVATE gt_scene PkgConfig::GT_BENCH_HDF5)
if(GLYPHTRACE_BUILD_TESTS)
  add_test(NAME bench_hdf5_quick COMMAND bench_hdf5 --quick)
  set_tests_properties(bench_hdf5_quick PROPERTIES LABELS bench TIMEOUT 120)
endif()

# [glyphs.subsample] on TeraShake's grid; the quick run fails when a count is not met or when
# thread counts choose different subsets. docs/performance.md has the full-size figures.
add_executable(bench_subsample bench_subsample.cpp)
target_link_libraries(bench_subsample PRIVATE gt_scene TBB::tbb)
if(GLYPHTRACE_BUILD_TESTS)
  add_test(NAME bench_subsample_quick COMMAND bench_subsample --quick)
  set_tests_properties(bench_subsample_quick PROPERTIES LABELS bench TIMEOUT 120)
endif()

add_executable(bench_isosurface bench_isosurface.cpp)
target_link_libraries(bench_isosurface PRIVATE gt_geometry TBB::tbb)

# A CI-sized run (a few seconds on a 64³ volume): it fails when the extraction differs between
# one thread and all of them, or when decimation of a surface without border stops above its
# face target. docs/performance.md has the 256³ figures.
if(GLYPHTRACE_BUILD_TESTS)
  add_test(NAME bench_isosurface_quick COMMAND bench_isosurface --quick)
  set_tests_properties(bench_isosurface_quick PROPERTIES LABELS bench TIMEOUT 120)
endif()

add_executable(bench_context bench_context.cpp)
target_link_libraries(bench_context PRIVATE gt_tracer)
target_compile_definitions(bench_context PRIVATE GT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")

# A CI-sized run (about a second at 160x90): it fails when an AO result changes between runs or
# thread counts, when the same AO rays see more sky with a context object than without, or when
# the AO Integrator::shade reports differs from that of the shading points the benchmark times.
# The figures it prints are not checked; the full-size run prints a table for docs/performance.md.
if(GLYPHTRACE_BUILD_TESTS)
  add_test(NAME bench_context_quick COMMAND bench_context --quick)
  set_tests_properties(bench_context_quick PROPERTIES LABELS bench TIMEOUT 120)
endif()

add_executable(bench_preview bench_preview.cpp)
target_link_libraries(bench_preview PRIVATE gt_preview gt_tracer)

# A CI-sized run (a few seconds at 320x180 on llvmpipe): it fails when a frame draws no glyph,
# when two renders of one frame differ, or when a glyph takes more than 32 bytes on the GPU.
# docs/performance.md has the 1080p figures ("GL preview (llvmpipe)").
if(GLYPHTRACE_BUILD_TESTS)
  add_test(NAME bench_preview_quick COMMAND bench_preview --quick)
  set_tests_properties(bench_preview_quick PROPERTIES LABELS bench TIMEOUT 120)
endif()

add_executable(bench_print bench_print.cpp)
target_link_libraries(bench_print PRIVATE gt_tracer)
# The rss part runs the glyphtrace binary as a child: build it first and tell the benchmark where.
add_dependencies(bench_print glyphtrace)
target_compile_definitions(bench_print PRIVATE GT_GLYPHTRACE_BINARY="$<TARGET_FILE:glyphtrace>")

# A CI-sized run (about 10 s: 1024² and 2048² prints, 1024² of tiles, a 75 x 38 x 10 TeraShake): it
# fails when a child render fails, when its peak RSS exceeds the memory estimate or grows with the
# image, when a streamed file's pixels differ from the whole film's, or when a TeraShake point
# gives no glyph or its tiles change with the thread count. docs/performance.md has the full-size
# figures ("Wall prints").
if(GLYPHTRACE_BUILD_TESTS)
  add_test(NAME bench_print_quick COMMAND bench_print --quick)
  set_tests_properties(bench_print_quick PROPERTIES LABELS bench TIMEOUT 120)
endif()

add_executable(bench_layers bench_layers.cpp)
target_link_libraries(bench_layers PRIVATE gt_tracer)

# A CI-sized run (well under a second): it fails when a ray through L transparent layers is off
# the closed form of their composite or traces other than L + 1 times. docs/performance.md
# ("Transparent layers") has the full-size figures.
if(GLYPHTRACE_BUILD_TESTS)
  add_test(NAME bench_layers_quick COMMAND bench_layers --quick)
  set_tests_properties(bench_layers_quick PROPERTIES LABELS bench TIMEOUT 120)
endif()

add_executable(bench_fixed bench_fixed.cpp)
target_link_libraries(bench_fixed PRIVATE gt_tracer TBB::tbb)
add_dependencies(bench_fixed glyphtrace)
target_compile_definitions(bench_fixed PRIVATE GT_GLYPHTRACE_BINARY="$<TARGET_FILE:glyphtrace>")

# A CI-sized run (a second or two: 4096 points at 160x120): it fails when a child render fails,
# when a point gives no glyph, or when the stages' image differs from renderFrame's.
# docs/performance.md ("Fixed costs") has the full-size figures.
if(GLYPHTRACE_BUILD_TESTS)
  add_test(NAME bench_fixed_quick COMMAND bench_fixed --quick)
  set_tests_properties(bench_fixed_quick PROPERTIES LABELS bench TIMEOUT 120)
endif()
