# bolter::mcap - an MCAP file writer (chunked, zstd-compressed, indexed) for recordings that
# Foxglove and other MCAP readers open. No DDS.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)

add_library(bolter_mcap src/writer.cpp src/reader.cpp)
add_library(bolter::mcap ALIAS bolter_mcap)
target_include_directories(bolter_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bolter_mcap PRIVATE PkgConfig::ZSTD ZLIB::ZLIB fmt::fmt)
bolter_warnings(bolter_mcap)

bolter_add_unit_test(mcap_test
  SOURCES test/writer_test.cpp test/reader_test.cpp
  LIBS bolter::mcap bolter::test_files PkgConfig::ZSTD ZLIB::ZLIB)
