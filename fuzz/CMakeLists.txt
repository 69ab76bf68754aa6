# Fuzz targets (docs/reliability.md): each target's entry point LLVMFuzzerTestOneInput is built
# twice. Always, with replay_main.cpp, as an ordinary program that ctest runs over the target's
# checked-in corpus (fuzz/corpus/TARGET), in every build; and, with -DGLYPHTRACE_FUZZ=ON and
# clang, as a libFuzzer binary (-fsanitize=fuzzer,address,undefined) that mutates that corpus.
# GLYPHTRACE_FUZZ is declared in the top-level CMakeLists.txt, which instruments every library.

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
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz fuzz_${name})
  endif()
endfunction()

# `cmake --build B --target fuzz`: every libFuzzer binary (scripts/fuzz.sh builds and runs them).
if(GLYPHTRACE_FUZZ)
  add_custom_target(fuzz)
endif()

gt_add_fuzz_target(scene_parser fuzz_scene_parser.cpp gt_scene)
gt_add_fuzz_target(npy fuzz_readers.cpp gt_scene FUZZ_READER_NPY=1)
gt_add_fuzz_target(vtk fuzz_readers.cpp gt_scene FUZZ_READER_VTK=1)
gt_add_fuzz_target(vtk_xml fuzz_readers.cpp gt_scene FUZZ_READER_VTK_XML=1)
gt_add_fuzz_target(table fuzz_readers.cpp gt_scene FUZZ_READER_TABLE=1)
gt_add_fuzz_target(hdf5 fuzz_readers.cpp gt_scene FUZZ_READER_HDF5=1)
gt_add_fuzz_target(xdmf fuzz_readers.cpp gt_scene FUZZ_READER_XDMF=1)
gt_add_fuzz_target(raw fuzz_raw.cpp gt_scene)
gt_add_fuzz_target(print_units fuzz_print_units.cpp gt_scene)
gt_add_fuzz_target(checkpoint fuzz_checkpoint.cpp gt_tracer)
gt_add_fuzz_target(verify_metadata fuzz_verify_metadata.cpp gt_tracer)
gt_add_fuzz_target(tick_format fuzz_tick_format.cpp gt_annotate)
gt_add_fuzz_target(scene_render fuzz_scene_render.cpp gt_tracer)

# The seeds of the targets whose inputs glyphtrace writes itself (fuzz/make_seed_corpus.py).
add_executable(fuzz_write_seeds write_seeds.cpp)
target_include_directories(fuzz_write_seeds PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fuzz_write_seeds PRIVATE gt_tracer)
