# ctest Install.RendersFromThePrefix: `cmake --install` into an empty prefix, then the installed
# glyphtrace (which must find its commands module relative to itself, not in the build tree)
# renders a small image. Arguments: -DBUILD=<build tree> -DPREFIX=<empty folder> -DSCENE=<scene>;
# with -DPYTHON=<python3> -DPYTHON_DIR=<package folder, relative to the prefix>, the installed
# `import glyphtrace` (not the build tree's) renders the same scene too.
file(REMOVE_RECURSE "${PREFIX}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD}" --prefix "${PREFIX}"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
# The executable looks for its module only relative to its own path (/proc/self/exe), so the
# build tree's copy cannot stand in for a missing installed one.
execute_process(COMMAND "${PREFIX}/bin/glyphtrace" render "${SCENE}" -o "${PREFIX}/out.png"
                        --width 64 --height 36 --samples 1 --quiet --no-checkpoint
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed glyphtrace failed (${rc}): ${err}")
endif()
if(NOT EXISTS "${PREFIX}/out.png")
  message(FATAL_ERROR "the installed glyphtrace wrote no image")
endif()
if(PYTHON)
  set(pydir "${PREFIX}/${PYTHON_DIR}")
  execute_process(COMMAND "${CMAKE_COMMAND}" -E env "PYTHONPATH=${pydir}" "${PYTHON}" -c [=[
import os, sys, glyphtrace
prefix, scene_file, out = sys.argv[1:4]
# The installed package, not the build tree's (PYTHONPATH holds only the prefix).
assert os.path.realpath(glyphtrace.__file__).startswith(os.path.realpath(prefix)), glyphtrace.__file__
scene = glyphtrace.Scene.load(scene_file, overrides={"output.width": 64, "output.height": 36,
                                                     "output.samples": 1})
img = glyphtrace.render(scene, progress=False)
assert img.rgb.shape == (36, 64, 3), img.rgb.shape
img.save(out)
]=] "${pydir}" "${SCENE}" "${PREFIX}/out-python.png"
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the installed Python module failed (${rc}): ${err}")
  endif()
  if(NOT EXISTS "${PREFIX}/out-python.png")
    message(FATAL_ERROR "the installed Python module wrote no image")
  endif()
endif()
file(REMOVE_RECURSE "${PREFIX}")
