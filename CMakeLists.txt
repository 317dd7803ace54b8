cmake_minimum_required(VERSION 3.22)
project(bolter VERSION 0.1.0 DESCRIPTION "Roof-bolter manipulator control over DDS" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Off for a plain build (a newer or older compiler's new warning, or a false positive such as
# GCC 12's -Wrestrict on std::string concatenation at -O3, must not break a user's build);
# tools/run-tests.sh and CI turn it on.
option(BOLTER_WERROR "Treat warnings as errors in project code" OFF)
option(BOLTER_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BOLTER_BUILD_BENCHMARKS "Build the benchmarks" ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(BolterWarnings)
include(BolterComponents)

option(BOLTER_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; everything instrumented)" OFF)
if(BOLTER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BOLTER_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(BOLTER_ASAN=1)
endif()

if(BOLTER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # One spelling for "built with ASan" under both compilers (GCC defines __SANITIZE_ADDRESS__,
  # clang only answers __has_feature(address_sanitizer)).
  add_compile_definitions(BOLTER_ASAN=1)
endif()

find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(CycloneDDS REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# Where tests and tools find the project's files at run time.
set(BOLTER_SOURCE_DIR ${PROJECT_SOURCE_DIR})
set(BOLTER_ISOLATED ${PROJECT_SOURCE_DIR}/tools/bolter-isolated)
# The software's revision, taken at configure time: --version (common/log) and every recording's
# software_version (services/recorder) say the same.
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} describe --always --dirty --tags
  OUTPUT_VARIABLE BOLTER_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
  ERROR_QUIET RESULT_VARIABLE _git_rc)
if(NOT _git_rc EQUAL 0)
  set(BOLTER_GIT_REVISION "unknown")
endif()
# Shipped binaries find the source tree through this file (common/app), never a compiled-in path.
file(WRITE ${PROJECT_BINARY_DIR}/bolter-source-dir "${PROJECT_SOURCE_DIR}\n")

enable_testing()
include(GoogleTest)
include(BolterTesting)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(services)
add_subdirectory(tools)
add_subdirectory(tests)

include(BolterInstall)

# build/bin: a link to every program that is installed (BOLTER_INSTALL_PROGRAMS), so that a
# build tree is used like an installation (`export PATH=$PWD/build/bin:$PATH`). The programs
# find their data through their real location, not the link.
set(_bolter_links)
foreach(program ${_bolter_install_targets})
  list(APPEND _bolter_links COMMAND ${CMAKE_COMMAND} -E create_symlink
       $<TARGET_FILE:${program}> ${PROJECT_BINARY_DIR}/bin/${program})
endforeach()
add_custom_target(bolter-bin-links ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/bin ${_bolter_links}
  DEPENDS ${_bolter_install_targets} VERBATIM)
