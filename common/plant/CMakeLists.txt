# bolter::plant - hydraulic joint models: the linear cylinder of eq. 1 (from physical parameters,
# presets, plant files), its exact ZOH discretisation, and the nonlinear emulator model
# (spool, orifices, compressible chambers, end stops) with its linearisation. No DDS.
add_library(bolter_plant
  src/hydraulic_params.cpp
  src/plant_yaml.cpp
  src/units.cpp
  src/discrete_linear_plant.cpp
  src/nonlinear_cylinder.cpp
  src/cylinder_presets.cpp
  src/linearization.cpp
  src/load.cpp)
add_library(bolter::plant ALIAS bolter_plant)
target_include_directories(bolter_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bolter_plant PRIVATE Eigen3::Eigen yaml-cpp)
bolter_warnings(bolter_plant)

bolter_add_unit_test(plant_test
  SOURCES test/hydraulic_params_test.cpp test/plant_file_test.cpp
          test/discrete_linear_plant_test.cpp test/nonlinear_cylinder_test.cpp
          test/linearization_test.cpp test/no_allocation_test.cpp test/load_test.cpp
  LIBS bolter::plant bolter_allocation_counter)
target_compile_definitions(plant_test PRIVATE
  BOLTER_PLANT_PRESET_DIR="${CMAKE_CURRENT_SOURCE_DIR}/presets")

if(BOLTER_BUILD_BENCHMARKS)
  add_executable(plant_bench bench/plant_bench.cpp)
  target_link_libraries(plant_bench PRIVATE bolter::plant benchmark::benchmark_main)
  bolter_warnings(plant_bench)
endif()
