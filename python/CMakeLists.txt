# `import glyphtrace` (docs/python.md): the package glyphtrace/ (Python) around the extension
# module _glyphtrace (pybind11), which links the rendering stack statically as the commands
# module does. In the build tree the package is assembled in build/python/glyphtrace, so
# PYTHONPATH=build/python imports it; `cmake --install` puts it where Debian's python3 looks.
# On by default when Python 3 with NumPy and pybind11 are found (Debian: python3-dev
# python3-numpy pybind11-dev, scripts/install-deps.sh); asked for and missing, it is an error.
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
# pybind11 looks for Python itself, and its legacy search stops configuring on an interpreter
# it cannot query (a pyenv shim on PATH): hand it the interpreter found above, and only then.
if(Python3_FOUND AND Python3_NumPy_FOUND)
  set(PYTHON_EXECUTABLE ${Python3_EXECUTABLE})
  find_package(pybind11 CONFIG QUIET)
endif()
if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
  set(gt_python_found ON)
else()
  set(gt_python_found OFF)
endif()
# A sanitizer build leaves it out by default: an instrumented module cannot load into Debian's
# uninstrumented python3 (the ASan runtime must come first), so its tests could not run.
set(gt_python_default ${gt_python_found})
if(GLYPHTRACE_SANITIZE)
  set(gt_python_default OFF)
endif()
option(GLYPHTRACE_PYTHON "Build the Python module (import glyphtrace)" ${gt_python_default})
if(NOT GLYPHTRACE_PYTHON)
  if(GLYPHTRACE_SANITIZE)
    message(STATUS "glyphtrace: no Python module in a sanitizer build")
  elseif(NOT gt_python_found)
    message(STATUS "glyphtrace: no Python module (needs Python 3 with NumPy, and pybind11: "
                   "Debian python3-dev python3-numpy pybind11-dev)")
  endif()
  return()
endif()
if(NOT gt_python_found)
  message(FATAL_ERROR "GLYPHTRACE_PYTHON is ON but Python 3 with NumPy (${Python3_EXECUTABLE}) "
                      "or pybind11 is missing (Debian: python3-dev python3-numpy pybind11-dev, or "
                      "run scripts/install-deps.sh); -DGLYPHTRACE_PYTHON=OFF builds without it")
endif()

set(GT_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/glyphtrace)
# For tests/CMakeLists.txt, which runs the pytest suites and the install check with it.
set(GT_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the interpreter the module is built for")

pybind11_add_module(glyphtrace_python MODULE glyphtrace_module.cpp)
target_include_directories(glyphtrace_python PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated
  $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>)
# gt_compare brings gt_preview and gt_tracer: glyphtrace.preview and compare are the commands'
# own functions (tools/offscreen_preview.h, tools/occlusion_compare.h).
target_link_libraries(glyphtrace_python PRIVATE gt_compare gt_preview gt_tracer gt_frame gt_scene
  Python3::NumPy)
# toml++ header-only as in scene/ (scene/CMakeLists.txt says why): it drops a replaced [data]
# table from a scene's text.
target_compile_definitions(glyphtrace_python PRIVATE TOML_HEADER_ONLY=1 TOML_FLOAT_CHARCONV=1
  TOML_INT_CHARCONV=1)
set_target_properties(glyphtrace_python PROPERTIES
  OUTPUT_NAME _glyphtrace
  LIBRARY_OUTPUT_DIRECTORY ${GT_PYTHON_PACKAGE_DIR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# As for the commands module: only the module's entry point is exported.
target_link_options(glyphtrace_python PRIVATE -Wl,--exclude-libs,ALL)

# The pure-Python part, copied beside the extension module at build time.
set(gt_python_sources glyphtrace/__init__.py)
foreach(src IN LISTS gt_python_sources)
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/${src}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${src} ${CMAKE_BINARY_DIR}/python/${src}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${src})
  list(APPEND gt_python_outputs ${CMAKE_BINARY_DIR}/python/${src})
endforeach()
add_custom_target(glyphtrace_python_files ALL DEPENDS ${gt_python_outputs})
add_dependencies(glyphtrace_python glyphtrace_python_files)

# Where Debian's python3 finds packages under the install prefix: /usr/lib/python3/dist-packages
# for /usr, <prefix>/lib/python3.X/dist-packages elsewhere (Debian's site.py adds
# /usr/local/lib/python3.X/dist-packages); other distributions' python3 reports its own
# (sysconfig's posix_prefix scheme). Relative, so `cmake --install --prefix` moves it.
if(NOT DEFINED GLYPHTRACE_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c [=[
import sys, sysconfig
prefix = sys.argv[1].rstrip("/")
if "deb_system" in sysconfig.get_scheme_names():
    print("lib/python3/dist-packages" if prefix == "/usr" else
          "lib/python%d.%d/dist-packages" % sys.version_info[:2], end="")
else:
    path = sysconfig.get_path("platlib", "posix_prefix", vars={"base": "/", "platbase": "/"})
    print(path.lstrip("/"), end="")
]=] ${CMAKE_INSTALL_PREFIX}
    OUTPUT_VARIABLE gt_python_install_dir RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cannot ask ${Python3_EXECUTABLE} for its package folder")
  endif()
  set(GLYPHTRACE_PYTHON_INSTALL_DIR ${gt_python_install_dir} CACHE STRING
    "Where `import glyphtrace` is installed, relative to the install prefix")
endif()
install(TARGETS glyphtrace_python LIBRARY DESTINATION ${GLYPHTRACE_PYTHON_INSTALL_DIR}/glyphtrace)
install(FILES ${gt_python_sources} DESTINATION ${GLYPHTRACE_PYTHON_INSTALL_DIR}/glyphtrace)
