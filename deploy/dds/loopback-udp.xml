<?xml version="1.0" encoding="UTF-8"?>
<!--
  UDPv4 on 127.0.0.1 only, without shared memory: nothing leaves the host and nothing depends
  on a shared /dev/shm. BIONIC_DDS_LOCALHOST=1 does the same plus shared memory; this profile is
  for host-network containers whose IPC namespace is not the host's, and for trying the
  Discovery Server setup on one machine (ROS_DISCOVERY_SERVER=127.0.0.1:PORT). Use it with
  BIONIC_DDS_LOCALHOST=0, which would replace these transports.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>bionic_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- Unicast discovery probes this many participant ports on 127.0.0.1; the default of
             4 stops the fifth process from being found. -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <!-- A map of a big grid is megabytes of fragments in one burst: at the system default
             the receiving socket drops most of them. The kernel caps these at
             net.core.rmem_max and wmem_max (docs/deploy.md). -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="bionic_loopback_udp" is_default_profile="true">
      <rtps>
        <builtin>
          <!-- Loopback carries no multicast: discovery goes to 127.0.0.1 by unicast. -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <userTransports>
          <transport_id>bionic_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
