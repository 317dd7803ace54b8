# bolter-recorder: records DDS topics into one crash-safe SQLite file (the "bag").
# bolter_recording: the bag format, the sample codec (reflection-driven) and the batching sink,
# no DDS; shared with tools/bag.
find_package(SQLite3 REQUIRED)

# The IDL text and the software version go into every recording.
execute_process(COMMAND git -C ${BOLTER_SOURCE_DIR} describe --always --dirty --tags
  OUTPUT_VARIABLE BOLTER_RECORDER_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
  ERROR_QUIET RESULT_VARIABLE _git_rc)
if(NOT _git_rc EQUAL 0)
  set(BOLTER_RECORDER_GIT_DESCRIBE "unknown")
endif()
file(READ ${BOLTER_IDL_FILE} BOLTER_RECORDER_IDL_TEXT)
configure_file(src/idl_source.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/idl_source.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${BOLTER_IDL_FILE})

add_library(bolter_recording STATIC src/bag.cpp src/sample_codec.cpp src/idl_text.cpp
  src/recording_sink.cpp ${CMAKE_CURRENT_BINARY_DIR}/idl_source.cpp)
target_include_directories(bolter_recording PUBLIC include)
target_link_libraries(bolter_recording PUBLIC bolter::msgs SQLite::SQLite3 Threads::Threads
  PRIVATE fmt::fmt)
bolter_warnings(bolter_recording)

add_executable(bolter-recorder src/main.cpp)
target_link_libraries(bolter-recorder PRIVATE bolter_recording bolter_service_runtime
  bolter_service_setup bolter::transport CLI11::CLI11 fmt::fmt)
bolter_warnings(bolter-recorder)
