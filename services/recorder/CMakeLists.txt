# bolter-recorder: records DDS topics into one crash-safe SQLite file (the "bag").
# bolter_recording: the bag format, the sample codec (reflection-driven) and the batching sink,
# no DDS; shared with tools/bag.
find_package(SQLite3 REQUIRED)

add_library(bolter_recording STATIC src/bag.cpp src/sample_codec.cpp
  src/recording_sink.cpp src/bag_stats.cpp src/mcap_store.cpp src/recording.cpp)
target_include_directories(bolter_recording PUBLIC include)
target_link_libraries(bolter_recording PUBLIC bolter::msgs bolter::msgs_idl bolter::transport_cdr SQLite::SQLite3 Threads::Threads
  bolter::mcap
  PRIVATE fmt::fmt)
bolter_warnings(bolter_recording)

add_executable(bolter-recorder src/main.cpp)
target_link_libraries(bolter-recorder PRIVATE bolter_recording bolter_service_runtime
  bolter_service_setup bolter::transport CLI11::CLI11 fmt::fmt)
bolter_warnings(bolter-recorder)

bolter_add_unit_test(recorder_bag_test SOURCES test/bag_test.cpp
  LIBS bolter_recording bolter::msgs_testing SQLite::SQLite3)

# Real processes over real DDS (each case in its own network namespace).
add_executable(recorder_dds_test test/recorder_dds_test.cpp)
target_link_libraries(recorder_dds_test PRIVATE bolter_recording bolter::transport fmt::fmt
  GTest::gtest GTest::gmock)
target_compile_definitions(recorder_dds_test PRIVATE
  BOLTER_RECORDER_BINARY="$<TARGET_FILE:bolter-recorder>"
  BOLTER_LAUNCH_BINARY="$<TARGET_FILE:bolter-launch>"
  BOLTER_SOURCE_DIR_PATH="${BOLTER_SOURCE_DIR}")
bolter_warnings(recorder_dds_test)
add_dependencies(recorder_dds_test bolter-recorder bolter-launch bolter-plant-emulator
  bolter-joint-controller bolter-shaper bolter-planner)
bolter_add_dds_test(recorder.sigkill_leaves_committed_batches
  COMMAND $<TARGET_FILE:recorder_dds_test> --gtest_filter=Formats/RecorderKilledWithSigkill.*
  LABELS recorder TIMEOUT 120)
bolter_add_dds_test(recorder.writer_identity_both_vendors
  COMMAND $<TARGET_FILE:recorder_dds_test> --gtest_filter=Vendors/RecorderOnVendor.*
  LABELS recorder TIMEOUT 120)
bolter_add_dds_test(recorder.zero_loss_realtime
  COMMAND $<TARGET_FILE:recorder_dds_test> --gtest_filter=RealTimeRun.* --realtime-seconds 5
  LABELS recorder system TIMEOUT 180)
# The acceptance run: 60 s at full system rate (ctest -L long). Label "timing": a
# Debug+ASan build cannot keep the full system at 1 kHz for 60 s on two cores (367 ticks/s
# there), so the sanitizer stage leaves it out; the 5 s run above stays in.
bolter_add_dds_test(recorder.zero_loss_realtime_60s
  COMMAND $<TARGET_FILE:recorder_dds_test> --gtest_filter=RealTimeRun.* --realtime-seconds 60
  LABELS recorder long timing TIMEOUT 400)
# Not beside another real-time fault run (tests/faults/CMakeLists.txt: RESOURCE_LOCK).
set_tests_properties(recorder.zero_loss_realtime_60s PROPERTIES RESOURCE_LOCK realtime_loop)

# Benchmark (prints a table; run it in a network namespace, README.md) and its smoke test.
add_executable(bolter-recorder-bench bench/recorder_bench.cpp)
target_link_libraries(bolter-recorder-bench PRIVATE bolter_recording bolter::transport
  CLI11::CLI11 fmt::fmt)
target_compile_definitions(bolter-recorder-bench PRIVATE
  BOLTER_RECORDER_BINARY="$<TARGET_FILE:bolter-recorder>"
  BOLTER_LAUNCH_BINARY="$<TARGET_FILE:bolter-launch>"
  BOLTER_SOURCE_DIR_PATH="${BOLTER_SOURCE_DIR}")
bolter_warnings(bolter-recorder-bench)
add_dependencies(bolter-recorder-bench bolter-recorder)
bolter_add_dds_test(recorder.bench_smoke
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/bench_smoke.sh $<TARGET_FILE:bolter-recorder-bench>
  LABELS recorder bench-smoke TIMEOUT 120)
target_link_libraries(bolter-recorder PRIVATE bolter::log)
