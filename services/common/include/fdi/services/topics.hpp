#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <optional>
#include <string>

namespace fdi::services {

// Topic names (DESIGN §2; the table with keys, units and QoS is in services/README.md).
inline constexpr const char* kSensorSampleTopic = "fdi/sensor_sample";
inline constexpr const char* kVehicleTruthTopic = "fdi/vehicle_truth";
inline constexpr const char* kAlarmTopic = "fdi/alarm";
inline constexpr const char* kFleetStatusTopic = "fdi/fleet_status";
inline constexpr const char* kAlarmAckTopic = "fdi/alarm_ack";
inline constexpr const char* kFaultCommandTopic = "fdi/fault_command";
inline constexpr const char* kPlatoonStartTopic = "fdi/platoon_start";
inline constexpr const char* kRoadsideScanTopic = "fdi/roadside_scan";
inline constexpr const char* kClockRequestTopic = "fdi/clock_request";
inline constexpr const char* kClockReplyTopic = "fdi/clock_reply";
inline constexpr const char* kRsuCoverageTopic = "fdi/rsu_coverage";
inline constexpr const char* kMonitorHandoverTopic = "fdi/monitor_handover";

/// The partition of vehicle `vehicle`'s samples and truth in platoon `platoon`: "p<P>_veh_<V>".
/// DDS Security grants it to that vehicle's identity alone (deploy/security/pki_lib.sh), and
/// readers check that a sample claiming vehicle V was written in V's partition
/// (DiscoveredWriters).
inline std::string VehiclePartition(int platoon, int vehicle) {
  return "p" + std::to_string(platoon) + "_veh_" + std::to_string(vehicle);
}
/// Every vehicle partition of a platoon (a Fast DDS partition wildcard): "p<P>_veh_*".
inline std::string VehiclePartitionPattern(int platoon) {
  return "p" + std::to_string(platoon) + "_veh_*";
}

/// The partition of platoon `platoon`'s roadside scans (fdi/roadside_scan): "p<P>_roadside".
inline std::string RoadsidePartition(int platoon) {
  return "p" + std::to_string(platoon) + "_roadside";
}

/// Resource limits: Fast DDS keeps at most 10 instances per reader by default, which breaks an
/// 11-vehicle platoon silently (DESIGN §8). Every keyed topic is sized for this many keys.
inline constexpr int kMaxInstances = 10000;
/// Changes of one alarm kept for late joiners (TRANSIENT_LOCAL, KEEP_LAST per key).
inline constexpr int kAlarmDepth = 32;

// One function per topic and side, so that writers and readers always match: the built-in QoS.
// DdsNode replaces it with the topic's profiles of the XML file where it has them (the shipped
// file holds the same values). Every policy is explained in services/README.md.
eprosima::fastdds::dds::DataWriterQos SensorSampleWriterQos();
eprosima::fastdds::dds::DataReaderQos SensorSampleReaderQos();
eprosima::fastdds::dds::DataWriterQos VehicleTruthWriterQos();
eprosima::fastdds::dds::DataReaderQos VehicleTruthReaderQos();
eprosima::fastdds::dds::DataWriterQos AlarmWriterQos();
eprosima::fastdds::dds::DataReaderQos AlarmReaderQos();
eprosima::fastdds::dds::DataWriterQos FleetStatusWriterQos();
eprosima::fastdds::dds::DataReaderQos FleetStatusReaderQos();
eprosima::fastdds::dds::DataWriterQos AlarmAckWriterQos();
eprosima::fastdds::dds::DataReaderQos AlarmAckReaderQos();
eprosima::fastdds::dds::DataWriterQos FaultCommandWriterQos();
eprosima::fastdds::dds::DataReaderQos FaultCommandReaderQos();
eprosima::fastdds::dds::DataWriterQos PlatoonStartWriterQos();
eprosima::fastdds::dds::DataReaderQos PlatoonStartReaderQos();
eprosima::fastdds::dds::DataWriterQos RoadsideScanWriterQos();
eprosima::fastdds::dds::DataReaderQos RoadsideScanReaderQos();
/// fdi/clock_request and fdi/clock_reply (the platoon clock): the same QoS.
eprosima::fastdds::dds::DataWriterQos ClockWriterQos();
eprosima::fastdds::dds::DataReaderQos ClockReaderQos();
/// fdi/rsu_coverage and fdi/monitor_handover (a motorway's RSUs, docs/MOTORWAY.md): the same QoS.
eprosima::fastdds::dds::DataWriterQos MotorwayWriterQos();
eprosima::fastdds::dds::DataReaderQos MotorwayReaderQos();

/// The writer and reader QoS of one topic.
struct TopicQos {
  eprosima::fastdds::dds::DataWriterQos writer;
  eprosima::fastdds::dds::DataReaderQos reader;
};
/// The built-in QoS of a topic above by name (what a profiles file without the topic's
/// profiles gets); nullopt for another name.
std::optional<TopicQos> BuiltinTopicQos(const std::string& topic);
/// Why a writer with `w` and a reader with `r` would never match (DDS request/offer rules:
/// reliability, durability, deadline, liveliness, ownership); nullopt if they can.
std::optional<std::string> WhyNeverMatch(const eprosima::fastdds::dds::DataWriterQos& w,
                                         const eprosima::fastdds::dds::DataReaderQos& r);

}  // namespace fdi::services
