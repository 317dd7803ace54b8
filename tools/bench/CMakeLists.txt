# bolter-bench-rtt: round-trip benchmark of the transport against the raw vendor APIs, ddsperf and
# plain UDP. A tool writing a results table, not a timed test; see README.md.
if(NOT BOLTER_BUILD_BENCHMARKS)
  return()
endif()
foreach(dep bolter::transport bolter::msgs_fastdds bolter::msgs_cyclone)
  if(NOT TARGET ${dep})
    # e.g. -DBOLTER_SKIP_DIRS=transport: the bench needs every one of them.
    message(STATUS "tools/bench skipped: target ${dep} is not part of this build")
    return()
  endif()
endforeach()

find_program(BOLTER_DDSPERF ddsperf)
if(NOT BOLTER_DDSPERF)
  set(BOLTER_DDSPERF /usr/bin/ddsperf)  # cyclonedds-tools; the ddsperf rows fail clearly without it
endif()

# The raw rows live in their own libraries: fastddsgen and idlc both generate a bolter.h, and each
# raw row sees only its own vendor's generated code and headers.
add_library(bolter_bench_raw_qos STATIC src/raw_qos.cpp)
target_link_libraries(bolter_bench_raw_qos PUBLIC bolter::transport)
bolter_warnings(bolter_bench_raw_qos)

add_library(bolter_bench_raw_fast STATIC src/raw_fast_endpoint.cpp)
target_link_libraries(bolter_bench_raw_fast PRIVATE bolter::msgs_fastdds bolter_bench_raw_qos)
bolter_warnings(bolter_bench_raw_fast)

add_library(bolter_bench_raw_cyclone STATIC src/raw_cyclone_endpoint.cpp)
target_link_libraries(bolter_bench_raw_cyclone PRIVATE bolter::msgs_cyclone bolter_bench_raw_qos)
bolter_warnings(bolter_bench_raw_cyclone)

add_executable(bolter-bench-rtt
  src/main.cpp
  src/rtt_table.cpp
  src/role.cpp
  src/ping_driver.cpp
  src/stats.cpp
  src/child_process.cpp
  src/udp_endpoint.cpp
  src/transport_endpoint.cpp)
target_compile_definitions(bolter-bench-rtt PRIVATE BOLTER_DDSPERF="${BOLTER_DDSPERF}")
target_link_libraries(bolter-bench-rtt PRIVATE
  bolter_bench_raw_fast bolter_bench_raw_cyclone bolter_bench_raw_qos bolter::transport
  CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
bolter_warnings(bolter-bench-rtt)

# Smoke test: the tool runs a tiny count on two rows and prints its table. No timing assertions.
bolter_add_dds_test(bench_rtt_smoke
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/smoke-test.sh $<TARGET_FILE:bolter-bench-rtt>
  LABELS bench-smoke
  TIMEOUT 120)

# bolter-bench-steps: CPU cost of the transport's per-sample steps on its Cyclone path against
# the raw C API (Google Benchmark); explains the overhead bolter-bench-rtt reports.
add_executable(bolter-bench-steps src/steps_bench.cpp)
target_link_libraries(bolter-bench-steps PRIVATE bolter::transport bolter::msgs_cyclone
  benchmark::benchmark)
bolter_warnings(bolter-bench-steps)

# bolter-bench-loop: the minimal seven-process loops (plain UDP, raw Cyclone, raw Fast DDS; no
# project code on the data path) that tools/launcher/bench/run-bench.sh puts the project beside.
# Its parent measures the children's CPU as the launcher does (bolter_launcher's
# process_cpu_seconds: measurement only, not on the data path), so it needs the launcher.
if(NOT "launcher" IN_LIST BOLTER_SKIP_DIRS)
add_library(bolter_bench_loop_cyclone STATIC src/loop_cyclone.cpp)
target_link_libraries(bolter_bench_loop_cyclone PRIVATE bolter::msgs_cyclone)
bolter_warnings(bolter_bench_loop_cyclone)
add_library(bolter_bench_loop_fast STATIC src/loop_fast.cpp)
target_link_libraries(bolter_bench_loop_fast PRIVATE bolter::msgs_fastdds)
bolter_warnings(bolter_bench_loop_fast)
add_executable(bolter-bench-loop src/loop_main.cpp src/loop_core.cpp src/loop_udp.cpp
  src/child_process.cpp)
target_link_libraries(bolter-bench-loop PRIVATE bolter_bench_loop_cyclone bolter_bench_loop_fast
  bolter_launcher CLI11::CLI11 Threads::Threads)
bolter_warnings(bolter-bench-loop)
bolter_add_dds_test(bench_loop_smoke
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/loop-smoke-test.sh $<TARGET_FILE:bolter-bench-loop>
  LABELS bench-smoke
  TIMEOUT 120)
# The closed-loop benchmark script end to end on a few short rows (needs the launcher and services).
if(TARGET bolter-plant-emulator AND TARGET bolter-joint-controller)
  bolter_add_dds_test(launcher_bench_smoke
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/loop-bench-smoke-test.sh ${CMAKE_BINARY_DIR}
    LABELS bench-smoke
    TIMEOUT 180)
  # Its SCHED_FIFO rows would take the CPUs from the real-time tests beside it: alone.
  set_tests_properties(launcher_bench_smoke PROPERTIES RUN_SERIAL TRUE)
  # One boom against two (tools/launcher/bench/booms-bench.sh), briefly; 21 processes: alone.
  bolter_add_dds_test(booms_bench_smoke
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/booms-bench-smoke-test.sh ${CMAKE_BINARY_DIR}
    LABELS bench-smoke
    TIMEOUT 180)
  set_tests_properties(booms_bench_smoke PROPERTIES RUN_SERIAL TRUE)
endif()
endif()
