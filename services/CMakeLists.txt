# Each component lives in its own folder with its own CMakeLists.txt (one library target per
# component, tests beside it). Folders are picked up when they have a CMakeLists.txt;
# -DBOLTER_SKIP_DIRS=a;b leaves some out (for working on one component at a time).
file(GLOB _bolter_children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _bolter_children)
foreach(child ${_bolter_children})
  if("${child}" IN_LIST BOLTER_SKIP_DIRS)
    continue()
  endif()
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${child} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
    add_subdirectory(${child})
  endif()
endforeach()
