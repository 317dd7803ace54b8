# Helpers that register tests with ctest.
#
# bolter_add_unit_test(<name> SOURCES ... LIBS ...)
#   A GoogleTest executable with no DDS traffic; discovered test by test.
#
# bolter_add_dds_test(<name> COMMAND ... [LABELS ...] [TIMEOUT s])
#   A test that starts DDS participants. It always runs inside its own private network namespace
#   with only loopback up (tools/bolter-isolated), so no traffic leaves the machine and tests that
#   ctest runs in parallel cannot see each other.
function(bolter_add_unit_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  bolter_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

function(bolter_add_dds_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "COMMAND;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_test(NAME ${name} COMMAND ${BOLTER_ISOLATED} ${ARG_COMMAND})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "dds;${ARG_LABELS}"
    ENVIRONMENT "BOLTER_SOURCE_DIR=${BOLTER_SOURCE_DIR};BOLTER_BUILD_DIR=${PROJECT_BINARY_DIR}")
endfunction()
