# Recorder and replay with real processes (ctest label "recorder"): the golden recordings of
# golden/ checked against the current build, a changed gain detected, play across vendors.
# Regenerate the golden recordings with regenerate-golden.sh (README.md).
add_executable(replay_test replay_test.cpp)
target_link_libraries(replay_test PRIVATE bolter_bag_tools bolter_recording bolter::config fmt::fmt
  GTest::gtest GTest::gtest_main GTest::gmock)
target_compile_definitions(replay_test PRIVATE
  BOLTER_BAG_BINARY="$<TARGET_FILE:bolter-bag>"
  BOLTER_RECORDER_BINARY="$<TARGET_FILE:bolter-recorder>"
  BOLTER_LAUNCH_BINARY="$<TARGET_FILE:bolter-launch>"
  BOLTER_SOURCE_DIR_PATH="${BOLTER_SOURCE_DIR}")
bolter_warnings(replay_test)
add_dependencies(replay_test bolter-bag bolter-recorder bolter-launch bolter-plant-emulator
  bolter-joint-controller bolter-shaper bolter-planner)

foreach(name cyclone mixed)
  bolter_add_dds_test(recorder.golden_${name}
    COMMAND $<TARGET_FILE:bolter-bag> --no-progress check
            ${CMAKE_CURRENT_SOURCE_DIR}/golden/${name}.bag
            --deployment ${CMAKE_CURRENT_SOURCE_DIR}/deployments/golden-${name}.yaml
    LABELS recorder system TIMEOUT 120)
endforeach()
set(_replay_cases
  "replay_check_detects_changed_gain:ReplayCheck.DetectsAChangedControllerGain*"
  "replay_check_tolerance:ReplayCheck.AcceptsTheChangedGain*"
  "replay_check_refuses:ReplayCheck.Refuses*"
  "play_across_vendors:Vendors/PlayOnVendor.*"
  "play_views:PlayViews.*"
  "component_replay:ComponentReplay.*"
  "golden_paths:GoldenRecordings.*")
foreach(entry ${_replay_cases})
  string(REPLACE ":" ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 filter)
  bolter_add_dds_test(recorder.${name} COMMAND $<TARGET_FILE:replay_test> --gtest_filter=${filter}
    LABELS recorder TIMEOUT 180)
endforeach()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
bolter_add_dds_test(recorder.out_dir_new_file_per_start
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/out_dir_test.py ${PROJECT_BINARY_DIR}
  LABELS recorder TIMEOUT 120)
# Crafted recordings (an absolute or escaping service path, unknown services and options, paths
# outside the run directory, oversized and non-UTF-8 fields, a malformed parameter file, a
# truncated file, malformed samples): check refuses each with exit 2 naming the field, and no
# tool starts a process, writes outside what it was asked to or changes the file.
bolter_add_dds_test(recorder.crafted_recordings
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/crafted_recordings.py
          ${PROJECT_BINARY_DIR} ${BOLTER_SOURCE_DIR}
  LABELS recorder TIMEOUT 300)
# A run retuned at the console mid-run (controller gains and a shaper): check replays both
# changes at their recorded ticks; without the requests, or with one altered, it fails.
if(TARGET bolter-console)
  find_package(SQLite3 REQUIRED)
  add_executable(parameter_replay_test parameter_replay_test.cpp)
  target_link_libraries(parameter_replay_test PRIVATE bolter_recording fmt::fmt SQLite::SQLite3
    GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(parameter_replay_test PRIVATE
    BOLTER_BAG_BINARY="$<TARGET_FILE:bolter-bag>"
    BOLTER_LAUNCH_BINARY="$<TARGET_FILE:bolter-launch>"
    BOLTER_CONSOLE_BINARY="$<TARGET_FILE:bolter-console>"
    BOLTER_SOURCE_DIR_PATH="${BOLTER_SOURCE_DIR}")
  bolter_warnings(parameter_replay_test)
  add_dependencies(parameter_replay_test bolter-bag bolter-recorder bolter-launch bolter-console
    bolter-plant-emulator bolter-joint-controller bolter-shaper bolter-planner)
  bolter_add_dds_test(recorder.replay_check_parameter_changes
    COMMAND $<TARGET_FILE:parameter_replay_test>
    LABELS recorder system TIMEOUT 240)
endif()
# A run whose feed-forward is switched on and whose load steps at the console mid-run: both
# accepted, check replays both at their recorded ticks (EQUAL); bad values refused with the reason.
if(TARGET bolter-console)
  add_executable(feedforward_load_replay_test feedforward_load_replay_test.cpp)
  target_link_libraries(feedforward_load_replay_test PRIVATE bolter_recording fmt::fmt
    GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(feedforward_load_replay_test PRIVATE
    BOLTER_BAG_BINARY="$<TARGET_FILE:bolter-bag>"
    BOLTER_LAUNCH_BINARY="$<TARGET_FILE:bolter-launch>"
    BOLTER_CONSOLE_BINARY="$<TARGET_FILE:bolter-console>"
    BOLTER_SOURCE_DIR_PATH="${BOLTER_SOURCE_DIR}")
  bolter_warnings(feedforward_load_replay_test)
  add_dependencies(feedforward_load_replay_test bolter-bag bolter-recorder bolter-launch
    bolter-console bolter-plant-emulator bolter-joint-controller bolter-shaper bolter-planner)
  bolter_add_dds_test(recorder.replay_check_feedforward_and_load_changes
    COMMAND $<TARGET_FILE:feedforward_load_replay_test>
    LABELS recorder system TIMEOUT 240)
endif()
