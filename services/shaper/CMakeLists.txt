# bolter-shaper: per-joint input shaping of the planner's setpoints.
add_library(bolter_shaper_core STATIC src/shaper_core.cpp)
target_include_directories(bolter_shaper_core PUBLIC include)
target_link_libraries(bolter_shaper_core PUBLIC bolter::shaping bolter_service_headers)
bolter_warnings(bolter_shaper_core)

bolter_add_unit_test(shaper_service_test
  SOURCES test/shaper_core_test.cpp
  LIBS bolter_shaper_core)
bolter_add_unit_test(shaper_no_allocation_test SOURCES test/no_allocation_test.cpp
  LIBS bolter_shaper_core bolter_allocation_counter)

add_executable(bolter-shaper src/main.cpp)
target_link_libraries(bolter-shaper PRIVATE bolter_shaper_core bolter_service_setup
  bolter_service_runtime fmt::fmt)
bolter_warnings(bolter-shaper)
target_link_libraries(bolter-shaper PRIVATE bolter::log)
