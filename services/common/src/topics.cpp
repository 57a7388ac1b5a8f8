#include "fdi/services/topics.hpp"

#include <algorithm>
#include <utility>

namespace fdi::services {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

namespace {

// Deadline of the periodic vehicle topics: a writer that misses it for an instance it has
// written is reported by the reader (diagnostics only; the monitor's own timer decides).
const Duration_t kSampleDeadline(0, 500000000);
// Lease of the MANUAL_BY_TOPIC liveliness of the sample and truth topics.
const Duration_t kSampleLease(1, 0);
// Per-vehicle history of the 100 Hz topics: KEEP_LAST, deep enough to ride out a reader that
// is busy for a few hundred ms at time-scale 10 without losing samples.
constexpr int kVehicleDepth = 64;

// Everything a topic's writers and readers must agree on: one spec per topic, applied to both
// sides, so that they always match.
struct TopicSpec {
  ReliabilityQosPolicyKind reliability;
  DurabilityQosPolicyKind durability;
  int depth;      // KEEP_LAST depth per instance
  int instances;  // resource limit on keys
  bool vehicle_liveliness;
  // Reliable writers: how often a writer with unacknowledged samples sends a heartbeat, which
  // is what prompts a reader to ask for what it lost. Fast DDS's default of 3 s makes every
  // loss cost seconds (docs/NETWORK.md: 20 % loss gave a median latency of 2.4 s; 50 ms: 21.5 ms).
  int heartbeat_ms;
};

// 50 ms: a lost sample is asked for again well inside the monitor's 0.1 s frame wait.
const TopicSpec kSensorSampleSpec{
    RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, kVehicleDepth, kMaxInstances, true, 50};
// Reliable (DESIGN suggests best effort): neighbours step in lock with this topic, so a lost
// sample would cost a bounded wait. The samples' liveliness: a neighbour whose
// agent died loses it within the lease, which releases the vehicle to its restarted agent's
// writer at once instead of extrapolating it until the silence take-over (5 s).
const TopicSpec kVehicleTruthSpec{
    RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, kVehicleDepth, kMaxInstances, true, 50};
const TopicSpec kAlarmSpec{RELIABLE_RELIABILITY_QOS,
                           TRANSIENT_LOCAL_DURABILITY_QOS,
                           kAlarmDepth,
                           kMaxInstances,
                           false,
                           100};
const TopicSpec kFleetStatusSpec{
    RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, 1, 1000, false, 100};
const TopicSpec kAlarmAckSpec{RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, 64, 1, false, 100};
// TRANSIENT_LOCAL: `host_console fault` writes once and waits for every agent's
// acknowledgement; an agent whose reader matches the writer a moment after the write (discovery
// is matched on both sides independently) still gets the command from the writer's history.
const TopicSpec kFaultCommandSpec{
    RELIABLE_RELIABILITY_QOS, TRANSIENT_LOCAL_DURABILITY_QOS, 8, kMaxInstances, false, 100};

// As the samples: the monitor's frames wait for the scan of their tick (a lost one is asked for
// again within 50 ms), and the scanner's liveliness says when it stopped.
const TopicSpec kRoadsideScanSpec{
    RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, kVehicleDepth, kMaxInstances, true, 50};

// TRANSIENT_LOCAL, one per announcing agent: an agent that starts late still gets the
// platoon's tick 0 from any agent already running.
const TopicSpec kPlatoonStartSpec{
    RELIABLE_RELIABILITY_QOS, TRANSIENT_LOCAL_DURABILITY_QOS, 1, kMaxInstances, false, 100};

// Best effort, volatile: an exchange that is lost is not counted, and one resent after a
// heartbeat would carry a false round trip (the clock filter takes the least round trip).
// Requests keyed by requester, replies by requester and answering agent.
const TopicSpec kClockSpec{
    BEST_EFFORT_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, 4, kMaxInstances, false, 100};

// A motorway's RSUs (fdi/rsu_coverage, fdi/monitor_handover): reliable, the latest per key, a
// loss repaired within 50 ms — a handover's state is one large message, and the monitoring gap
// at a handover waits for it.
const TopicSpec kMotorwaySpec{
    RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, 1, kMaxInstances, false, 50};

template <class Qos>
Qos Apply(Qos q, const TopicSpec& t) {
  q.reliability().kind = t.reliability;
  q.durability().kind = t.durability;
  q.history().kind = KEEP_LAST_HISTORY_QOS;
  q.history().depth = t.depth;
  q.resource_limits().max_instances = t.instances;
  q.resource_limits().max_samples_per_instance = t.depth;
  q.resource_limits().max_samples = t.instances * t.depth;
  q.resource_limits().allocated_samples = std::min(t.instances * t.depth, 256);
  q.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  if (t.vehicle_liveliness) {
    // MANUAL_BY_TOPIC liveliness (AUTOMATIC is broken in 2.9, DESIGN §8); each write asserts it.
    q.liveliness().kind = MANUAL_BY_TOPIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = kSampleLease;
    q.deadline().period = kSampleDeadline;
  }
  return q;
}

DataWriterQos Writer(const TopicSpec& t) {
  DataWriterQos q = Apply(DataWriterQos(DATAWRITER_QOS_DEFAULT), t);
  if (t.vehicle_liveliness) q.liveliness().announcement_period = Duration_t(0, 250000000);
  q.reliable_writer_qos().times.heartbeatPeriod = Duration_t(
      t.heartbeat_ms / 1000, static_cast<std::uint32_t>(t.heartbeat_ms % 1000) * 1000000u);
  return q;
}
DataReaderQos Reader(const TopicSpec& t) { return Apply(DataReaderQos(DATAREADER_QOS_DEFAULT), t); }

}  // namespace

DataWriterQos SensorSampleWriterQos() { return Writer(kSensorSampleSpec); }
DataReaderQos SensorSampleReaderQos() { return Reader(kSensorSampleSpec); }
DataWriterQos VehicleTruthWriterQos() { return Writer(kVehicleTruthSpec); }
DataReaderQos VehicleTruthReaderQos() { return Reader(kVehicleTruthSpec); }
DataWriterQos AlarmWriterQos() { return Writer(kAlarmSpec); }
DataReaderQos AlarmReaderQos() { return Reader(kAlarmSpec); }
DataWriterQos FleetStatusWriterQos() { return Writer(kFleetStatusSpec); }
DataReaderQos FleetStatusReaderQos() { return Reader(kFleetStatusSpec); }
DataWriterQos AlarmAckWriterQos() { return Writer(kAlarmAckSpec); }
DataReaderQos AlarmAckReaderQos() { return Reader(kAlarmAckSpec); }
DataWriterQos FaultCommandWriterQos() { return Writer(kFaultCommandSpec); }
DataReaderQos FaultCommandReaderQos() { return Reader(kFaultCommandSpec); }
DataWriterQos PlatoonStartWriterQos() { return Writer(kPlatoonStartSpec); }
DataReaderQos PlatoonStartReaderQos() { return Reader(kPlatoonStartSpec); }
DataWriterQos RoadsideScanWriterQos() { return Writer(kRoadsideScanSpec); }
DataReaderQos RoadsideScanReaderQos() { return Reader(kRoadsideScanSpec); }
DataWriterQos ClockWriterQos() { return Writer(kClockSpec); }
DataReaderQos ClockReaderQos() { return Reader(kClockSpec); }
DataWriterQos MotorwayWriterQos() { return Writer(kMotorwaySpec); }
DataReaderQos MotorwayReaderQos() { return Reader(kMotorwaySpec); }

std::optional<TopicQos> BuiltinTopicQos(const std::string& topic) {
  const std::pair<const char*, TopicQos (*)()> table[] = {
      {kSensorSampleTopic,
       [] {
         return TopicQos{SensorSampleWriterQos(), SensorSampleReaderQos()};
       }},
      {kVehicleTruthTopic,
       [] {
         return TopicQos{VehicleTruthWriterQos(), VehicleTruthReaderQos()};
       }},
      {kAlarmTopic,
       [] {
         return TopicQos{AlarmWriterQos(), AlarmReaderQos()};
       }},
      {kFleetStatusTopic,
       [] {
         return TopicQos{FleetStatusWriterQos(), FleetStatusReaderQos()};
       }},
      {kAlarmAckTopic,
       [] {
         return TopicQos{AlarmAckWriterQos(), AlarmAckReaderQos()};
       }},
      {kFaultCommandTopic,
       [] {
         return TopicQos{FaultCommandWriterQos(), FaultCommandReaderQos()};
       }},
      {kPlatoonStartTopic,
       [] {
         return TopicQos{PlatoonStartWriterQos(), PlatoonStartReaderQos()};
       }},
      {kRoadsideScanTopic,
       [] {
         return TopicQos{RoadsideScanWriterQos(), RoadsideScanReaderQos()};
       }},
      {kClockRequestTopic,
       [] {
         return TopicQos{ClockWriterQos(), ClockReaderQos()};
       }},
      {kClockReplyTopic,
       [] {
         return TopicQos{ClockWriterQos(), ClockReaderQos()};
       }},
      {kRsuCoverageTopic,
       [] {
         return TopicQos{MotorwayWriterQos(), MotorwayReaderQos()};
       }},
      {kMonitorHandoverTopic,
       [] {
         return TopicQos{MotorwayWriterQos(), MotorwayReaderQos()};
       }},
  };
  for (const auto& [name, make] : table) {
    if (topic == name) return make();
  }
  return std::nullopt;
}

std::optional<std::string> WhyNeverMatch(const DataWriterQos& w, const DataReaderQos& r) {
  // The request/offer rules of DDS 1.4 §2.2.3 that Fast DDS 2.9 enforces.
  const auto seconds = [](const Duration_t& d) { return d.to_ns() * 1e-9; };
  if (r.reliability().kind == RELIABLE_RELIABILITY_QOS &&
      w.reliability().kind == BEST_EFFORT_RELIABILITY_QOS) {
    return std::string("the reader asks for RELIABLE, the writer offers BEST_EFFORT");
  }
  if (r.durability().kind > w.durability().kind) {
    return std::string("the reader asks for a durability (") +
           std::to_string(static_cast<int>(r.durability().kind)) +
           ") stronger than the writer offers (" +
           std::to_string(static_cast<int>(w.durability().kind)) +
           "; 0 VOLATILE, 1 TRANSIENT_LOCAL, 2 TRANSIENT, 3 PERSISTENT)";
  }
  if (seconds(w.deadline().period) > seconds(r.deadline().period)) {
    return "the writer's deadline (" + std::to_string(seconds(w.deadline().period)) +
           " s) is longer than the reader's (" + std::to_string(seconds(r.deadline().period)) +
           " s)";
  }
  if (w.liveliness().kind < r.liveliness().kind) {
    return std::string("the reader asks for a stronger liveliness kind than the writer offers");
  }
  if (seconds(w.liveliness().lease_duration) > seconds(r.liveliness().lease_duration)) {
    return "the writer's liveliness lease (" +
           std::to_string(seconds(w.liveliness().lease_duration)) +
           " s) is longer than the reader's (" +
           std::to_string(seconds(r.liveliness().lease_duration)) + " s)";
  }
  if (w.ownership().kind != r.ownership().kind) {
    return std::string("the writer's and the reader's ownership kinds differ");
  }
  return std::nullopt;
}

}  // namespace fdi::services
