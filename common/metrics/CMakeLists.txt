# bolter::metrics - step-response figures of merit and tracking-error statistics. No DDS.
add_library(bolter_metrics
  src/step_metrics.cpp
  src/tracking.cpp)
add_library(bolter::metrics ALIAS bolter_metrics)
target_include_directories(bolter_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
bolter_warnings(bolter_metrics)

bolter_add_unit_test(metrics_test
  SOURCES test/step_metrics_test.cpp test/tracking_test.cpp
  LIBS bolter::metrics)
