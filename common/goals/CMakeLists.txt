# bolter::goals - the operator-goal language (console commands, scenario lines, bag goal lines):
# text <-> Goal <-> OperatorGoal, goal state names from the IDL. No DDS (message classes only).
add_library(bolter_goals src/goals.cpp src/scenario_line.cpp)
add_library(bolter::goals ALIAS bolter_goals)
target_include_directories(bolter_goals PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bolter_goals PUBLIC bolter::msgs PRIVATE fmt::fmt)
bolter_warnings(bolter_goals)

bolter_add_unit_test(bolter_goals_test SOURCES test/goals_test.cpp test/scenario_line_test.cpp
  test/tool_goals_test.cpp
  LIBS bolter::goals bolter::config)
target_compile_definitions(bolter_goals_test PRIVATE BOLTER_SOURCE_DIR="${BOLTER_SOURCE_DIR}")
