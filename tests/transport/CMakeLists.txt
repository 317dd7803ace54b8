# Transport integration tests: every case runs its peers as separate processes in a private
# network namespace (bolter_add_dds_test), so cases run in parallel without seeing each other.
add_executable(bolter-transport-peer transport_peer.cpp backpressure_peer.cpp)
target_link_libraries(bolter-transport-peer PRIVATE bolter::transport bolter::msgs_testing fmt::fmt)
bolter_warnings(bolter-transport-peer)

set(driver ${CMAKE_CURRENT_SOURCE_DIR}/transport-test.sh)
set(peer $<TARGET_FILE:bolter-transport-peer>)
set(vendors fast cyclone)
foreach(pub ${vendors})
  foreach(sub ${vendors})
    bolter_add_dds_test(transport_roundtrip_${pub}_to_${sub}
      COMMAND ${driver} ${peer} roundtrip ${pub} ${sub} LABELS transport TIMEOUT 60)
    bolter_add_dds_test(transport_late_joiner_${pub}_to_${sub}
      COMMAND ${driver} ${peer} late-joiner ${pub} ${sub} LABELS transport TIMEOUT 60)
    bolter_add_dds_test(transport_incompatible_qos_${pub}_writer_${sub}_reader
      COMMAND ${driver} ${peer} incompatible ${pub} ${sub} LABELS transport TIMEOUT 60)
  endforeach()
endforeach()
# Raw (serialized bytes) writers across vendors: the recorder/replay path.
bolter_add_dds_test(transport_roundtrip_raw_fast_to_cyclone
  COMMAND ${driver} ${peer} roundtrip fast cyclone raw LABELS transport TIMEOUT 60)
bolter_add_dds_test(transport_roundtrip_raw_cyclone_to_fast
  COMMAND ${driver} ${peer} roundtrip cyclone fast raw LABELS transport TIMEOUT 60)
# A keep-all writer blocked by a stopped reader: WriteTimeout, then the same sample again.
bolter_add_dds_test(transport_backpressure_fast_writer_cyclone_reader
  COMMAND ${driver} ${peer} backpressure fast cyclone LABELS transport TIMEOUT 60)
bolter_add_dds_test(transport_backpressure_cyclone_writer_fast_reader
  COMMAND ${driver} ${peer} backpressure cyclone fast LABELS transport TIMEOUT 60)
bolter_add_dds_test(transport_isolation_two_groups_same_domain
  COMMAND ${driver} ${peer} isolation LABELS transport TIMEOUT 60)

# Bad input: clear error naming the problem, non-zero exit.
set(demo $<TARGET_FILE:bolter-transport-demo>)
set(bad_xml ${CMAKE_CURRENT_SOURCE_DIR}/data/not-a-config.xml)
bolter_add_dds_test(transport_bad_input_unknown_vendor
  COMMAND ${driver} ${peer} expect-fail "unknown DDS vendor 'opendds'"
          ${demo} --role sub --dds-vendor opendds LABELS transport TIMEOUT 30)
bolter_add_dds_test(transport_bad_input_unknown_vendor_in_environment
  COMMAND ${driver} ${peer} expect-fail "unknown DDS vendor 'rti'"
          env BOLTER_DDS_VENDOR=rti ${demo} --role sub LABELS transport TIMEOUT 30)
bolter_add_dds_test(transport_bad_input_missing_config_file
  COMMAND ${driver} ${peer} expect-fail "/nonexistent/dds.xml"
          ${demo} --role sub --dds-config /nonexistent/dds.xml LABELS transport TIMEOUT 30)
foreach(v ${vendors})
  bolter_add_dds_test(transport_bad_input_invalid_config_file_${v}
    COMMAND ${driver} ${peer} expect-fail "rejected configuration file '.*not-a-config.xml'"
            ${demo} --role sub --dds-vendor ${v} --dds-config ${bad_xml} LABELS transport TIMEOUT 30)
  bolter_add_dds_test(transport_bad_input_unknown_topic_${v}
    COMMAND ${driver} ${peer} expect-fail "unknown topic 'bolter/nope'"
            ${peer} --dds-vendor ${v} probe --topic bolter/nope LABELS transport TIMEOUT 30)
  bolter_add_dds_test(transport_bad_input_unknown_profile_${v}
    COMMAND ${driver} ${peer} expect-fail "unknown QoS profile 'turbo'"
            ${peer} --dds-vendor ${v} probe --topic bolter/joint_state --profile turbo
            LABELS transport TIMEOUT 30)
  bolter_add_dds_test(transport_bad_input_wrong_type_${v}
    COMMAND ${driver} ${peer} expect-fail "'bolter/goal' carries bolter::msg::OperatorGoal, not bolter::msg::JointState"
            ${peer} --dds-vendor ${v} probe --topic bolter/goal LABELS transport TIMEOUT 30)
endforeach()
bolter_add_dds_test(transport_bad_input_invalid_env_config_fast
  COMMAND ${driver} ${peer} expect-fail "rejected FASTRTPS_DEFAULT_PROFILES_FILE='.*not-a-config.xml'"
          env FASTRTPS_DEFAULT_PROFILES_FILE=${bad_xml} ${demo} --role sub --dds-vendor fast
          LABELS transport TIMEOUT 30)
bolter_add_dds_test(transport_bad_input_invalid_env_config_cyclone
  COMMAND ${driver} ${peer} expect-fail "cannot create a participant.*CYCLONEDDS_URI=file://.*not-a-config.xml"
          env CYCLONEDDS_URI=file://${bad_xml} ${demo} --role sub --dds-vendor cyclone
          LABELS transport TIMEOUT 30)
