# Fault injection (ctest label "faults"): real processes, faults injected with signals,
# expected outcomes asserted from what the services record and report.
if(NOT TARGET bolter-plant-emulator OR NOT TARGET bolter-joint-controller)
  return()
endif()
# "timing": the held spans are counted in plant ticks, and a starved Debug+ASan plant makes far
# fewer ticks than wall time (it does not catch up overruns): the fresh-clone ASan stage counted
# 103 held ticks for the 0.5 s stall (~475 expected) and a 106-tick hold of a healthy joint.
# The main stage runs it.
bolter_add_dds_test(faults.controller_stalled_and_killed
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/controller_faults.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
  LABELS faults timing
  TIMEOUT 120)
# Each joint's own command_timeout_ticks: two controllers stalled, only the one with the short
# timeout held ("timing": its 0.5 s stall must be a few hundred plant ticks).
bolter_add_dds_test(faults.plant_applies_each_joints_own_command_timeout
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/per_joint_timeout.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
  LABELS faults timing
  TIMEOUT 120)
# A joint state of tick 0 lost at start-up in lockstep (17 processes: "heavy", main stage only).
if(TARGET bolter-planner AND TARGET bolter-shaper AND NOT "launcher" IN_LIST BOLTER_SKIP_DIRS)
  bolter_add_dds_test(faults.lost_tick_zero_state_is_sent_again_in_lockstep
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lost_start_state.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
    LABELS faults heavy
    TIMEOUT 120)
endif()
if(TARGET bolter-console AND NOT "launcher" IN_LIST BOLTER_SKIP_DIRS)
  bolter_add_dds_test(faults.emergency_stop_holds_every_valve
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/estop.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
    LABELS faults
    TIMEOUT 120)
  # "timing": the bound on command steps assumes references on time (1 kHz), which a
  # Debug+ASan build on two cores cannot keep (its controllers hold for stale references).
  bolter_add_dds_test(faults.killed_controller_restarted_bumplessly
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/controller_restart.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
    LABELS faults timing
    TIMEOUT 120)
  # "timing": the other joints are checked for timeouts, which a starved Debug+ASan system has.
  bolter_add_dds_test(faults.restart_with_malformed_params_holds_the_joint
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/restart_bad_params.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
    LABELS faults timing
    TIMEOUT 120)
endif()
# Kill or stall each other kind of service during a motion, the whole system recorded.
if(TARGET bolter-console AND TARGET bolter-recorder AND TARGET bolter-bag AND
   NOT "launcher" IN_LIST BOLTER_SKIP_DIRS)
  foreach(case "killed:kill:planner:planner_holds_every_joint"
          "killed:kill:shaper:shaper_holds_every_joint"
          "killed:kill:plant_emulator:plant_leaves_the_others_running"
          "killed:kill:recorder:recorder_leaves_the_loop_running"
          "stalled:stall:shaper:shaper_holds_then_completes_the_move"
          "stalled:stall:plant_emulator:plant_completes_the_move"
          "flooded:flood:plant_emulator:plant_rejects_the_flood_and_completes_the_move"
          "dropped:drop:all:a_fifth_of_commands_and_states_and_completes_the_move")
    string(REPLACE ":" ";" parts "${case}")
    list(GET parts 0 prefix)
    list(GET parts 1 fault)
    list(GET parts 2 victim)
    list(GET parts 3 outcome)
    if(fault STREQUAL "flood" AND "security" IN_LIST BOLTER_SKIP_DIRS)  # bolter-intruder
      continue()
    endif()
    bolter_add_dds_test(faults.${prefix}_${outcome}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/service_faults.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${fault} ${victim}
      LABELS faults timing
      TIMEOUT 120)
    # Eleven processes at 1 kHz with bounds on holds and final errors: alone (as the soak
    # smoke), and not in the Debug+ASan stage ("timing"), which cannot keep references on time.
    set_tests_properties(faults.${prefix}_${outcome} PROPERTIES RUN_SERIAL TRUE)
  endforeach()
endif()
# The recorder's file system fills up during a run (an 8 MiB tmpfs in the test's own mount
# namespace); "timing": the joints' final errors assume the loop at 1 kHz.
if(TARGET bolter-recorder AND TARGET bolter-bag AND NOT "launcher" IN_LIST BOLTER_SKIP_DIRS)
  bolter_add_dds_test(faults.recorder_disk_full_keeps_what_it_committed
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/recorder_disk_full.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
    LABELS faults timing
    TIMEOUT 120)
  set_tests_properties(faults.recorder_disk_full_keeps_what_it_committed PROPERTIES RUN_SERIAL TRUE)
endif()
# The soak benchmark's script end to end (tools/launcher/bench/soak.sh).
if(TARGET bolter-recorder AND TARGET bolter-bag AND NOT "launcher" IN_LIST BOLTER_SKIP_DIRS)
  bolter_add_dds_test(soak_bench_smoke
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/soak_smoke.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
    LABELS bench-smoke
    TIMEOUT 180)
  # Ten processes at 1 kHz plus a recorder: alone, so that it does not starve the real-time
  # assertions of the tests beside it (as the multihost tests).
  set_tests_properties(soak_bench_smoke PROPERTIES RUN_SERIAL TRUE)
endif()

# The real-time fault tests that are not alone (RUN_SERIAL) run one at a time with each other
# and with the recorder's 60 s real-time run (RESOURCE_LOCK realtime_loop): two 1 kHz systems
# side by side on two cores starve each other's references (a restart test once counted 28
# timed-out ticks of healthy joints beside the bumpless-restart test). Beside unit tests they
# keep time.
foreach(t faults.controller_stalled_and_killed faults.plant_applies_each_joints_own_command_timeout
          faults.killed_controller_restarted_bumplessly
          faults.restart_with_malformed_params_holds_the_joint)
  if(TEST ${t})
    set_tests_properties(${t} PROPERTIES RESOURCE_LOCK realtime_loop)
  endif()
endforeach()
