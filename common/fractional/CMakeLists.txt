# bolter::fractional - fractional-order operators s^alpha: exact response, (refined) Oustaloup
# approximations realised as Tustin second-order sections, Gruenwald-Letnikov. No DDS.
add_library(bolter_fractional
  src/exact.cpp
  src/oustaloup.cpp
  src/sos_filter.cpp
  src/grunwald_letnikov.cpp
  src/fractional_operator.cpp)
add_library(bolter::fractional ALIAS bolter_fractional)
target_include_directories(bolter_fractional PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
bolter_warnings(bolter_fractional)

bolter_add_unit_test(fractional_test
  SOURCES test/oustaloup_test.cpp test/sos_filter_test.cpp test/grunwald_letnikov_test.cpp
          test/fractional_operator_test.cpp
  LIBS bolter::fractional)

if(BOLTER_BUILD_BENCHMARKS)
  add_executable(fractional_bench bench/fractional_bench.cpp)
  target_link_libraries(fractional_bench PRIVATE bolter::fractional benchmark::benchmark_main)
  bolter_warnings(fractional_bench)
endif()
