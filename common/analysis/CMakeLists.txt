# bolter::analysis - frequency response, flat-phase tuning, exact stability (argument
# principle + root location), accurate continuous step response, dominant-mode identification.
# No DDS. Uses the plant / controller contract headers only (header-only, so their include
# directories are enough and this library does not wait for those components' targets).
add_library(bolter_analysis
  src/loop.cpp
  src/frequency_response.cpp
  src/stability.cpp
  src/tuning.cpp
  src/tuning_integral.cpp
  src/step_response.cpp
  src/mode.cpp)
add_library(bolter::analysis ALIAS bolter_analysis)
target_include_directories(bolter_analysis PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${PROJECT_SOURCE_DIR}/common/plant/include
  ${PROJECT_SOURCE_DIR}/common/controller/include)
target_link_libraries(bolter_analysis PUBLIC bolter::shaping)
bolter_warnings(bolter_analysis)

bolter_add_unit_test(analysis_test
  SOURCES
    test/loop_test.cpp
    test/tuning_test.cpp
    test/tuning_integral_test.cpp
    test/stability_test.cpp
    test/step_response_test.cpp
    test/mode_test.cpp
  LIBS bolter::analysis bolter::metrics Eigen3::Eigen)
