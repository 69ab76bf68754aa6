# Fuzz targets (docs/reliability.md): each target's entry point LLVMFuzzerTestOneInput is built
# twice. Always, with replay_main.cpp, as an ordinary program that ctest runs over the target's
# checked-in corpus (fuzz/corpus/TARGET), in every build; and, with -DGLYPHTRACE_FUZZ=ON and
# clang, as a libFuzzer binary (-fsanitize=fuzzer,address,undefined) that mutates that corpus.
option(GLYPHTRACE_FUZZ "Build the libFuzzer targets (needs clang and libfuzzer-14-dev)" OFF)
if(GLYPHTRACE_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "GLYPHTRACE_FUZZ needs clang (CXX=clang++-14); the compiler is "
                      "${CMAKE_CXX_COMPILER_ID}")
endif()

# name, source, libraries, extra definitions
function(gt_add_fuzz_target name source libs)
  set(defs ${ARGN})
  add_executable(fuzz_${name}_replay ${source} replay_main.cpp)
  target_include_directories(fuzz_${name}_replay PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_${name}_replay PRIVATE ${libs})
  target_compile_definitions(fuzz_${name}_replay PRIVATE ${defs})
  if(GLYPHTRACE_BUILD_TESTS)
    add_test(NAME Fuzz.${name}.ReplaysItsCorpus
      COMMAND fuzz_${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(Fuzz.${name}.ReplaysItsCorpus PROPERTIES
      ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp")
  endif()
  if(GLYPHTRACE_FUZZ)
    add_executable(fuzz_${name} ${source})
    target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(fuzz_${name} PRIVATE ${libs})
    target_compile_definitions(fuzz_${name} PRIVATE ${defs})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  endif()
endfunction()

gt_add_fuzz_target(scene_parser fuzz_scene_parser.cpp gt_scene)
gt_add_fuzz_target(npy fuzz_readers.cpp gt_scene FUZZ_READER_NPY=1)
gt_add_fuzz_target(vtk fuzz_readers.cpp gt_scene FUZZ_READER_VTK=1)
gt_add_fuzz_target(vtk_xml fuzz_readers.cpp gt_scene FUZZ_READER_VTK_XML=1)
gt_add_fuzz_target(table fuzz_readers.cpp gt_scene FUZZ_READER_TABLE=1)
gt_add_fuzz_target(hdf5 fuzz_readers.cpp gt_scene FUZZ_READER_HDF5=1)
gt_add_fuzz_target(xdmf fuzz_readers.cpp gt_scene FUZZ_READER_XDMF=1)
gt_add_fuzz_target(tick_format fuzz_tick_format.cpp gt_annotate)
