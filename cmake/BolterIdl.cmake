# bolter_generate_idl(IDL <file> OUT_DIR <dir> REFLECT_TOOL <target> OUTPUT_VARIABLES...)
#
# Generates, at build time and into OUT_DIR only, everything made from one IDL file:
#   OUT_DIR/bolter_gen/fast/<stem>.{h,cxx} and <stem>PubSubTypes.{h,cxx}   (fastddsgen, C++)
#   OUT_DIR/bolter_gen/cyclone/<stem>.{h,c}                                 (idlc, C99)
#   OUT_DIR/bolter/msgs/reflection.hpp                                      (REFLECT_TOOL)
# Both generators name their header <stem>.h, so they live in separate directories and are
# included path-qualified (<bolter_gen/fast/bolter.h>, <bolter_gen/cyclone/bolter.h>).
# fastddsgen runs without -typeros2 (renames types) and -typeobject (breaks Cyclone interop).
function(bolter_generate_idl)
  cmake_parse_arguments(ARG "" "IDL;OUT_DIR;REFLECT_TOOL;FAST_SOURCES;FAST_PUBSUB_SOURCES;CYCLONE_SOURCES;REFLECTION_HEADER" "" ${ARGN})
  get_filename_component(stem ${ARG_IDL} NAME_WE)
  set(fast_dir ${ARG_OUT_DIR}/bolter_gen/fast)
  set(cyc_dir ${ARG_OUT_DIR}/bolter_gen/cyclone)
  set(refl ${ARG_OUT_DIR}/bolter/msgs/reflection.hpp)

  set(fast_types ${fast_dir}/${stem}.cxx ${fast_dir}/${stem}.h)
  set(fast_pubsub ${fast_dir}/${stem}PubSubTypes.cxx ${fast_dir}/${stem}PubSubTypes.h)
  add_custom_command(OUTPUT ${fast_types} ${fast_pubsub}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${fast_dir}
    COMMAND ${BOLTER_FASTDDSGEN} -replace -d ${fast_dir} ${ARG_IDL} > ${fast_dir}/fastddsgen.log
    DEPENDS ${ARG_IDL}
    COMMENT "fastddsgen ${stem}.idl"
    VERBATIM)

  set(cyc_out ${cyc_dir}/${stem}.c ${cyc_dir}/${stem}.h)
  add_custom_command(OUTPUT ${cyc_out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cyc_dir}
    COMMAND ${BOLTER_IDLC} -o ${cyc_dir} ${ARG_IDL}
    DEPENDS ${ARG_IDL}
    COMMENT "idlc ${stem}.idl"
    VERBATIM)

  add_custom_command(OUTPUT ${refl}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${ARG_OUT_DIR}/bolter/msgs
    COMMAND ${ARG_REFLECT_TOOL} ${ARG_IDL} ${refl}
    DEPENDS ${ARG_IDL} ${ARG_REFLECT_TOOL}
    COMMENT "bolter-idl-reflect ${stem}.idl"
    VERBATIM)

  set(${ARG_FAST_SOURCES} ${fast_types} PARENT_SCOPE)
  set(${ARG_FAST_PUBSUB_SOURCES} ${fast_pubsub} PARENT_SCOPE)
  set(${ARG_CYCLONE_SOURCES} ${cyc_out} PARENT_SCOPE)
  set(${ARG_REFLECTION_HEADER} ${refl} PARENT_SCOPE)
endfunction()
