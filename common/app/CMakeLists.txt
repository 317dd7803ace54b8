# bolter::app - what a shipped binary needs from its surroundings: where the project's files are
# (relative to the running executable, installed or in a build tree) and systemd's
# notifications (READY, watchdog), and the UTC stamps that name its runs. No DDS.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

add_library(bolter_app STATIC src/paths.cpp src/notify.cpp src/run_names.cpp)
add_library(bolter::app ALIAS bolter_app)
target_include_directories(bolter_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bolter_app PRIVATE PkgConfig::LIBSYSTEMD fmt::fmt)
bolter_warnings(bolter_app)

bolter_add_unit_test(bolter_app_test SOURCES test/paths_test.cpp test/notify_test.cpp
  test/run_names_test.cpp
  LIBS bolter::app bolter::test_files)
