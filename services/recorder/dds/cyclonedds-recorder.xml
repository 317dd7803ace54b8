<?xml version="1.0" encoding="UTF-8"?>
<!-- The recorder's Cyclone DDS configuration: deploy/dds/cyclonedds-loopback.xml (its receive
     buffers included) plus a 4 MiB socket receive buffer (net.core.rmem_max here). The default
     (rmem_default, 208 KiB) holds about 10 ms of the full system's best-effort traffic; a
     recorder starved of CPU for longer on a loaded machine lost ~0.05 % of the control streams
     over 60 s (README.md). -->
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
    <!-- 256 KiB receive buffers, as in deploy/dds/cyclonedds-loopback.xml (why: there). -->
    <Sizing>
      <ReceiveBufferSize>256KiB</ReceiveBufferSize>
    </Sizing>
    <Internal>
      <SocketReceiveBufferSize min="4MiB"/>
    </Internal>
  </Domain>
</CycloneDDS>
