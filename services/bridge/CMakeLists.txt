# bolter-bridge: the system's topics over the Foxglove WebSocket protocol (README.md).
# bolter_bridge_server: the WebSocket server on Boost.Beast (header-only), no DDS.
find_package(Boost 1.74 REQUIRED)

add_library(bolter_bridge_server STATIC src/ws_server.cpp src/outbox_stream.cpp src/static_files.cpp)
target_include_directories(bolter_bridge_server PUBLIC src)
target_link_libraries(bolter_bridge_server PUBLIC bolter::foxglove Boost::headers
  Threads::Threads PRIVATE fmt::fmt)
bolter_warnings(bolter_bridge_server)
# GCC 12 at -O2 and above reports Asio's own scheduler (scheduler.ipp, thread_info of the
# running thread) as a potential null dereference once it is inlined into this file; the
# pointer is the calling thread's, set by io_context::run. Only this warning, only the files
# that run an io_context.
set_source_files_properties(src/ws_server.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)

add_executable(bolter-bridge src/main.cpp src/hmi_config.cpp src/hmi_plans.cpp)
target_link_libraries(bolter-bridge PRIVATE bolter_bridge_server bolter::msgs_idl bolter::bolting
  bolter_service_runtime bolter_service_setup bolter::transport bolter::transport_cdr bolter::log CLI11::CLI11
  bolter::config bolter::app nlohmann_json::nlohmann_json fmt::fmt)
bolter_warnings(bolter-bridge)

bolter_add_unit_test(bolter_bridge_static_files_test SOURCES test/static_files_test.cpp
  LIBS bolter_bridge_server bolter::test_files)
bolter_add_unit_test(bolter_bridge_hmi_plans_test SOURCES test/hmi_plans_test.cpp src/hmi_plans.cpp
  LIBS bolter::bolting bolter::msgs bolter::test_files nlohmann_json::nlohmann_json fmt::fmt)
target_include_directories(bolter_bridge_hmi_plans_test PRIVATE src)
target_compile_definitions(bolter_bridge_hmi_plans_test PRIVATE
  BOLTER_SOURCE_DIR_PATH="${BOLTER_SOURCE_DIR}")
# The WebSocket server against Beast's client role. Its server listens on loopback, so the cases
# run as one test inside a private network namespace (tools/bolter-isolated).
add_executable(bolter_bridge_ws_server_test test/ws_server_test.cpp)
target_link_libraries(bolter_bridge_ws_server_test PRIVATE bolter_bridge_server GTest::gtest
  GTest::gtest_main)
bolter_warnings(bolter_bridge_ws_server_test)
set_source_files_properties(test/ws_server_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
add_test(NAME bridge.ws_server COMMAND ${BOLTER_ISOLATED}
  $<TARGET_FILE:bolter_bridge_ws_server_test>)
set_tests_properties(bridge.ws_server PROPERTIES TIMEOUT 60 LABELS "bridge;unit")

# The benchmark's smoke test: the no-bridge row and four clients on every channel (every reader
# created, every sample path taken), once, 3 s each, into the build tree (bench/run-bench.sh
# writes bench/RESULTS.md from a full run).
bolter_add_dds_test(bridge.bench_smoke
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench/run-bench.sh -b ${PROJECT_BINARY_DIR} -t 3 -n 1 -r 3
          -o ${CMAKE_CURRENT_BINARY_DIR}/bench-smoke.md
  LABELS bridge bench-smoke TIMEOUT 180)

# The web HMI (web/, README.md): esbuild bundles web/src/hmi.js with its npm packages
# (web/node_modules, installed by tools/setup-deps.sh from web/package-lock.json) into
# <build>/web, where the build tree's bridge finds it (bolter::app Layout::web_dir); installed
# to share/bolter/web. Never in the source tree.
find_program(BOLTER_NODE node)
set(_web ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(_esbuild ${_web}/node_modules/.bin/esbuild)
if(NOT BOLTER_NODE)
  message(STATUS "bolter: web HMI skipped: node not found (tools/setup-deps.sh installs nodejs "
                 "and the HMI's npm packages); the bridge answers HTTP with 404")
elseif(NOT EXISTS ${_esbuild})
  message(STATUS "bolter: web HMI skipped: ${_web}/node_modules has no esbuild (run "
                 "tools/setup-deps.sh, which runs npm ci there)")
else()
  set(BOLTER_WEB_DIR ${PROJECT_BINARY_DIR}/web)
  file(GLOB _web_sources CONFIGURE_DEPENDS ${_web}/src/*)
  add_custom_command(
    OUTPUT ${BOLTER_WEB_DIR}/hmi.js ${BOLTER_WEB_DIR}/index.html ${BOLTER_WEB_DIR}/hmi.css
    COMMAND ${CMAKE_COMMAND} -E make_directory ${BOLTER_WEB_DIR}
    COMMAND ${_esbuild} ${_web}/src/hmi.js --bundle --format=iife --target=chrome100,firefox100
            --log-level=warning --outfile=${BOLTER_WEB_DIR}/hmi.js
    COMMAND ${CMAKE_COMMAND} -E copy ${_web}/src/index.html ${_web}/src/hmi.css ${BOLTER_WEB_DIR}
    DEPENDS ${_web_sources} ${_web}/package-lock.json
    COMMENT "web HMI: bundling web/src into ${BOLTER_WEB_DIR}"
    VERBATIM)
  add_custom_target(bolter-hmi ALL DEPENDS ${BOLTER_WEB_DIR}/hmi.js)
  install(FILES ${BOLTER_WEB_DIR}/hmi.js ${BOLTER_WEB_DIR}/index.html ${BOLTER_WEB_DIR}/hmi.css
    DESTINATION share/bolter/web)
endif()
