# bolter-console: the operator console (goals from the command line, a command file or stdin;
# live joint states, tracking errors and controller health).
add_library(bolter_console_commands STATIC src/commands.cpp)
target_include_directories(bolter_console_commands PUBLIC include)
target_link_libraries(bolter_console_commands PUBLIC bolter::goals PRIVATE bolter::controller fmt::fmt)
bolter_warnings(bolter_console_commands)

bolter_add_unit_test(bolter_console_commands_test SOURCES test/commands_test.cpp
  LIBS bolter_console_commands)

add_executable(bolter-console src/main.cpp src/session.cpp src/status_display.cpp
  src/authority.cpp src/plan.cpp)
target_link_libraries(bolter-console PRIVATE bolter_console_commands bolter::transport
  bolter::config bolter::bolting CLI11::CLI11 fmt::fmt Threads::Threads)
bolter_warnings(bolter-console)
target_link_libraries(bolter-console PRIVATE bolter::app)

# Integration tests: a real bolter-planner (self-clocked) and the console, two processes in one
# private network namespace, driven as a user would (command files, exit codes, output).
if(TARGET bolter-planner)
  foreach(case accepted_move rejected_out_of_limits unknown_pose malformed_command one_shot_cli
               jog_then_stop emergency_stop piped_stdin wait_services no_planner)
    bolter_add_dds_test(console_${case}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/console_integration.sh ${case}
              $<TARGET_FILE:bolter-planner> $<TARGET_FILE:bolter-console>
              ${BOLTER_SOURCE_DIR}/deploy/params/joints.yaml
      LABELS console integration TIMEOUT 90)
  endforeach()
  # set / tune / shaper against the whole system in real time (bolter-launch, no recorder).
  bolter_add_dds_test(console_parameter_changes
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/console_parameter_change.sh
            $<TARGET_FILE:bolter-launch> $<TARGET_FILE:bolter-console>
            ${BOLTER_SOURCE_DIR}/deploy/deployments/local-realtime.yaml
    LABELS console integration TIMEOUT 180)
  # Mixed vendors: planner on Fast DDS, console on Cyclone DDS.
  bolter_add_dds_test(console_accepted_move_mixed_vendors
    COMMAND env PLANNER_VENDOR=fast CONSOLE_VENDOR=cyclone
            ${CMAKE_CURRENT_SOURCE_DIR}/test/console_integration.sh accepted_move
            $<TARGET_FILE:bolter-planner> $<TARGET_FILE:bolter-console>
            ${BOLTER_SOURCE_DIR}/deploy/params/joints.yaml
    LABELS console integration TIMEOUT 90)
endif()
target_link_libraries(bolter-console PRIVATE bolter::log)
