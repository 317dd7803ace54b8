# bolter_add_components(): adds every folder below the current one that has a CMakeLists.txt,
# in name order. Each component lives in its own folder (one library target per component,
# tests beside it); -DBOLTER_SKIP_DIRS=a;b leaves some out (for working on one at a time).
function(bolter_add_components)
  file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
       ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT children)
  foreach(child ${children})
    if("${child}" IN_LIST BOLTER_SKIP_DIRS)
      continue()
    endif()
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child}
       AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
      add_subdirectory(${child})
    endif()
  endforeach()
endfunction()
