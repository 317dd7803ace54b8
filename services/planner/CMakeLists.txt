# bolter-planner: the setpoint planner service (a thin adapter over bolter::planner).
add_library(bolter_planner_adapter STATIC src/planner_adapter.cpp)
target_include_directories(bolter_planner_adapter PUBLIC include)
target_link_libraries(bolter_planner_adapter PUBLIC bolter::planner bolter::config bolter::msgs
  bolter_service_headers)
bolter_warnings(bolter_planner_adapter)

bolter_add_unit_test(bolter_planner_adapter_test SOURCES test/planner_adapter_test.cpp
  LIBS bolter_planner_adapter bolter_allocation_counter)
target_compile_definitions(bolter_planner_adapter_test PRIVATE
  BOLTER_PARAMS_DIR="${BOLTER_SOURCE_DIR}/deploy/params")

add_executable(bolter-planner src/main.cpp)
target_link_libraries(bolter-planner PRIVATE bolter_planner_adapter bolter::goals bolter::transport bolter::app
  CLI11::CLI11 Threads::Threads)
# The service skeleton (common/service): real-time options, READY gate, heartbeat.
target_link_libraries(bolter-planner PRIVATE bolter_service_runtime)
bolter_warnings(bolter-planner)
target_link_libraries(bolter-planner PRIVATE bolter::log)
