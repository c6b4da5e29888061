<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS configuration for the transport stages on one machine: traffic on the loopback
     interface only (sent from 127.0.0.1, to peers at 127.0.0.1), unicast discovery among the
     participants of this host (no multicast), and a short participant lease so that a killed
     process is noticed within 2 s (a subscriber counts it in publishers_lost_count). Cyclone
     0.10 still binds its receiving sockets to 0.0.0.0 (measured with ss; eclipse-cyclonedds
     issue 1923): nothing is sent to or discovered on another interface, but those ports listen
     on all of them. The tests and `visionpipe launch` of pipelines/transport/*.yaml point
     CYCLONEDDS_URI at this file. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
      <LeaseDuration>2s</LeaseDuration>
    </Discovery>
  </Domain>
</CycloneDDS>
