# bolter::loop - the per-tick logic the services run, without DDS: the controller's core (tick
# gating, lockstep pairing, real-time hold and takeover), the shaper's channel, and the discrete
# law adapter. The services wrap these in DDS; simulation::JointLoop composes the same classes.
add_library(bolter_loop STATIC src/controller_core.cpp src/shaper_channel.cpp)
add_library(bolter::loop ALIAS bolter_loop)
target_include_directories(bolter_loop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bolter_loop PUBLIC bolter_service_headers bolter::controller bolter::shaping)
bolter_warnings(bolter_loop)

bolter_add_unit_test(loop_test
  SOURCES test/controller_core_test.cpp test/shaper_channel_test.cpp
  LIBS bolter::loop)
# Own binaries: each replaces the global operator new to count allocations.
bolter_add_unit_test(controller_no_allocation_test
  SOURCES test/controller_no_allocation_test.cpp
  LIBS bolter::loop bolter_service_setup bolter_allocation_counter)
target_compile_definitions(controller_no_allocation_test PRIVATE
  BOLTER_DEFAULT_PARAMS="${BOLTER_SOURCE_DIR}/deploy/params/joints.yaml")
bolter_add_unit_test(shaper_no_allocation_test SOURCES test/shaper_no_allocation_test.cpp
  LIBS bolter::loop bolter_allocation_counter)
