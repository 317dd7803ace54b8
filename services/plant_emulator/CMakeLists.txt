# bolter-plant-emulator: six simulated joints, lockstep or real time.
add_library(bolter_plant_emulator_core INTERFACE)
target_include_directories(bolter_plant_emulator_core INTERFACE include)

bolter_add_unit_test(plant_emulator_test
  SOURCES test/command_intake_test.cpp
  LIBS bolter_plant_emulator_core Threads::Threads)
