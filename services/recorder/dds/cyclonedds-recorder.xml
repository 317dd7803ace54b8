<?xml version="1.0" encoding="UTF-8"?>
<!-- The recorder's Cyclone DDS configuration: deploy/dds/cyclonedds-loopback.xml plus a 4 MiB
     socket receive buffer (net.core.rmem_max here). The default (rmem_default, 208 KiB) holds
     about 10 ms of the full system's best-effort traffic; a recorder starved of CPU for longer
     on a loaded machine lost ~0.05 % of the control streams over 60 s (README.md). -->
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
    <Internal>
      <SocketReceiveBufferSize min="4MiB"/>
    </Internal>
  </Domain>
</CycloneDDS>
