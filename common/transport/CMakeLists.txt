# bolter::transport — typed publish/subscribe with named QoS profiles over Fast DDS or Cyclone DDS
# (chosen at run time). Public headers include no vendor header; the backends are
# src/fast_backend.cpp and src/cyclone_backend.cpp.
# bolter::transport_cdr: the one checked CDR decoder (no DDS), shared with the recorder and the
# bag tools.
add_library(bolter_transport_cdr STATIC src/cdr.cpp)
target_include_directories(bolter_transport_cdr PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bolter_transport_cdr PUBLIC bolter::msgs)
set_target_properties(bolter_transport_cdr PROPERTIES POSITION_INDEPENDENT_CODE ON)
bolter_warnings(bolter_transport_cdr)
add_library(bolter::transport_cdr ALIAS bolter_transport_cdr)

# bolter::transport_topics: the topic catalogue and the named QoS profiles (no DDS), for the
# libraries that reason about topics and QoS without a participant (transport profiles).
add_library(bolter_transport_topics STATIC src/catalogue.cpp src/qos.cpp)
target_include_directories(bolter_transport_topics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(bolter_transport_topics PROPERTIES POSITION_INDEPENDENT_CODE ON)
bolter_warnings(bolter_transport_topics)
add_library(bolter::transport_topics ALIAS bolter_transport_topics)

add_library(bolter_transport
  src/cli.cpp
  src/fault_injection.cpp
  src/participant.cpp
  src/shutdown.cpp
  src/type_support.cpp
  src/vendor.cpp
  src/fast_backend.cpp
  src/cyclone_backend.cpp)
target_include_directories(bolter_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bolter_transport
  PUBLIC bolter::msgs bolter::transport_cdr bolter::transport_topics CLI11::CLI11
  PRIVATE bolter::msgs_fastdds bolter::msgs_cyclone fastcdr fastrtps CycloneDDS::ddsc Threads::Threads)
bolter_warnings(bolter_transport)
add_library(bolter::transport ALIAS bolter_transport)

bolter_add_unit_test(transport_test SOURCES test/transport_test.cpp
  LIBS bolter::transport bolter::msgs_testing)
target_compile_definitions(transport_test PRIVATE
  BOLTER_TEST_IDL_FILE="${BOLTER_IDL_FILE}"
  BOLTER_TEST_FAST_XML="${PROJECT_SOURCE_DIR}/deploy/dds/fastdds-loopback.xml")

# In-process tests that start participants: run in a private network namespace.
add_executable(transport_participant_test test/participant_test.cpp)
target_link_libraries(transport_participant_test PRIVATE bolter::transport bolter::msgs_testing
  fastrtps GTest::gtest GTest::gtest_main GTest::gmock)
bolter_warnings(transport_participant_test)
bolter_add_dds_test(transport_participant_test COMMAND $<TARGET_FILE:transport_participant_test>
  LABELS transport TIMEOUT 120)
# A batching writer seen from a reader in a forked process (both vendors).
add_executable(transport_batching_test test/batching_test.cpp)
target_link_libraries(transport_batching_test PRIVATE bolter::transport GTest::gtest
  GTest::gtest_main)
bolter_warnings(transport_batching_test)
bolter_add_dds_test(transport_batching_test COMMAND $<TARGET_FILE:transport_batching_test>
  LABELS transport TIMEOUT 120)
