<?xml version="1.0" encoding="UTF-8"?>
<!--
  UDPv4 only, on every interface: for containers that cannot share /dev/shm (a bridge network,
  Docker Desktop, a Kubernetes pod, or a compose file without `ipc: host`). Fast DDS otherwise
  offers shared memory to every peer it believes is on the same host, and peers that see
  different /dev/shm never match. Use it with BIONIC_DDS_LOCALHOST=0, which would replace these
  transports, and with ROS_DISCOVERY_SERVER where multicast does not reach (docs/deploy.md).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>bionic_udp</transport_id>
        <type>UDPv4</type>
        <!-- Fast DDS probes this many participant ports per unicast peer; its default of 4
             stops the fifth process on a host from being found. -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <!-- A map of a big grid is megabytes of fragments in one burst: at the system default
             the receiving socket drops most of them. The kernel caps these at
             net.core.rmem_max and wmem_max (docs/deploy.md). -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="bionic_udp_only" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>bionic_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
