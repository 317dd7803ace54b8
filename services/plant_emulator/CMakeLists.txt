# bolter-plant-emulator: six simulated joints, lockstep or real time.
# bolter_plant_emulator_core: engine, run control and schedulers, without DDS.
add_library(bolter_plant_emulator_core STATIC src/engine.cpp src/run_control.cpp
  src/scheduler.cpp)
target_include_directories(bolter_plant_emulator_core PUBLIC include)
# bolter_service_headers for bolter/services/concurrency.hpp (header only, no DDS).
target_link_libraries(bolter_plant_emulator_core PUBLIC bolter::plant bolter::kinematics
  bolter_service_headers
  PRIVATE fmt::fmt)
bolter_warnings(bolter_plant_emulator_core)

bolter_add_unit_test(plant_emulator_test
  SOURCES test/command_intake_test.cpp test/engine_test.cpp test/round_timer_test.cpp
    test/run_control_test.cpp test/scheduler_test.cpp test/load_engine_test.cpp
    test/gravity_engine_test.cpp
  LIBS bolter_plant_emulator_core bolter::simulation Threads::Threads)
target_compile_definitions(plant_emulator_test PRIVATE
  BOLTER_PARAMS_DIR="${BOLTER_SOURCE_DIR}/deploy/params")
bolter_add_unit_test(plant_emulator_no_allocation_test SOURCES test/no_allocation_test.cpp
  LIBS bolter_plant_emulator_core bolter_allocation_counter)
target_compile_definitions(plant_emulator_no_allocation_test PRIVATE
  BOLTER_PARAMS_DIR="${BOLTER_SOURCE_DIR}/deploy/params")

add_executable(bolter-plant-emulator src/main.cpp src/emulator.cpp)
target_link_libraries(bolter-plant-emulator PRIVATE bolter_plant_emulator_core
  bolter_service_setup bolter_service_runtime fmt::fmt Threads::Threads)
bolter_warnings(bolter-plant-emulator)
target_link_libraries(bolter-plant-emulator PRIVATE bolter::log)

# A real emulator with plant.load in its parameter file, started by bolter-launch with the
# controllers: the loaded joints settle off their references by the closed-form steady-state
# error (test/load_process_test.py derives the expectations).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
bolter_add_dds_test(plant_emulator_load_holds_off_reference
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/load_process_test.py
          $<TARGET_FILE:bolter-launch> ${CMAKE_CURRENT_SOURCE_DIR}/test/load-deployment.yaml
  LABELS plant TIMEOUT 150)
# The same with the parameter file's gravity section and the boom's geometry: every joint settles
# where its PD law balances the weight's force along its rod (test/gravity_process_test.py).
bolter_add_dds_test(plant_emulator_gravity_holds_each_joint_against_its_rod_force
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/gravity_process_test.py
          $<TARGET_FILE:bolter-launch> $<TARGET_FILE:bolter-plant-emulator>
          $<TARGET_FILE:bolter-console> ${PROJECT_SOURCE_DIR}
  LABELS plant TIMEOUT 240)
