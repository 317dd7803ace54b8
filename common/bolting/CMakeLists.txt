# bolter::bolting - bolting plans: a YAML file of holes in roadway coordinates -> holes in the
# machine frame, checked through the inverse kinematics; the hole-by-hole runner the console
# and the launcher drive. No DDS.
add_library(bolter_bolting src/plan.cpp src/runner.cpp)
add_library(bolter::bolting ALIAS bolter_bolting)
target_include_directories(bolter_bolting PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bolter_bolting PUBLIC bolter::kinematics bolter::goals
  PRIVATE fmt::fmt yaml-cpp)
bolter_warnings(bolter_bolting)

bolter_add_unit_test(bolting_test SOURCES test/plan_test.cpp test/runner_test.cpp
  LIBS bolter::bolting)
target_compile_definitions(bolting_test PRIVATE BOLTER_SOURCE_DIR="${BOLTER_SOURCE_DIR}")
