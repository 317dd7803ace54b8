# bolter-joint-controller: one joint's FO-PD/PD/PID loop (run once per joint).
# bolter_service_rt: the real-time options shared by every service of this repository.
add_library(bolter_service_rt STATIC src/rt_options.cpp)
target_include_directories(bolter_service_rt PUBLIC include)
target_link_libraries(bolter_service_rt PUBLIC CLI11::CLI11 PRIVATE fmt::fmt)
bolter_warnings(bolter_service_rt)

# bolter_service_runtime: READY handshake, heartbeat (DDS through bolter::transport).
add_library(bolter_service_runtime STATIC src/service_runtime.cpp)
target_include_directories(bolter_service_runtime PUBLIC include)
target_link_libraries(bolter_service_runtime PUBLIC bolter::transport bolter_service_rt
  bolter::app PRIVATE fmt::fmt spdlog::spdlog)
bolter_warnings(bolter_service_runtime)

# bolter_service_setup: parameter-file entry -> plant model, controller, shaper (shared by the
# services and the system tests).
add_library(bolter_service_setup STATIC src/joint_setup.cpp)
target_include_directories(bolter_service_setup PUBLIC include)
target_link_libraries(bolter_service_setup PUBLIC bolter::config bolter::plant bolter::controller
  bolter::shaping bolter::analysis bolter::simulation PRIVATE fmt::fmt)
bolter_warnings(bolter_service_setup)

add_library(bolter_joint_controller_core STATIC src/controller_core.cpp)
target_include_directories(bolter_joint_controller_core PUBLIC include)
bolter_warnings(bolter_joint_controller_core)

bolter_add_unit_test(joint_controller_test
  SOURCES test/controller_core_test.cpp
  LIBS bolter_joint_controller_core)
bolter_add_unit_test(joint_setup_test
  SOURCES test/joint_setup_test.cpp
  LIBS bolter_service_setup)
bolter_add_unit_test(service_runtime_test
  SOURCES test/hot_path_qos_test.cpp
  LIBS bolter_service_runtime)
# Its own binary: it replaces the global operator new to count allocations.
bolter_add_unit_test(joint_controller_no_allocation_test
  SOURCES test/no_allocation_test.cpp
  LIBS bolter_joint_controller_core bolter_service_setup bolter::controller
    bolter_allocation_counter)
target_compile_definitions(joint_controller_no_allocation_test PRIVATE
  BOLTER_DEFAULT_PARAMS="${BOLTER_SOURCE_DIR}/deploy/params/joints.yaml")

add_executable(bolter-joint-controller src/main.cpp src/joint_node.cpp)
target_link_libraries(bolter-joint-controller PRIVATE bolter_joint_controller_core
  bolter_service_setup bolter_service_runtime bolter::controller fmt::fmt)
bolter_warnings(bolter-joint-controller)
target_link_libraries(bolter-joint-controller PRIVATE bolter::log)
