<?xml version="1.0" encoding="UTF-8"?>
<!-- Fast DDS on loopback only (tools/bolter-isolated exports this as
     FASTRTPS_DEFAULT_PROFILES_FILE). UDPv4 on 127.0.0.1 only: the builtin transports (which
     add shared memory, leaving files in /dev/shm) are off, and discovery uses unicast initial
     peers on 127.0.0.1 (participant ids 0..63). The transport also turns data-sharing off on every endpoint. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>bolter_udp_lo</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- Initial peers are probed on this many participant ids (default 4): as many as
             Cyclone's MaxAutoParticipantIndex, so every participant on the host is found. -->
        <maxInitialPeersRange>64</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="bolter_loopback" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>bolter_udp_lo</transport_id>
        </userTransports>
        <builtin>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
