# The operator's uses of the README, run as written: a live system joined from a second terminal
# (two_terminal_session.py), the recorded-run walk-through (readme_walkthrough.py) and the
# identification of a joint (readme_identify.py).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
bolter_add_dds_test(operator.two_terminal_session
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/two_terminal_session.py
          ${PROJECT_BINARY_DIR} ${BOLTER_SOURCE_DIR}
  LABELS system operator TIMEOUT 240)
bolter_add_dds_test(operator.readme_walkthrough
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/readme_walkthrough.py
          ${PROJECT_BINARY_DIR} ${BOLTER_SOURCE_DIR}
  LABELS system operator recorder TIMEOUT 600)
# The README's identification and retuning of a joint from a recorded run (readme_identify.py).
bolter_add_dds_test(operator.readme_identify
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/readme_identify.py
          ${PROJECT_BINARY_DIR} ${BOLTER_SOURCE_DIR}
  LABELS system operator recorder TIMEOUT 300)
# Each runs the whole system (ten processes, real time for the session): alone, so that under
# ASan with ctest -j2 they do not starve the other system tests.
bolter_add_dds_test(operator.host_loopback
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/host_loopback.py
          ${PROJECT_BINARY_DIR} ${BOLTER_SOURCE_DIR}
  LABELS system operator TIMEOUT 180)
# Command authority: two consoles on the live system, one in command at a time; the other's
# emergency stop obeyed (common/planner authority.hpp).
bolter_add_dds_test(operator.two_console_authority
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/two_console_authority.py
          ${PROJECT_BINARY_DIR} ${BOLTER_SOURCE_DIR}
  LABELS system operator TIMEOUT 240)
# The README's bolting plan typed at the console of the live system (console_bolting_plan.py).
bolter_add_dds_test(operator.console_bolting_plan
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/console_bolting_plan.py
          ${PROJECT_BINARY_DIR} ${BOLTER_SOURCE_DIR}
  LABELS system operator TIMEOUT 400)
set_tests_properties(operator.two_terminal_session operator.readme_walkthrough
  operator.host_loopback operator.two_console_authority operator.console_bolting_plan
  PROPERTIES RUN_SERIAL TRUE)
# The session runs at 1 kHz on the wall clock and asserts what the joints did meanwhile (the
# pose held, the jog cut short): label "timing", which the sanitizer stage leaves out.
set_tests_properties(operator.two_terminal_session operator.two_console_authority
  operator.console_bolting_plan PROPERTIES LABELS "dds;system;operator;timing")
# Every installed program's --version, --help (units and defaults), and its answer to an
# unknown option; parser only, no DDS.
add_test(NAME operator.command_line_conventions
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/conventions_test.py
          ${PROJECT_BINARY_DIR})
set_tests_properties(operator.command_line_conventions PROPERTIES LABELS "operator;unit"
  TIMEOUT 120)
