# bolter-joint-controller: one joint's FO-PD/PD/PID loop (run once per joint).
# The service skeleton it links (bolter_service_*) is common/service; its per-tick core is
# common/loop.
add_executable(bolter-joint-controller src/main.cpp src/joint_node.cpp)
target_link_libraries(bolter-joint-controller PRIVATE bolter::loop
  bolter_service_setup bolter_service_runtime bolter::controller fmt::fmt)
bolter_warnings(bolter-joint-controller)
target_link_libraries(bolter-joint-controller PRIVATE bolter::log)

# Lifecycle states on ControllerStatus: real controller processes over real DDS.
add_executable(joint_controller_lifecycle_test test/lifecycle_dds_test.cpp)
target_include_directories(joint_controller_lifecycle_test PRIVATE
  ${BOLTER_SOURCE_DIR}/services/recorder/test)  # process_support.hpp
target_link_libraries(joint_controller_lifecycle_test PRIVATE bolter_service_runtime
  bolter::transport fmt::fmt GTest::gtest GTest::gtest_main)
target_compile_definitions(joint_controller_lifecycle_test PRIVATE
  BOLTER_CONTROLLER_BINARY="$<TARGET_FILE:bolter-joint-controller>"
  BOLTER_SOURCE_DIR_PATH="${BOLTER_SOURCE_DIR}")
bolter_warnings(joint_controller_lifecycle_test)
add_dependencies(joint_controller_lifecycle_test bolter-joint-controller)
bolter_add_dds_test(joint_controller.lifecycle_states
  COMMAND $<TARGET_FILE:joint_controller_lifecycle_test> LABELS system TIMEOUT 120)

# Parameter changes of a running controller: real processes (controller, recorder, bolter-bag
# check-component) over real DDS.
add_executable(joint_controller_parameter_change_test test/parameter_change_dds_test.cpp)
target_include_directories(joint_controller_parameter_change_test PRIVATE
  ${BOLTER_SOURCE_DIR}/services/recorder/test)  # process_support.hpp
target_link_libraries(joint_controller_parameter_change_test PRIVATE bolter_service_runtime
  bolter_service_setup bolter::controller bolter_recording bolter::transport fmt::fmt
  GTest::gtest GTest::gtest_main)
target_compile_definitions(joint_controller_parameter_change_test PRIVATE
  BOLTER_CONTROLLER_BINARY="$<TARGET_FILE:bolter-joint-controller>"
  BOLTER_RECORDER_BINARY="$<TARGET_FILE:bolter-recorder>"
  BOLTER_BAG_BINARY="$<TARGET_FILE:bolter-bag>"
  BOLTER_SOURCE_DIR_PATH="${BOLTER_SOURCE_DIR}")
bolter_warnings(joint_controller_parameter_change_test)
add_dependencies(joint_controller_parameter_change_test bolter-joint-controller bolter-recorder
  bolter-bag)
foreach(case
    "accepted_mid_motion:ParameterChangeDds.AnAcceptedChangeMidMotion*"
    "unstable_set_refused:ParameterChangeDds.AnUnstableSetIsRefused*"
    "replayed_from_recording:ParameterChangeDds.ARecordedChangeIsReplayed*")
  string(REPLACE ":" ";" parts "${case}")
  list(GET parts 0 name)
  list(GET parts 1 filter)
  bolter_add_dds_test(joint_controller.parameter_change_${name}
    COMMAND $<TARGET_FILE:joint_controller_parameter_change_test> --gtest_filter=${filter}
    LABELS system TIMEOUT 180)
endforeach()
