# The layers (docs/architecture.md), written down at configure time for the ctest
# Layers.DependenciesRunDownward (tests/layers_check.cmake): each of our libraries with every
# library it links, directly or through others, as CMake itself resolves target_link_libraries.

# Every target and library that `target` links, transitively (private links of static
# libraries included: they end up in whatever links the library).
function(gt_link_closure target out)
  set(seen "")
  set(queue ${target})
  while(queue)
    list(POP_FRONT queue current)
    if(NOT TARGET ${current})
      continue()
    endif()
    get_target_property(links ${current} LINK_LIBRARIES)
    get_target_property(interface ${current} INTERFACE_LINK_LIBRARIES)
    foreach(link IN LISTS links interface)
      if(NOT link OR link MATCHES "-NOTFOUND$")
        continue()
      endif()
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" link "${link}")
      if(link MATCHES "^\\$<" OR link IN_LIST seen)
        continue()
      endif()
      list(APPEND seen ${link})
      list(APPEND queue ${link})
    endforeach()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

# One line per library: "NAME: LINKED;LINKED;...".
function(gt_write_layers file)
  set(text "")
  foreach(target IN LISTS ARGN)
    gt_link_closure(${target} closure)
    string(APPEND text "${target}: ${closure}\n")
  endforeach()
  file(WRITE ${file} "${text}")
endfunction()
