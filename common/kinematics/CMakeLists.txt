# bolter::kinematics - the boom's kinematic model from a geometry file: cylinder mounting
# triangles (rod extension <-> joint angle, lever arm), forward kinematics with the Jacobian,
# numerical inverse kinematics with refusals. No DDS.
add_library(bolter_kinematics
  src/cylinder_triangle.cpp
  src/geometry_yaml.cpp
  src/boom.cpp
  src/inverse.cpp
  src/gravity.cpp
  src/clearance.cpp)
add_library(bolter::kinematics ALIAS bolter_kinematics)
target_include_directories(bolter_kinematics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bolter_kinematics PUBLIC Eigen3::Eigen bolter::config PRIVATE yaml-cpp)
bolter_warnings(bolter_kinematics)

bolter_add_unit_test(kinematics_test
  SOURCES test/cylinder_triangle_test.cpp test/geometry_file_test.cpp test/forward_test.cpp
          test/inverse_test.cpp test/gravity_test.cpp test/clearance_test.cpp
          test/test_geometry.cpp
  LIBS bolter::kinematics bolter::test_files)
target_compile_definitions(kinematics_test PRIVATE
  BOLTER_PARAMS_DIR="${BOLTER_SOURCE_DIR}/deploy/params")

if(BOLTER_BUILD_BENCHMARKS)
  # Inverse kinematics per solve (median, p99) over random reachable targets; writes BENCH.md.
  add_executable(kinematics_bench bench/ik_bench.cpp)
  target_link_libraries(kinematics_bench PRIVATE bolter::kinematics)
  target_compile_definitions(kinematics_bench PRIVATE
    BOLTER_PARAMS_DIR="${BOLTER_SOURCE_DIR}/deploy/params")
  bolter_warnings(kinematics_bench)
  # Smoke: one tiny run into the build tree (no timing assertions; BENCH.md is not touched).
  add_test(NAME kinematics_bench_smoke
    COMMAND kinematics_bench --count 20 --out ${CMAKE_CURRENT_BINARY_DIR}/BENCH-smoke.md)
  set_tests_properties(kinematics_bench_smoke PROPERTIES LABELS "bench-smoke" TIMEOUT 60)
endif()
