<?xml version="1.0" encoding="UTF-8"?>
<!-- KVP's default DDS configuration: loopback only, no multicast, unicast discovery to 127.0.0.1.
     ParticipantIndex auto is required: without it two processes on one host do not discover
     each other over unicast. Every test and the demo runs on this file with its own domain id.
     MaxAutoParticipantIndex 119: Cyclone takes one participant index per process (not per
     participant), so this is 120 processes per domain on this host; 119 is the highest index
     whose ports (7400 + 250 * domain + 10/11 + 2 * index) stay below the next domain's, so
     tests on neighbouring domain ids never share a port. Its cost: each participant sends its
     SPDP to all 120 ports (+19 % SPDP packets against 100); discovery time and memory of 50
     robots showed no difference (tests/bench/README.md, "fleet"). -->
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
      <MaxAutoParticipantIndex>119</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
