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
    <!-- Receive buffers of 256 KiB (default 1 MiB). A receiving thread keeps about two of them
         in use (measured: a ~2 MiB malloc arena per receiving thread once the default's have
         been touched), so RSS grows by up to ~2 x ReceiveBufferSize per such thread before it
         levels off: with the default +1.6 MiB over 20 min in every Cyclone controller and the
         plant, flat after; with 256 KiB +0.3 MiB within 3 min (tools/launcher/README.md, soak).
         The chunk (ReceiveBufferChunkSize) stays 128 KiB, more than the largest UDP datagram
         a peer sends (Fast DDS: 65500 B). -->
    <Sizing>
      <ReceiveBufferSize>256KiB</ReceiveBufferSize>
    </Sizing>
  </Domain>
</CycloneDDS>
