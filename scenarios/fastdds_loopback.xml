<?xml version="1.0" encoding="UTF-8" ?>
<!--
  dnmpc's default Fast DDS set-up as an XML profile: the same as the QoS the agents build in
  code (common/dds/participant.cc, loopbackParticipantQos), so nothing leaves this machine.

  Use:   FASTRTPS_DEFAULT_PROFILES_FILE=scenarios/fastdds_loopback.xml dnmpc_agent ...
  LAN:   copy this file; in the transport put the LAN interface's address in
         interfaceWhiteList (or remove the list), replace 127.0.0.1 in the three locator lists
         by this host's LAN address, and add one initialPeersList locator per peer host.
  Keep UDPv4 alone: listing shared memory next to it sends every sample over both.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>dnmpc_udp_loopback</transport_id>
        <type>UDPv4</type>
        <!-- Only the loopback interface sends and receives. -->
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- Announce to 64 participant ids per host (default 4: agents 5+ never meet). -->
        <maxInitialPeersRange>64</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="dnmpc_loopback" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>dnmpc_udp_loopback</transport_id>
        </userTransports>
        <!-- Port 0: Fast DDS computes the well-known ports of domain and participant id. -->
        <defaultUnicastLocatorList>
          <locator>
            <udpv4>
              <address>127.0.0.1</address>
              <port>0</port>
            </udpv4>
          </locator>
        </defaultUnicastLocatorList>
        <builtin>
          <discovery_config>
            <!-- 30 announcements 100 ms apart, then every 0.5 s: late joiners match fast. -->
            <initialAnnouncements>
              <count>30</count>
              <period>
                <sec>0</sec>
                <nanosec>100000000</nanosec>
              </period>
            </initialAnnouncements>
            <leaseAnnouncement>
              <sec>0</sec>
              <nanosec>500000000</nanosec>
            </leaseAnnouncement>
            <leaseDuration>
              <sec>5</sec>
              <nanosec>0</nanosec>
            </leaseDuration>
          </discovery_config>
          <!-- Explicit unicast metatraffic locator: an empty list would add the multicast
               discovery locator 239.255.0.1. -->
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
                <port>0</port>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <!-- Unicast initial peers replace multicast discovery. -->
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
                <port>0</port>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
