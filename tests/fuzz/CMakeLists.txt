# Fuzz targets: the deserialization of every topic type, every configuration and parameter
# parser, whole recordings through the bag tools, the files a recording stores for a replay,
# the plant's CSV, a Foxglove WebSocket client's frames and MCAP files. Each target is one
# LLVMFuzzerTestOneInput in fuzz_<name>.cpp with its kept corpus in corpus/<name>/.
#   normal builds (any compiler): fuzz_<name>_replay runs the kept corpus as a ctest
#     (fuzz_<name>_corpus, label fuzz-corpus), so every build and the sanitizer stage check it;
#   -DBOLTER_FUZZ=ON with clang: fuzz_<name> is a libFuzzer binary, and fuzz_<name>_run (label
#     fuzz) fuzzes it for BOLTER_FUZZ_SECONDS, new inputs going to the build tree.
set(_fuzz_targets msgs_cdr params plant_yaml deployment scenario console_commands goals bag
  replay_files plant_csv foxglove mcap_reader)
set(_libs_msgs_cdr bolter::transport bolter_recording)
set(_libs_params bolter::config yaml-cpp)
set(_libs_plant_yaml bolter::plant yaml-cpp)
set(_libs_deployment bolter_launcher yaml-cpp)
set(_libs_scenario bolter_launcher)
set(_libs_console_commands bolter_console_commands)
set(_libs_goals bolter::goals)
set(_libs_bag bolter_bag_tools bolter::config yaml-cpp SQLite::SQLite3)
set(_libs_replay_files bolter_bag_tools bolter_launcher yaml-cpp)
set(_libs_plant_csv bolter_launcher)
set(_libs_foxglove bolter::foxglove nlohmann_json::nlohmann_json)
set(_libs_mcap_reader bolter::mcap)
find_package(SQLite3 REQUIRED)
set(BOLTER_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz_<name>_run ctest fuzzes")

foreach(name ${_fuzz_targets})
  set(ok TRUE)
  foreach(lib ${_libs_${name}})
    if(NOT TARGET ${lib} AND NOT lib MATCHES "^(yaml-cpp|SQLite::SQLite3|nlohmann_json::nlohmann_json)$")
      set(ok FALSE)  # a component left out with BOLTER_SKIP_DIRS
    endif()
  endforeach()
  if(NOT ok)
    continue()
  endif()
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(BOLTER_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${name} PRIVATE ${_libs_${name}})
    set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
    file(MAKE_DIRECTORY ${work})
    add_test(NAME fuzz_${name}_run
      COMMAND fuzz_${name} -max_total_time=${BOLTER_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
              -print_final_stats=1 ${work} ${corpus}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    math(EXPR limit "${BOLTER_FUZZ_SECONDS} + 120")
    set_tests_properties(fuzz_${name}_run PROPERTIES LABELS fuzz TIMEOUT ${limit})
  else()
    add_executable(fuzz_${name}_replay fuzz_${name}.cpp fuzz_replay_main.cpp)
    target_link_libraries(fuzz_${name}_replay PRIVATE ${_libs_${name}})
    bolter_warnings(fuzz_${name}_replay)
    add_test(NAME fuzz_${name}_corpus COMMAND fuzz_${name}_replay ${corpus})
    set_tests_properties(fuzz_${name}_corpus PROPERTIES LABELS fuzz-corpus TIMEOUT 120)
  endif()
endforeach()

if(NOT BOLTER_FUZZ AND TARGET bolter::transport)
  add_executable(fuzz_make_cdr_seeds make_cdr_seeds.cpp)
  target_link_libraries(fuzz_make_cdr_seeds PRIVATE bolter::transport bolter::msgs_testing)
  bolter_warnings(fuzz_make_cdr_seeds)
endif()
