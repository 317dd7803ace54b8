# bolter::foxglove - the Foxglove WebSocket protocol's messages and one client's session (what
# it subscribed to, what it may publish, its rate), for a bridge to speak. No socket, no DDS.

add_library(bolter_foxglove src/protocol.cpp src/session.cpp)
add_library(bolter::foxglove ALIAS bolter_foxglove)
target_include_directories(bolter_foxglove PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bolter_foxglove PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
bolter_warnings(bolter_foxglove)

bolter_add_unit_test(foxglove_test
  SOURCES test/protocol_test.cpp test/session_test.cpp
  LIBS bolter::foxglove nlohmann_json::nlohmann_json)
