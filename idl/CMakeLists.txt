# The message set. Code is generated from it at build time, into the build tree only, by
# common/msgs (fastddsgen C++ classes, idlc C descriptors, and the reflection header).
set(BOLTER_IDL_FILE ${CMAKE_CURRENT_SOURCE_DIR}/bolter.idl CACHE INTERNAL "The bolter message IDL")
find_program(BOLTER_FASTDDSGEN fastddsgen REQUIRED)
find_program(BOLTER_IDLC idlc REQUIRED)
