# bolter-bag: info, export (CSV, plot), play and replay checks of bolter-recorder's recordings.
# bolter_bag_tools: everything but `play`, no DDS.
add_library(bolter_bag_tools STATIC src/info.cpp src/export.cpp src/compare.cpp src/replay.cpp
  src/replay_policy.cpp src/check_plan.cpp src/changes.cpp src/export_mcap.cpp src/clearance.cpp)
target_include_directories(bolter_bag_tools PUBLIC include)
target_link_libraries(bolter_bag_tools PUBLIC bolter_recording bolter::mcap PRIVATE bolter::config bolter::goals
  bolter::service_profile bolter::kinematics bolter::transport_topics
  fmt::fmt yaml-cpp)
bolter_warnings(bolter_bag_tools)

add_executable(bolter-bag src/main.cpp src/cli_support.cpp src/play.cpp src/check_run.cpp
  src/check_component.cpp src/feed_changes.cpp)
target_link_libraries(bolter-bag PRIVATE bolter_bag_tools bolter_recording bolter_service_runtime
  bolter::app bolter::config bolter::transport CLI11::CLI11 fmt::fmt)
bolter_warnings(bolter-bag)

bolter_add_unit_test(bag_tools_test SOURCES test/bag_tools_test.cpp test/changes_test.cpp
  test/clearance_test.cpp
  LIBS bolter_bag_tools bolter::kinematics fmt::fmt)
target_compile_definitions(bag_tools_test PRIVATE
  BOLTER_PARAMS_DIR="${BOLTER_SOURCE_DIR}/deploy/params"
  BOLTER_BAG_BINARY="$<TARGET_FILE:bolter-bag>"
  BOLTER_RECORDER_BINARY="$<TARGET_FILE:bolter-recorder>")
add_dependencies(bag_tools_test bolter-bag bolter-recorder)
target_link_libraries(bolter-bag PRIVATE bolter::log)
