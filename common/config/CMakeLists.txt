# bolter::config - parameter files (YAML): schema, units, ranges, validation. No DDS.
add_library(bolter_config src/params.cpp)
add_library(bolter::config ALIAS bolter_config)
target_include_directories(bolter_config PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  # Contract headers only (header-only; no link dependency on the control libraries).
  ${BOLTER_SOURCE_DIR}/common/plant/include
  ${BOLTER_SOURCE_DIR}/common/controller/include
  ${BOLTER_SOURCE_DIR}/common/fractional/include)
target_link_libraries(bolter_config PRIVATE yaml-cpp)
bolter_warnings(bolter_config)

bolter_add_unit_test(bolter_config_test SOURCES test/params_test.cpp LIBS bolter::config)
target_compile_definitions(bolter_config_test PRIVATE
  BOLTER_PARAMS_DIR="${BOLTER_SOURCE_DIR}/deploy/params")
