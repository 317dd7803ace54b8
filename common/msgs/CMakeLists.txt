# bolter::msgs — the message classes generated from idl/bolter.idl, for every service.
#   bolter::msgs          fastddsgen C++ classes + <bolter/msgs.hpp> (reflection); links fastcdr only
#   bolter::msgs_fastdds  fastddsgen PubSubTypes (Fast DDS type support); transport backend only
#   bolter::msgs_cyclone  idlc C descriptors; transport backend only
#   bolter::msgs_idl      the IDL text of each type (topic schemas) and the software version
include(BolterIdl)

add_executable(bolter_idl_reflect idl_reflect/bolter_idl_reflect.cpp)
bolter_warnings(bolter_idl_reflect)

set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen)
bolter_generate_idl(IDL ${BOLTER_IDL_FILE} OUT_DIR ${gen_dir} REFLECT_TOOL bolter_idl_reflect
  FAST_SOURCES fast_src FAST_PUBSUB_SOURCES fast_pubsub_src CYCLONE_SOURCES cyc_src
  REFLECTION_HEADER reflection_hpp)

# Generated code is compiled without the project's warning set (it is not ours to fix).
add_library(bolter_msgs STATIC ${fast_src} ${reflection_hpp} include/bolter/msgs.hpp)
target_include_directories(bolter_msgs PUBLIC ${gen_dir} ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bolter_msgs PUBLIC fastcdr)
set_target_properties(bolter_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(bolter::msgs ALIAS bolter_msgs)

add_library(bolter_msgs_fastdds STATIC ${fast_pubsub_src})
target_link_libraries(bolter_msgs_fastdds PUBLIC bolter_msgs fastrtps)
set_target_properties(bolter_msgs_fastdds PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(bolter::msgs_fastdds ALIAS bolter_msgs_fastdds)

add_library(bolter_msgs_cyclone STATIC ${cyc_src})
target_include_directories(bolter_msgs_cyclone PUBLIC ${gen_dir})
target_link_libraries(bolter_msgs_cyclone PUBLIC CycloneDDS::ddsc)
set_target_properties(bolter_msgs_cyclone PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(bolter::msgs_cyclone ALIAS bolter_msgs_cyclone)

# The IDL text (the schema of every topic's type, for recordings and the Foxglove bridge) and
# the software version, embedded at build time. No DDS.
set(BOLTER_MSGS_GIT_DESCRIBE ${BOLTER_GIT_REVISION})
file(READ ${BOLTER_IDL_FILE} BOLTER_MSGS_IDL_TEXT)
configure_file(src/idl_source.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/idl_source.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BOLTER_IDL_FILE})
add_library(bolter_msgs_idl STATIC src/idl_text.cpp ${CMAKE_CURRENT_BINARY_DIR}/idl_source.cpp)
target_include_directories(bolter_msgs_idl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
bolter_warnings(bolter_msgs_idl)
add_library(bolter::msgs_idl ALIAS bolter_msgs_idl)

# Test support: a deterministic generator filling every field of any message (reflection-driven).
add_library(bolter_msgs_testing INTERFACE)
target_include_directories(bolter_msgs_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/testing/include)
target_link_libraries(bolter_msgs_testing INTERFACE bolter_msgs)
add_library(bolter::msgs_testing ALIAS bolter_msgs_testing)

bolter_add_unit_test(msgs_test SOURCES test/msgs_test.cpp LIBS bolter::msgs_testing fastcdr)
