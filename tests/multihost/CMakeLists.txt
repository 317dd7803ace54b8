# Multi-host tests (ctest label "multihost"): onboard computers as network namespaces joined by
# a bridge in a namespace the test makes (netns_lab.py), each running `bolter-launch --host`.
# They need root (ctest runs as root in CI) and run inside tools/bolter-isolated like every DDS
# test, so even the namespaces they create hang off a private one.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
foreach(case closed_loop_cyclone closed_loop_mixed secure_closed_loop network_intruder
    onboard_intruder link_cut wrong_host)
  bolter_add_dds_test(multihost.${case}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/multihost_test.py
            ${PROJECT_BINARY_DIR} ${case}
    LABELS multihost system TIMEOUT 240)
  # Each runs a dozen processes (secured: with crypto); alone, so that under ASan with
  # ctest -j2 they neither time out nor starve the other system tests.
  set_tests_properties(multihost.${case} PROPERTIES RUN_SERIAL TRUE)
endforeach()
# link_cut and onboard_intruder run the shipped onboard.yaml in real time at 1 kHz (valves held
# for the length of the cut; the move followed): label "timing", which the sanitizer stage
# leaves out (a Debug+ASan build of a dozen processes does not keep 1 kHz on two cores: 24 % of
# ticks on time there).
set_tests_properties(multihost.link_cut multihost.onboard_intruder
  PROPERTIES LABELS "dds;multihost;system;timing")
