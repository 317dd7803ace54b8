# bolter-bridge against npm's Foxglove WebSocket client (tests/js, installed by
# tools/setup-deps.sh): the shipped local-bridge.yaml in real time, live samples against the
# recorder's bag and a goal published through the bridge; bad input and the token.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
bolter_add_dds_test(bridge.live_samples_equal_the_recording_and_goal_accepted
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bridge_live_test.py
          ${PROJECT_BINARY_DIR}/bin/bolter-launch ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work-live
  LABELS bridge system TIMEOUT 300)
# Both booms' topics through one bridge (--arms right,left; deploy/deployments/two-booms-bridge.yaml):
# the left boom's live joint states against the bag and its goal accepted, and (with the HMI
# built) the left boom's HMI page in Chromium (screenshot in Testing/hmi-two-booms). Alone, like
# system.two_booms (19 processes); "heavy": the sanitizer stage leaves it out.
set(_hmi_shots)
if(TARGET bolter-hmi)
  set(_hmi_shots ${PROJECT_BINARY_DIR}/Testing/hmi-two-booms)
endif()
bolter_add_dds_test(bridge.two_booms_left_boom_live_and_goal_accepted
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bridge_live_test.py
          ${PROJECT_BINARY_DIR}/bin/bolter-launch ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work-two-booms deploy/deployments/two-booms-bridge.yaml left
          ${_hmi_shots}
  LABELS bridge system heavy TIMEOUT 300)
set_tests_properties(bridge.two_booms_left_boom_live_and_goal_accepted PROPERTIES RUN_SERIAL TRUE)
foreach(case bad_input token http)
  bolter_add_dds_test(bridge.${case}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bridge_bad_input_test.py ${case}
            ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-${case}
    LABELS bridge TIMEOUT 180)
endforeach()
# The web HMI in Debian's Chromium (puppeteer-core), when the build has the HMI (node found at
# configure time); its screenshots are kept in Testing/hmi of the build tree.
if(TARGET bolter-hmi)
  bolter_add_dds_test(bridge.hmi_shows_the_plant_moves_the_arm_and_refuses_without_authority
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hmi_browser_test.py
            ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work-hmi
            ${PROJECT_BINARY_DIR}/Testing/hmi
    LABELS bridge system hmi TIMEOUT 900)
endif()

# A reader on a topic only while a client subscribes: seen as the matched count of a writer in
# another process (bolter-bridge-probe), of the other vendor both ways round and of the same.
add_executable(bolter-bridge-probe bridge_probe.cpp)
target_link_libraries(bolter-bridge-probe PRIVATE bolter::transport fmt::fmt)
bolter_warnings(bolter-bridge-probe)
foreach(pair "cyclone;fast" "fast;cyclone" "cyclone;cyclone")
  list(GET pair 0 bridge_vendor)
  list(GET pair 1 probe_vendor)
  bolter_add_dds_test(
    bridge.readers_only_while_subscribed_${bridge_vendor}_bridge_${probe_vendor}_writer
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bridge_readers_test.py
            ${bridge_vendor} ${probe_vendor} $<TARGET_FILE:bolter-bridge-probe>
            ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
    LABELS bridge TIMEOUT 120)
endforeach()
