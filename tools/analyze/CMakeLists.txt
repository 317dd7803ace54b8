# bolter-analyze: the offline analysis CLI (step, stability, tune, shaper, paper).
# The parsers, computations, plotting and report live in a static library so tests can link them.
add_library(bolter_analyze_core STATIC
  src/specs.cpp
  src/plant_presets.cpp
  src/discrete_options.cpp
  src/evaluate.cpp
  src/commands.cpp
  src/report.cpp
  src/gnuplot.cpp
  src/csv.cpp)
target_include_directories(bolter_analyze_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(bolter_analyze_core PUBLIC
  bolter::plant bolter::controller bolter::analysis bolter::shaping bolter::metrics
  bolter::simulation nlohmann_json::nlohmann_json fmt::fmt)
bolter_warnings(bolter_analyze_core)

add_executable(bolter-analyze src/main.cpp)
target_link_libraries(bolter-analyze PRIVATE bolter_analyze_core CLI11::CLI11)
bolter_warnings(bolter-analyze)

bolter_add_unit_test(bolter_analyze_specs_test
  SOURCES test/specs_test.cpp
  LIBS bolter_analyze_core)
