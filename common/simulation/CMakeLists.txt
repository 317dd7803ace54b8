# bolter::simulation - the sampled joint loop (shaper -> discrete controller -> ZOH plant) built
# from the services' own per-tick classes (common/loop); the reference the distributed system
# must reproduce. No DDS.
add_library(bolter_simulation src/joint_loop.cpp src/load_robustness.cpp src/load_claim.cpp)
add_library(bolter::simulation ALIAS bolter_simulation)
target_include_directories(bolter_simulation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bolter_simulation PUBLIC bolter::plant bolter::controller bolter::shaping
  bolter::analysis bolter::planner PRIVATE bolter::loop bolter::metrics fmt::fmt)
bolter_warnings(bolter_simulation)

bolter_add_unit_test(simulation_test
  SOURCES test/joint_loop_test.cpp test/loop_plant_test.cpp test/feedforward_test.cpp
          test/load_loop_test.cpp test/load_robustness_test.cpp test/load_claim_test.cpp
          test/deadband_loop_test.cpp
  LIBS bolter::simulation bolter::analysis bolter::metrics)
