# The skeleton every bolter service is built on (include path bolter/services/):
#   bolter_service_rt      real-time options (scheduling, CPU affinity, memory locking)
#   bolter_service_profile the transport profile: layout and QoS per topic, its file, its
#                          options, the comparison of two announcements (no DDS)
#   bolter_service_runtime READY handshake, heartbeat, the profile announcement (DDS through
#                          bolter::transport)
#   bolter_service_setup   a parameter-file entry -> plant model, controller, shaper (no DDS);
#                          used by the services, bolter-analyze and the system tests; the
#                          judgement and the request bookkeeping of parameter changes
#   bolter_service_headers concurrency.hpp and tick_ring.hpp (header-only; the others link it)
add_library(bolter_service_headers INTERFACE)
add_library(bolter::service_headers ALIAS bolter_service_headers)
target_include_directories(bolter_service_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

add_library(bolter_service_rt STATIC src/rt_options.cpp)
add_library(bolter::service_rt ALIAS bolter_service_rt)
target_link_libraries(bolter_service_rt PUBLIC bolter_service_headers CLI11::CLI11 PRIVATE fmt::fmt)
bolter_warnings(bolter_service_rt)

add_library(bolter_service_profile STATIC src/transport_profile.cpp src/profile_options.cpp)
add_library(bolter::service_profile ALIAS bolter_service_profile)
target_link_libraries(bolter_service_profile PUBLIC bolter_service_headers bolter::transport_topics
  CLI11::CLI11 PRIVATE fmt::fmt yaml-cpp)
bolter_warnings(bolter_service_profile)

add_library(bolter_service_runtime STATIC src/service_runtime.cpp src/profile_announcer.cpp)
add_library(bolter::service_runtime ALIAS bolter_service_runtime)
target_link_libraries(bolter_service_runtime PUBLIC bolter::transport bolter_service_profile bolter_service_rt
  bolter::app PRIVATE fmt::fmt spdlog::spdlog)
bolter_warnings(bolter_service_runtime)

add_library(bolter_service_setup STATIC src/joint_setup.cpp src/parameter_change.cpp
  src/change_book.cpp)
add_library(bolter::service_setup ALIAS bolter_service_setup)
target_link_libraries(bolter_service_setup PUBLIC bolter_service_headers bolter::config bolter::plant
  bolter::controller bolter::shaping bolter::analysis bolter::simulation PRIVATE fmt::fmt)
bolter_warnings(bolter_service_setup)

bolter_add_unit_test(joint_setup_test
  SOURCES test/joint_setup_test.cpp test/parameter_change_test.cpp
  LIBS bolter_service_setup)
bolter_add_unit_test(change_book_test
  SOURCES test/change_book_test.cpp
  LIBS bolter_service_setup)
bolter_add_unit_test(service_runtime_test
  SOURCES test/hot_path_qos_test.cpp
  LIBS bolter_service_profile)
bolter_add_unit_test(transport_profile_test
  SOURCES test/transport_profile_test.cpp
  LIBS bolter_service_profile)
target_compile_definitions(transport_profile_test PRIVATE
  BOLTER_PROFILES_DIR="${BOLTER_SOURCE_DIR}/deploy/profiles")
