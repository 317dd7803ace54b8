# bolter-joint-controller: one joint's FO-PD/PD/PID loop (run once per joint).
# bolter_service_rt: the real-time options shared by every service of this repository.
add_library(bolter_service_rt STATIC src/rt_options.cpp)
target_include_directories(bolter_service_rt PUBLIC include)
target_link_libraries(bolter_service_rt PUBLIC CLI11::CLI11 PRIVATE fmt::fmt)
bolter_warnings(bolter_service_rt)

add_library(bolter_joint_controller_core STATIC src/controller_core.cpp)
target_include_directories(bolter_joint_controller_core PUBLIC include)
bolter_warnings(bolter_joint_controller_core)

bolter_add_unit_test(joint_controller_test
  SOURCES test/controller_core_test.cpp
  LIBS bolter_joint_controller_core)
