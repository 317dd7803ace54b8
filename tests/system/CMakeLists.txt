# System tests (ctest label "system"): the distributed loop started by bolter-launch against the
# monolithic sampled loop and the offline analysis, the launcher as a user drives it, and smoke
# tests of every binary. Each case is its own ctest test, in its own network namespace.
add_executable(bolter-step-source step_source.cpp)
target_link_libraries(bolter-step-source PRIVATE bolter_service_setup bolter_service_runtime
  fmt::fmt)
bolter_warnings(bolter-step-source)

add_executable(system_test system_loop_test.cpp system_launcher_test.cpp
                           system_binaries_test.cpp)
target_link_libraries(system_test PRIVATE bolter_launcher bolter_service_setup bolter::planner
  bolter::metrics bolter::analysis bolter::simulation fmt::fmt GTest::gtest GTest::gtest_main
  GTest::gmock)
target_compile_definitions(system_test PRIVATE
  BOLTER_SYSTEM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  BOLTER_SOURCE_DIR_PATH="${BOLTER_SOURCE_DIR}"
  BOLTER_BUILD_DIR_PATH="${PROJECT_BINARY_DIR}"
  BOLTER_LAUNCH_BINARY="$<TARGET_FILE:bolter-launch>")
bolter_warnings(system_test)
# The launched binaries must exist when ctest runs this.
add_dependencies(system_test bolter-launch bolter-plant-emulator bolter-joint-controller
  bolter-shaper bolter-planner bolter-step-source bolter-recorder bolter-bag bolter-bridge)

set(_system_cases
  "distributed_equals_monolithic_cyclone:DistributedEqualsMonolithic.OnCyclone"
  "distributed_equals_monolithic_fast:DistributedEqualsMonolithic.OnFast"
  "distributed_equals_monolithic_mixed:DistributedEqualsMonolithic.OnMixedVendors"
  "distributed_equals_monolithic_composed:DistributedEqualsMonolithic.WithTheControllersComposedInOneProcess"
  "lockstep_runs_bit_identical:DistributedEqualsMonolithic.TwoIdenticalRunsAreIdenticalBitForBit"
  "shaping_reduces_overshoot_as_predicted:CompositeController.*"
  "nonlinear_plant_follows_a_move:NonlinearPlant.*"
  "launcher_runs_scenario_cleanly:Launcher.RunsADeploymentWithAScenarioAndLeavesNothingBehind"
  "launcher_jog_by_name:Launcher.JogsAJointByTheNameOfTheDeploymentsParameterFile"
  "launcher_steps_to_goal_ticks:Launcher.StepsThePlantExactlyToEachGoalTick"
  "launcher_ctrl_c:Launcher.CtrlCStopsEverythingCleanly"
  "launcher_shipped_composed:Launcher.ShippedComposedDeploymentRunsAMoveAndKeepsItsRecording"
  "launcher_no_record:Launcher.NoRecordStartsNoRecorder"
  "launcher_control_qos:Launcher.RunsAMoveWithTheCatalogueControlQos"
  "launcher_bad_input:Launcher.Malformed*:Launcher.Missing*"
  "binaries_smoke:Binaries.*")
foreach(entry ${_system_cases})
  string(REPLACE ":" ";" parts "${entry}")
  list(GET parts 0 name)
  list(SUBLIST parts 1 -1 filters)
  string(REPLACE ";" ":" filter "${filters}")
  bolter_add_dds_test(system.${name} COMMAND $<TARGET_FILE:system_test> --gtest_filter=${filter}
    LABELS system TIMEOUT 240)
endforeach()

# systemd's notification protocol through real services (Type=notify, WatchdogSec).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
bolter_add_dds_test(system.sd_notify
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/sd_notify_test.py
          $<TARGET_FILE:bolter-planner> $<TARGET_FILE:bolter-shaper> $<TARGET_FILE:bolter-recorder>
          ${BOLTER_SOURCE_DIR}/deploy/params/joints.yaml
  LABELS system TIMEOUT 90)

