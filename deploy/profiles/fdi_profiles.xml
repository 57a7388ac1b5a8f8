<?xml version="1.0" encoding="UTF-8" ?>
<!-- Profiles of the platoon-fdi services: participants (option `profile NAME`: transports and
     discovery) and the QoS of every topic's writers and readers (named after the topic). See
     services/README.md. -->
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

    <!-- UDPv4 only, for hosts that leave each other's radio range and come back (a motorway in
         the lab, deploy/launch_motorway.sh lab): a participant is dropped only after 5 min of
         silence, so that a vehicle coming into an RSU's range is not discovered anew at the
         lossy edge of its coverage. Observed with udp_only's 10 s: a vehicle dropped while out
         of range was announced again once in range, and its endpoints never matched that RSU's
         (one pair of 21, in one run of eight; docs/MOTORWAY.md). Liveness is the services' own
         (silence timeouts, the RSUs' 2 s coverage lease), not the participant's lease. -->
    <participant profile_name="udp_roaming">
      <rtps>
        <name>fdi</name>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>300</sec></leaseDuration>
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
    <!-- Topic QoS: a data_writer and a data_reader profile named after each topic. The
         services take them from here (the built-in values of services/common/src/topics.cpp
         are the same, and used for a topic a profiles file lacks); a writer and a reader
         profile of one topic that could never match are refused at start. Option qos-variant V
         takes TOPIC.V where it exists (shipped: best_effort, for the sensor samples). -->
    <!-- fdi/sensor_sample: 100 Hz per vehicle; RELIABLE with 50 ms heartbeats: a lost sample is asked for again within the monitor's 0.1 s frame wait (docs/NETWORK.md, "Loss, delay and bandwidth without netem"). MANUAL_BY_TOPIC liveliness, each write asserts it (AUTOMATIC is broken in 2.9); a 0.5 s deadline per vehicle. -->
    <data_writer profile_name="fdi/sensor_sample">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>640000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>MANUAL_BY_TOPIC</kind><lease_duration><sec>1</sec></lease_duration><announcement_period><nanosec>250000000</nanosec></announcement_period></liveliness>
        <deadline><period><nanosec>500000000</nanosec></period></deadline>
      </qos>
      <times><heartbeatPeriod><nanosec>50000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="fdi/sensor_sample">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>640000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>MANUAL_BY_TOPIC</kind><lease_duration><sec>1</sec></lease_duration></liveliness>
        <deadline><period><nanosec>500000000</nanosec></period></deadline>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- fdi/vehicle_truth: neighbours step in lock with it: a lost truth would cost a bounded wait. The samples' liveliness and deadline: a neighbour whose agent died loses its liveliness within 1 s, which hands the vehicle to its restarted agent's writer at once. -->
    <data_writer profile_name="fdi/vehicle_truth">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>640000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>MANUAL_BY_TOPIC</kind><lease_duration><sec>1</sec></lease_duration><announcement_period><nanosec>250000000</nanosec></announcement_period></liveliness>
        <deadline><period><nanosec>500000000</nanosec></period></deadline>
      </qos>
      <times><heartbeatPeriod><nanosec>50000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="fdi/vehicle_truth">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>640000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>MANUAL_BY_TOPIC</kind><lease_duration><sec>1</sec></lease_duration></liveliness>
        <deadline><period><nanosec>500000000</nanosec></period></deadline>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- fdi/alarm: 32 changes per alarm kept for a console that joins late. -->
    <data_writer profile_name="fdi/alarm">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>320000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="fdi/alarm">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>320000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- fdi/fleet_status: ~10 Hz, the newest only. -->
    <data_writer profile_name="fdi/fleet_status">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times><heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="fdi/fleet_status">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>1000</max_samples>
          <max_instances>1000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- fdi/alarm_ack: unkeyed. -->
    <data_writer profile_name="fdi/alarm_ack">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times><heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="fdi/alarm_ack">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- fdi/fault_command: an agent matched just after the write still gets it. -->
    <data_writer profile_name="fdi/fault_command">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>80000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="fdi/fault_command">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>80000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- fdi/platoon_start: a later agent finds the running schedule. -->
    <data_writer profile_name="fdi/platoon_start">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>10000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="fdi/platoon_start">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>10000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- fdi/clock_request, fdi/clock_reply: the platoon clock's exchanges; best effort (a
         resent exchange would carry a false round trip), volatile. -->
    <data_writer profile_name="fdi/clock_request">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>40000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times><heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="fdi/clock_request">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>40000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <data_writer profile_name="fdi/clock_reply">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>40000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times><heartbeatPeriod><nanosec>100000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="fdi/clock_reply">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>40000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- fdi/rsu_coverage, fdi/monitor_handover: a motorway's RSUs (docs/MOTORWAY.md); reliable,
         the latest per key, a loss repaired within 50 ms. -->
    <data_writer profile_name="fdi/rsu_coverage">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>10000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times><heartbeatPeriod><nanosec>50000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="fdi/rsu_coverage">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>10000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <data_writer profile_name="fdi/monitor_handover">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>10000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times><heartbeatPeriod><nanosec>50000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="fdi/monitor_handover">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>10000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- fdi/roadside_scan: the roadside sensor's spacings, one message per tick; as the samples. -->
    <data_writer profile_name="fdi/roadside_scan">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>640000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>MANUAL_BY_TOPIC</kind><lease_duration><sec>1</sec></lease_duration><announcement_period><nanosec>250000000</nanosec></announcement_period></liveliness>
        <deadline><period><nanosec>500000000</nanosec></period></deadline>
      </qos>
      <times><heartbeatPeriod><nanosec>50000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="fdi/roadside_scan">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>640000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>MANUAL_BY_TOPIC</kind><lease_duration><sec>1</sec></lease_duration></liveliness>
        <deadline><period><nanosec>500000000</nanosec></period></deadline>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- fdi/sensor_sample.best_effort (option qos-variant best_effort): ROS 2's sensor-data QoS;
         a lost sample stays lost (the monitor's GapBridge holds the vehicle's last one). -->
    <data_writer profile_name="fdi/sensor_sample.best_effort">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>640000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>MANUAL_BY_TOPIC</kind><lease_duration><sec>1</sec></lease_duration><announcement_period><nanosec>250000000</nanosec></announcement_period></liveliness>
        <deadline><period><nanosec>500000000</nanosec></period></deadline>
      </qos>
      <times><heartbeatPeriod><nanosec>50000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="fdi/sensor_sample.best_effort">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>640000</max_samples>
          <max_instances>10000</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>MANUAL_BY_TOPIC</kind><lease_duration><sec>1</sec></lease_duration></liveliness>
        <deadline><period><nanosec>500000000</nanosec></period></deadline>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
