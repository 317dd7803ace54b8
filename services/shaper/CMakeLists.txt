# bolter-shaper: per-joint input shaping of the planner's setpoints (its per-tick channel is common/loop).
add_executable(bolter-shaper src/main.cpp)
target_link_libraries(bolter-shaper PRIVATE bolter::loop bolter_service_setup
  bolter_service_runtime fmt::fmt)
bolter_warnings(bolter-shaper)
target_link_libraries(bolter-shaper PRIVATE bolter::log)

# A shaper change on a running shaper: a real bolter-shaper process over real DDS.
add_executable(shaper_change_dds_test test/shaper_change_dds_test.cpp)
target_include_directories(shaper_change_dds_test PRIVATE
  ${BOLTER_SOURCE_DIR}/services/recorder/test)  # process_support.hpp
target_link_libraries(shaper_change_dds_test PRIVATE bolter::loop bolter_service_setup
  bolter_service_runtime bolter::transport fmt::fmt GTest::gtest GTest::gtest_main)
target_compile_definitions(shaper_change_dds_test PRIVATE
  BOLTER_SHAPER_BINARY="$<TARGET_FILE:bolter-shaper>"
  BOLTER_SOURCE_DIR_PATH="${BOLTER_SOURCE_DIR}")
bolter_warnings(shaper_change_dds_test)
add_dependencies(shaper_change_dds_test bolter-shaper)
bolter_add_dds_test(shaper.change_refused_or_taken_over_at_its_tick
  COMMAND $<TARGET_FILE:shaper_change_dds_test> LABELS system TIMEOUT 120)
