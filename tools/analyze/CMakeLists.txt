# bolter-analyze: the offline analysis CLI (step, stability, tune, shaper, paper).
# The parsers, computations, plotting and report live in a static library so tests can link them.
add_library(bolter_analyze_core STATIC
  src/specs.cpp
  src/plant_presets.cpp
  src/discrete_options.cpp
  src/deployed.cpp
  src/evaluate.cpp
  src/tracking.cpp
  src/commands.cpp
  src/report.cpp
  src/report_parts.cpp
  src/report_model.cpp
  src/report_paper_loops.cpp
  src/report_tuning.cpp
  src/report_robustness.cpp
  src/report_sampled.cpp
  src/report_load.cpp
  src/load_tables.cpp
  src/gnuplot.cpp
  src/csv.cpp
  src/identify_cmd.cpp)
target_include_directories(bolter_analyze_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(bolter_analyze_core PUBLIC
  bolter::plant bolter::controller bolter::analysis bolter::shaping bolter::metrics
  bolter::simulation bolter::identification bolter::config bolter_recording bolter_service_setup
  nlohmann_json::nlohmann_json fmt::fmt)
bolter_warnings(bolter_analyze_core)

add_executable(bolter-analyze src/main.cpp)
target_link_libraries(bolter-analyze PRIVATE bolter_analyze_core CLI11::CLI11)
bolter_warnings(bolter-analyze)

bolter_add_unit_test(bolter_analyze_specs_test
  SOURCES test/specs_test.cpp
  LIBS bolter_analyze_core)

# Integration tests: the real binary in --json mode, one ctest test per case (test/cli_test.py).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(_analyze_cli_cases
  step_continuous step_sampled_matches_continuous step_unstable_has_null_metrics
  step_sampled_divergence_is_unstable step_feedforward_tracking
  step_writes_csv_and_plot stability_unstable_gain stability_stable tune_fopd_roundtrip
  tune_pd_roundtrip tune_infeasible shaper_types paper_report bench_load
  joint_as_deployed_stability joint_as_deployed_step_and_shaper joint_selection_errors
  bad_input_bad_number bad_input_unknown_key bad_input_mu_out_of_range bad_input_missing_kp
  bad_input_unknown_plant_file bad_input_nan_wcg bad_input_nan_gain bad_input_nan_ts
  bad_input_negative_ts bad_input_bad_shaper bad_input_bad_zeta bad_input_unknown_shaper
  bad_input_unknown_option bad_input_pm_out_of_range bad_input_auto_on_unstable
  bad_input_bench_load_pm)
foreach(_case ${_analyze_cli_cases})
  add_test(NAME bolter_analyze_cli.${_case}
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test/cli_test.py
            $<TARGET_FILE:bolter-analyze> ${_case})
  set_tests_properties(bolter_analyze_cli.${_case} PROPERTIES LABELS "unit;cli" TIMEOUT 300)
endforeach()
# The report computes a few dozen exact responses; give it room under the sanitizers.
set_tests_properties(bolter_analyze_cli.paper_report PROPERTIES TIMEOUT 1200)
target_link_libraries(bolter-analyze PRIVATE bolter::log)

bolter_add_unit_test(bolter_analyze_identify_test
  SOURCES test/identify_cmd_test.cpp
  LIBS bolter_analyze_core)
target_compile_definitions(bolter_analyze_identify_test PRIVATE
  BOLTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}" BOLTER_ANALYZE_BINARY="$<TARGET_FILE:bolter-analyze>")
add_dependencies(bolter_analyze_identify_test bolter-analyze)

# The same on a fresh lockstep run of bolter-launch (real processes over DDS, isolated).
add_executable(bolter_analyze_identify_launch_test test/identify_launch_test.cpp)
target_link_libraries(bolter_analyze_identify_launch_test PRIVATE bolter_analyze_core
  GTest::gtest GTest::gtest_main)
target_compile_definitions(bolter_analyze_identify_launch_test PRIVATE
  BOLTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}" BOLTER_LAUNCH_BINARY="$<TARGET_FILE:bolter-launch>")
bolter_warnings(bolter_analyze_identify_launch_test)
add_dependencies(bolter_analyze_identify_launch_test bolter-launch bolter-plant-emulator
  bolter-joint-controller bolter-shaper bolter-planner bolter-recorder)
bolter_add_dds_test(bolter_analyze.identify_launched_run
  COMMAND $<TARGET_FILE:bolter_analyze_identify_launch_test> LABELS system TIMEOUT 180)
