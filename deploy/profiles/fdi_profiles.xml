<?xml version="1.0" encoding="UTF-8" ?>
<!-- Participant profiles of the platoon-fdi services (option: profile NAME). Topic QoS is set in
     code (services/common/src/topics.cpp) so that every writer matches its readers; the
     profiles choose transports and discovery. See services/README.md. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- UDPv4 on every interface (several machines, network-namespace tests). -->
      <transport_descriptor>
        <transport_id>fdi_udp_any</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>64</maxInitialPeersRange>
      </transport_descriptor>
      <!-- UDPv4 on the loopback interface only (tests on one host). -->
      <transport_descriptor>
        <transport_id>fdi_udp_loopback</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>64</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <!-- Fast DDS built-in transports: shared memory between processes of one host, UDPv4
         elsewhere; multicast discovery. -->
    <participant profile_name="default">
      <rtps>
        <name>fdi</name>
        <builtin>
          <discovery_config>
            <!-- Announce often at start (processes of one platoon start together) and every
                 second after; a participant is dropped 10 s after its last announcement. -->
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
            <initialAnnouncements>
              <count>20</count>
              <period><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- UDPv4 only: no shared memory, so traffic really crosses the network stack (and network
         namespaces: shared memory would bypass them, DESIGN §8). -->
    <participant profile_name="udp_only">
      <rtps>
        <name>fdi</name>
        <builtin>
          <discovery_config>
            <!-- Announce often at start (processes of one platoon start together) and every
                 second after; a participant is dropped 10 s after its last announcement. -->
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
            <initialAnnouncements>
              <count>20</count>
              <period><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>fdi_udp_any</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- UDPv4 on 127.0.0.1 only, unicast discovery of up to 64 participants of this host. -->
    <participant profile_name="udp_loopback">
      <rtps>
        <name>fdi</name>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>10</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
            <initialAnnouncements>
              <count>20</count>
              <period><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <userTransports>
          <transport_id>fdi_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Client of a Discovery Server (many machines, no multicast):
           fastdds discovery -i 0 -l 127.0.0.1 -p 11811
         Edit the address for a server on another machine. -->
    <participant profile_name="discovery_client">
      <rtps>
        <name>fdi</name>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>127.0.0.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
