<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS on loopback only (tools/bolter-isolated exports this as CYCLONEDDS_URI).
     lo is not multicast-capable here, so discovery is unicast to the well-known participant
     ports on 127.0.0.1. MaxAutoParticipantIndex bounds how many participants per domain are
     found on this host (default 9, i.e. 10 participants; bolter runs more than that). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>64</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
