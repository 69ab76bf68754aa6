add_executable(bench_glyphs bench_glyphs.cpp)
target_link_libraries(bench_glyphs PRIVATE gt_tracer)

# A CI-sized run (a few seconds): it fails when hit or occlusion counts change between runs or
# thread counts, or when the glyph path and Embree's built-in spheres disagree. The figures it
# prints are not checked; docs/performance.md has the full-size ones.
if(GLYPHTRACE_BUILD_TESTS)
  add_test(NAME bench_glyphs_quick COMMAND bench_glyphs --quick)
  set_tests_properties(bench_glyphs_quick PROPERTIES LABELS bench TIMEOUT 120)
endif()
