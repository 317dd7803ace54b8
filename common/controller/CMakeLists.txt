# bolter::controller - discrete PD / PID / FO-PD / FO-PID laws at a fixed sample time with output
# limits, anti-windup and bumpless activation / parameter change. No DDS.
add_library(bolter_controller
  src/controller_params.cpp
  src/discrete_controller.cpp)
add_library(bolter::controller ALIAS bolter_controller)
target_include_directories(bolter_controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bolter_controller PUBLIC bolter::fractional)
bolter_warnings(bolter_controller)

bolter_add_unit_test(controller_test
  SOURCES test/params_test.cpp test/frequency_response_test.cpp test/time_response_test.cpp
          test/bumpless_test.cpp test/no_allocation_test.cpp test/deadband_test.cpp
  LIBS bolter::controller bolter_allocation_counter)

if(BOLTER_BUILD_BENCHMARKS)
  add_executable(controller_bench bench/controller_bench.cpp)
  target_link_libraries(controller_bench PRIVATE bolter::controller benchmark::benchmark_main)
  bolter_warnings(controller_bench)
endif()
