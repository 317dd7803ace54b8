# bolter-bridge against npm's Foxglove WebSocket client (tests/js, installed by
# tools/setup-deps.sh): the shipped local-bridge.yaml in real time, live samples against the
# recorder's bag and a goal published through the bridge; bad input and the token.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
bolter_add_dds_test(bridge.live_samples_equal_the_recording_and_goal_accepted
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bridge_live_test.py
          ${PROJECT_BINARY_DIR}/bin/bolter-launch ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work-live
  LABELS bridge system TIMEOUT 300)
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
