# bolter::identification - estimates eq. 1's parameters (Kv, omega_h, zeta_h) of one joint from
# sampled valve commands and positions (output-error fit of the exact ZOH model). No DDS.
add_library(bolter_identification src/identify.cpp src/deadband.cpp)
add_library(bolter::identification ALIAS bolter_identification)
target_include_directories(bolter_identification PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bolter_identification PUBLIC bolter::plant PRIVATE Eigen3::Eigen)
bolter_warnings(bolter_identification)

bolter_add_unit_test(identification_test
  SOURCES test/identify_test.cpp test/deadband_test.cpp
  LIBS bolter::identification bolter::plant bolter::controller)
