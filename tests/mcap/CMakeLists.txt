# MCAP files of bolter-bag read by independent readers: npm's @mcap/core and Foxglove's OMG IDL
# deserializer (tests/js, installed by tools/setup-deps.sh). No DDS: the recordings are the
# golden runs of tests/recorder.
foreach(bag cyclone mixed)
  add_test(NAME mcap.export_read_by_mcap_core_${bag}
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/mcap_export_test.py $<TARGET_FILE:bolter-bag>
            ${PROJECT_SOURCE_DIR}/tests/js/mcap_dump.mjs
            ${PROJECT_SOURCE_DIR}/tests/recorder/golden/${bag}.bag
            ${CMAKE_CURRENT_BINARY_DIR}/work-${bag})
  set_tests_properties(mcap.export_read_by_mcap_core_${bag} PROPERTIES LABELS "unit;recorder"
    TIMEOUT 120)
endforeach()

# A run recorded into a bag and straight into MCAP by two recorders at once.
bolter_add_dds_test(mcap.recorder_writes_mcap_equal_to_bag
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/record_mcap_test.py $<TARGET_FILE:bolter-launch>
          ${PROJECT_SOURCE_DIR}/tests/js/mcap_dump.mjs ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work-record
  LABELS recorder system TIMEOUT 180)

# bolter-bag info/export reading MCAP (no DDS): counts against the bag's, hostile files refused.
add_test(NAME mcap.bag_tools_read_mcap
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/mcap_read_test.py $<TARGET_FILE:bolter-bag>
          ${PROJECT_SOURCE_DIR}/tests/recorder/golden/cyclone.bag
          ${CMAKE_CURRENT_BINARY_DIR}/work-read)
set_tests_properties(mcap.bag_tools_read_mcap PROPERTIES LABELS "unit;recorder" TIMEOUT 120)

# bolter-bag check and play of MCAP recordings (real processes, one network namespace).
bolter_add_dds_test(mcap.check_and_play_mcap_recordings
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/mcap_replay_test.py $<TARGET_FILE:bolter-bag>
          $<TARGET_FILE:bolter-launch> $<TARGET_FILE:bolter-recorder> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work-replay
  LABELS recorder system TIMEOUT 300)
