<?xml version="1.0" encoding="UTF-8"?>
<!-- KVP's default DDS configuration: loopback only, no multicast, unicast discovery to 127.0.0.1.
     ParticipantIndex auto is required: without it two processes on one host do not discover
     each other over unicast. Every test and the demo runs on this file with its own domain id. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>100</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
