# bolter::planner - synchronized, jerk-limited point-to-point motions, jog and stop for the six
# joints, evaluated per tick without allocation. No DDS.
add_library(bolter_planner src/profile.cpp src/planner.cpp src/planned_path.cpp src/clearance.cpp
  src/authority.cpp src/tool_path.cpp
  src/tool_goals.cpp src/jog.cpp)
add_library(bolter::planner ALIAS bolter_planner)
target_include_directories(bolter_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# bolter::msgs for the IDL enums only (plain data, no DDS).
target_link_libraries(bolter_planner PUBLIC bolter::config bolter::msgs bolter::kinematics
  PRIVATE fmt::fmt)
bolter_warnings(bolter_planner)

bolter_add_unit_test(bolter_planner_profile_test SOURCES test/profile_test.cpp
  LIBS bolter::planner)
bolter_add_unit_test(bolter_planner_motion_test SOURCES test/planner_motion_test.cpp
  LIBS bolter::planner bolter::goals)
# A running jog continued by the same jog (a station's deadman renewal), or stopped first.
bolter_add_unit_test(bolter_planner_jog_test SOURCES test/jog_test.cpp
  LIBS bolter::planner bolter::goals)
# Its own binary: it counts allocations (the global operator new of bolter_allocation_counter).
bolter_add_unit_test(bolter_planner_goals_test SOURCES test/planner_goals_test.cpp
  LIBS bolter::planner bolter::goals bolter_allocation_counter)
# Command authority (authority.hpp): grant, refusal, release, keep-alive lapse, implicit grant.
bolter_add_unit_test(bolter_planner_authority_test SOURCES test/authority_test.cpp
  LIBS bolter::planner)
# Tool-space goals on the shipped boom: the straight line, the joint-space fallback, refusals,
# approach/retract, the measured bit error.
bolter_add_unit_test(bolter_planner_tool_goals_test SOURCES test/tool_goals_test.cpp
  LIBS bolter::planner)
target_compile_definitions(bolter_planner_tool_goals_test PRIVATE
  BOLTER_PARAMS_DIR="${BOLTER_SOURCE_DIR}/deploy/params")
# The planned path ahead (planned_path.cpp) against the setpoints a copy of the planner steps to.
bolter_add_unit_test(bolter_planner_planned_path_test SOURCES test/planned_path_test.cpp
  LIBS bolter::planner bolter::goals)
target_compile_definitions(bolter_planner_planned_path_test PRIVATE
  BOLTER_PARAMS_DIR="${BOLTER_SOURCE_DIR}/deploy/params")
# Two booms' closest approach along their paths, and the planner's path check.
bolter_add_unit_test(bolter_planner_clearance_test SOURCES test/clearance_test.cpp
  LIBS bolter::planner bolter::goals)
target_compile_definitions(bolter_planner_clearance_test PRIVATE
  BOLTER_PARAMS_DIR="${BOLTER_SOURCE_DIR}/deploy/params")
