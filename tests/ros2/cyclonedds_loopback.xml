<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS for the tests: loopback only, no multicast (unicast discovery to 127.0.0.1),
     so no test sample leaves the machine and the tests run where multicast is off. Each test
     program runs in its own domain (ROS_DOMAIN_ID) and each test on its own topics, so
     parallel tests cannot see each other. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
      <FragmentSize>62000B</FragmentSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>30</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <!-- Large samples (two 640x480 images per frame pair: 1.8 MB of fragments at once) are
         lost or wait for repairs when the socket buffer overflows: ask for up to 8 MB, accept
         what net.core.rmem_max allows. -->
    <Internal>
      <SocketReceiveBufferSize max="8MB"/>
    </Internal>
  </Domain>
</CycloneDDS>
