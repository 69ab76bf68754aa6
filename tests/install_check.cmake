# ctest Install.RendersFromThePrefix: `cmake --install` into an empty prefix, then the installed
# glyphtrace (which must find its commands module relative to itself, not in the build tree)
# renders a small image. Arguments: -DBUILD=<build tree> -DPREFIX=<empty folder> -DSCENE=<scene>.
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
file(REMOVE_RECURSE "${PREFIX}")
