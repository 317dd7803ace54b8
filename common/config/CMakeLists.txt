# bolter::config - parameter files (YAML): a generic layered reader (src/yaml_reader.*), the
# joint-parameter schema (src/schema*.cpp, one entry per parameter) and the file parser that
# iterates it (src/params.cpp). No DDS.
add_library(bolter_config
  src/yaml_reader.cpp src/schema.cpp src/schema_doc.cpp src/sections.cpp src/params.cpp)
add_library(bolter::config ALIAS bolter_config)
target_include_directories(bolter_config PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  # Contract headers only (header-only; no link dependency on the control libraries).
  ${BOLTER_SOURCE_DIR}/common/plant/include
  ${BOLTER_SOURCE_DIR}/common/controller/include
  ${BOLTER_SOURCE_DIR}/common/fractional/include
  ${BOLTER_SOURCE_DIR}/common/shaping/include)
target_link_libraries(bolter_config PRIVATE yaml-cpp)
bolter_warnings(bolter_config)

# Prints the reference table (PARAMETERS.md) from the schema.
add_executable(bolter-config-schema tools/print_schema.cpp)
target_link_libraries(bolter-config-schema PRIVATE bolter::config)
bolter_warnings(bolter-config-schema)

bolter_add_unit_test(bolter_config_test
  SOURCES test/params_merge_test.cpp test/params_joint_rules_test.cpp
          test/params_controller_rules_test.cpp test/params_limit_rules_test.cpp
          test/schema_test.cpp test/load_params_test.cpp
  LIBS bolter::config bolter::plant bolter::controller)
target_compile_definitions(bolter_config_test PRIVATE
  BOLTER_PARAMS_DIR="${BOLTER_SOURCE_DIR}/deploy/params")

# The committed reference table must be the schema's output, so the docs cannot drift.
add_test(NAME bolter_config_schema_doc
  COMMAND ${CMAKE_COMMAND} -DGENERATOR=$<TARGET_FILE:bolter-config-schema>
          -DDOC=${CMAKE_CURRENT_SOURCE_DIR}/PARAMETERS.md
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/PARAMETERS.generated.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/test/check_schema_doc.cmake)
set_tests_properties(bolter_config_schema_doc PROPERTIES LABELS unit)