# The transport profile between a real shaper and a real controller, on both vendors
# (common/service/README.md, transport profile).
add_executable(transport_profile_system_test transport_profile_test.cpp)
target_include_directories(transport_profile_system_test PRIVATE
  ${BOLTER_SOURCE_DIR}/services/recorder/test)  # process_support.hpp
target_link_libraries(transport_profile_system_test PRIVATE fmt::fmt GTest::gtest GTest::gtest_main)
target_compile_definitions(transport_profile_system_test PRIVATE
  BOLTER_SOURCE_DIR_PATH="${BOLTER_SOURCE_DIR}"
  BOLTER_SHAPER_BINARY="$<TARGET_FILE:bolter-shaper>"
  BOLTER_CONTROLLER_BINARY="$<TARGET_FILE:bolter-joint-controller>")
bolter_warnings(transport_profile_system_test)
add_dependencies(transport_profile_system_test bolter-shaper bolter-joint-controller)
foreach(entry
    "mismatch_cyclone_fast:TransportProfile.DisagreeingHotQosIsNamedShaperCycloneControllerFast"
    "mismatch_fast_cyclone:TransportProfile.DisagreeingHotQosIsNamedShaperFastControllerCyclone"
    "mismatch_layout:TransportProfile.DisagreeingLayoutNamesTheMissingTopics"
    "agreement:TransportProfile.AgreeingProfilesLogTheAgreementAndNoError"
    "usage_conflict:TransportProfile.AFlagThatContradictsTheProfileIsAUsageErrorNamingBoth")
  string(REPLACE ":" ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 filter)
  bolter_add_dds_test(system.transport_profile_${name}
    COMMAND $<TARGET_FILE:transport_profile_system_test> --gtest_filter=${filter}
    LABELS system TIMEOUT 90)
endforeach()

# A bolting plan (deploy/plans/roof-3x3.yaml) in a lockstep run: every hole within 2 mm and
# 0.2 deg at the bit, recorded, and its replay check EQUAL (bolting_plan_test.py). 138 s of
# plant time run twice (the run and its replay check): about 5 min on two cores, several times
# that in a Debug+ASan build, so label "long", which the sanitizer stage leaves out (the
# planner's tool-space and plan code runs there in its unit tests).
bolter_add_dds_test(system.bolting_plan
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bolting_plan_test.py
          ${PROJECT_BINARY_DIR} ${BOLTER_SOURCE_DIR}
  LABELS system long TIMEOUT 3600)

# Both booms drilling their halves of the roof side by side (deploy/scenarios/two-booms-roof.txt,
# 2 x 9 holes) in one lockstep run: every hole within 2 mm and 0.2 deg at the bit, the booms
# never closer than the planner's clearance over the recorded run, and the replay check EQUAL
# (two_booms_bolting_test.py). 140 s of plant time for 19 processes, run twice: about 5 min on
# two cores; "long" like system.bolting_plan, and alone (RUN_SERIAL) like system.two_booms.
bolter_add_dds_test(system.two_booms_bolting
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/two_booms_bolting_test.py
          ${PROJECT_BINARY_DIR} ${BOLTER_SOURCE_DIR}
  LABELS system long TIMEOUT 3600)
set_tests_properties(system.two_booms_bolting PROPERTIES RUN_SERIAL TRUE)

# The machine's two booms (deploy/deployments/two-booms.yaml, 19 processes) in one lockstep run:
# each boom at its own goals' targets and never at the other's, every tick recorded, and the
# replay check EQUAL (two_booms_test.py). 11 s of plant time, run twice; alone, so that its 19
# processes do not starve another test (nor it them) on two cores. Labelled "heavy": a
# Debug+ASan build of 19 processes takes three and a half minutes alone over it, so the
# sanitizer stage leaves it out (the multi-arm planner, recorder, replay and launcher code runs
# there in their unit tests, and every binary in the single-boom system tests).
bolter_add_dds_test(system.two_booms
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/two_booms_test.py
          ${PROJECT_BINARY_DIR} ${BOLTER_SOURCE_DIR}
  LABELS system heavy TIMEOUT 900)
set_tests_properties(system.two_booms PROPERTIES RUN_SERIAL TRUE)
