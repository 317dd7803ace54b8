# DDS Security tests (ctest label "security"): a PKI from tools/security/bolter-pki.sh, secured
# deployments on each vendor attacked by bolter-intruder (security_test.py), and the same attack
# on an unsecured deployment as the control.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_executable(bolter-intruder intruder.cpp)
target_link_libraries(bolter-intruder PRIVATE bolter::transport fmt::fmt)
bolter_warnings(bolter-intruder)
add_executable(bolter-goal-pair goal_pair.cpp)
target_link_libraries(bolter-goal-pair PRIVATE bolter::transport fmt::fmt)
bolter_warnings(bolter-goal-pair)

foreach(case secure_cyclone secure_fast open_control cross_vendor)
  bolter_add_dds_test(security.${case}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/security_test.py
            ${PROJECT_BINARY_DIR} ${case}
    LABELS security system TIMEOUT 240)
  # A dozen processes with crypto each; alone, so that under ASan with ctest -j2 they neither
  # time out nor starve the other system tests.
  set_tests_properties(security.${case} PROPERTIES RUN_SERIAL TRUE)
endforeach()
# Both booms, each with its boom's identities: 17 secured participants, in the main stage only
# (label heavy: the sanitizer stage leaves it out, as it does the unsecured two-boom run).
bolter_add_dds_test(security.two_booms
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/security_test.py
          ${PROJECT_BINARY_DIR} two_booms
  LABELS security system heavy TIMEOUT 300)
set_tests_properties(security.two_booms PROPERTIES RUN_SERIAL TRUE)
