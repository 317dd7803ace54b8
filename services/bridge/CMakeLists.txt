# bolter-bridge: the system's topics over the Foxglove WebSocket protocol (README.md).
# bolter_bridge_server: the WebSocket server on Boost.Beast (header-only), no DDS.
find_package(Boost 1.74 REQUIRED)

add_library(bolter_bridge_server STATIC src/ws_server.cpp)
target_include_directories(bolter_bridge_server PUBLIC src)
target_link_libraries(bolter_bridge_server PUBLIC bolter::foxglove Boost::headers
  Threads::Threads PRIVATE fmt::fmt)
bolter_warnings(bolter_bridge_server)
# GCC 12 at -O2 and above reports Asio's own scheduler (scheduler.ipp, thread_info of the
# running thread) as a potential null dereference once it is inlined into this file; the
# pointer is the calling thread's, set by io_context::run. Only this warning, only this file.
set_source_files_properties(src/ws_server.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)

add_executable(bolter-bridge src/main.cpp)
target_link_libraries(bolter-bridge PRIVATE bolter_bridge_server bolter::msgs_idl
  bolter_service_runtime bolter_service_setup bolter::transport bolter::transport_cdr bolter::log CLI11::CLI11
  fmt::fmt)
bolter_warnings(bolter-bridge)

# The benchmark's smoke test: the no-bridge row and four clients on every channel (every reader
# created, every sample path taken), once, 3 s each, into the build tree (bench/run-bench.sh
# writes bench/RESULTS.md from a full run).
bolter_add_dds_test(bridge.bench_smoke
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench/run-bench.sh -b ${PROJECT_BINARY_DIR} -t 3 -n 1 -r 3
          -o ${CMAKE_CURRENT_BINARY_DIR}/bench-smoke.md
  LABELS bridge bench-smoke TIMEOUT 180)
