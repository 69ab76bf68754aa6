cmake_minimum_required(VERSION 3.25)
project(glyphtrace VERSION 0.1.0 LANGUAGES CXX)

# Release is the default: figures are rendered with optimised code unless the user asks otherwise.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# The static libraries are linked into the commands module (tools/command_line.h), a shared
# object; -fno-semantic-interposition keeps PIC code as fast as the PIE code of an executable
# (calls within the project are bound locally and inlined as before).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(GLYPHTRACE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GLYPHTRACE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(GLYPHTRACE_BUILD_BENCH "Build the benchmark programs" ON)

add_compile_options(-Wall -Wextra -Wpedantic -fno-semantic-interposition)
if(GLYPHTRACE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# The libFuzzer build (fuzz/, docs/reliability.md): every library instrumented for coverage and
# sanitized as the fuzz targets are, so a finding anywhere below a target's entry point stops it.
option(GLYPHTRACE_FUZZ "Build the libFuzzer targets (needs clang-14 and libfuzzer-14-dev)" OFF)
if(GLYPHTRACE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GLYPHTRACE_FUZZ needs clang (CXX=clang++-14); the compiler is "
                        "${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/fuzz/ubsan-ignorelist.txt
                      -fno-omit-frame-pointer -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(embree 3.13 REQUIRED)
find_package(OpenImageIO REQUIRED)
# Debian 12's OpenImageIO config lists /usr/include/opencv4 among its include directories even
# when OpenCV is not installed (OIIO is built with OpenCV support but glyphtrace uses none of
# it); drop paths that do not exist so CMake does not reject the imported target.
foreach(oiio_target OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
  get_target_property(oiio_includes ${oiio_target} INTERFACE_INCLUDE_DIRECTORIES)
  if(oiio_includes)
    set(oiio_existing_includes "")
    foreach(dir IN LISTS oiio_includes)
      if(EXISTS "${dir}")
        list(APPEND oiio_existing_includes "${dir}")
      endif()
    endforeach()
    set_target_properties(${oiio_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${oiio_existing_includes}")
  endif()
endforeach()
find_package(TBB REQUIRED)
find_package(CGAL 5.5 REQUIRED)
find_package(glm REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(ZLIB REQUIRED)
# Distributed rendering (tracer/distributed.h): on unless turned off, so that a missing MPI is
# an error to fix (scripts/install-deps.sh) rather than a build that quietly lacks it and a test
# suite that quietly skips it. An MPI-free build (-DGLYPHTRACE_MPI=OFF) still renders
# everything on one machine.
option(GLYPHTRACE_MPI "Distributed rendering over MPI" ON)
if(GLYPHTRACE_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "No MPI was found for distributed rendering (Debian: libopenmpi-dev "
                        "openmpi-bin, or run scripts/install-deps.sh); -DGLYPHTRACE_MPI=OFF builds "
                        "without it")
  endif()
endif()

configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/glyphtrace/version.h @ONLY)

# Dependencies point downward only: materials and geometry know nothing of scenes;
# scene uses materials (colormaps); annotate (the legend, Cairo and Pango) uses scene and
# materials; tracer uses annotate, scene, geometry and materials; preview uses the tracer's
# pipeline and camera (never the other way round); tools use all.
add_subdirectory(materials)
add_subdirectory(geometry)
add_subdirectory(scene)
add_subdirectory(frame)
add_subdirectory(annotate)
add_subdirectory(tracer)
add_subdirectory(preview)
add_subdirectory(tools)
add_subdirectory(python)  # `import glyphtrace`; off when Python, NumPy or pybind11 is missing

include(cmake/layers.cmake)
gt_write_layers(${CMAKE_BINARY_DIR}/layers.txt gt_materials gt_geometry gt_scene gt_frame gt_annotate
  gt_tracer gt_preview gt_preview_window)

if(GLYPHTRACE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)  # the replay tests in every build; the libFuzzer targets on request
if(GLYPHTRACE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
