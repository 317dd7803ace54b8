# bolter::shaping - input shapers (design, residual vibration, sampled convolution). No DDS.
add_library(bolter_shaping
  src/shaper.cpp
  src/ei_design.cpp
  src/sampled_shaper.cpp)
add_library(bolter::shaping ALIAS bolter_shaping)
target_include_directories(bolter_shaping PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bolter_shaping PRIVATE Eigen3::Eigen)
bolter_warnings(bolter_shaping)

bolter_add_unit_test(shaping_test
  SOURCES test/shaper_test.cpp test/sampled_shaper_test.cpp
  LIBS bolter::shaping)

if(BOLTER_BUILD_BENCHMARKS)
  add_executable(shaping_bench bench/sampled_shaper_bench.cpp)
  target_link_libraries(shaping_bench PRIVATE bolter::shaping benchmark::benchmark_main)
  bolter_warnings(shaping_bench)
endif()
