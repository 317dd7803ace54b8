# bolter-launch: starts a deployment in one private network namespace, waits for READY, runs a
# scenario, supervises, shuts down cleanly, prints per-joint metrics and plots.
add_library(bolter_launcher STATIC src/deployment.cpp src/scenario.cpp src/supervisor.cpp
                                   src/metrics.cpp src/host_config.cpp src/netns.cpp
                                   src/systemd_unit.cpp)
target_include_directories(bolter_launcher PUBLIC include)
target_link_libraries(bolter_launcher PUBLIC bolter::metrics bolter::goals bolter::service_profile
  fmt::fmt yaml-cpp)
bolter_warnings(bolter_launcher)

bolter_add_unit_test(launcher_test
  SOURCES test/deployment_test.cpp test/scenario_test.cpp test/supervisor_test.cpp
          test/metrics_test.cpp test/host_config_test.cpp test/systemd_unit_test.cpp
  LIBS bolter_launcher)

add_executable(bolter-launch src/main.cpp src/options.cpp src/isolation.cpp src/launch.cpp
                             src/supervision.cpp src/scenario_run.cpp src/run_report.cpp)
target_link_libraries(bolter-launch PRIVATE bolter_launcher bolter::transport bolter::config
                                            bolter::app bolter::bolting bolter::planner CLI11::CLI11
                                            fmt::fmt)
bolter_warnings(bolter-launch)

# bolter-deploy-gen: per-host DDS configurations and systemd units from a deployment file.
add_executable(bolter-deploy-gen src/deploy_gen.cpp)
target_link_libraries(bolter-deploy-gen PRIVATE bolter_launcher CLI11::CLI11 fmt::fmt)
bolter_warnings(bolter-deploy-gen)
# What bolter-deploy-gen writes: the shipped deploy/hosts/onboard is current, systemd accepts
# the units, every process has its unit and DDS files (no DDS traffic: not a dds test).
add_test(NAME launcher.deploy_gen_output
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/deploy_gen_test.sh ${PROJECT_BINARY_DIR}
          ${BOLTER_SOURCE_DIR})
set_tests_properties(launcher.deploy_gen_output PROPERTIES LABELS unit TIMEOUT 120)
target_link_libraries(bolter-launch PRIVATE bolter::log)
target_link_libraries(bolter-deploy-gen PRIVATE bolter::log)
