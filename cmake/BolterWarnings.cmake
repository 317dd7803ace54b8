# bolter_warnings(<target>): the project's warning set, as errors when BOLTER_WERROR is on.
# Applied to project code only; generated code (fastddsgen, idlc) is compiled without it.
function(bolter_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
                              -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2>
    $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra>)
  if(BOLTER_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
