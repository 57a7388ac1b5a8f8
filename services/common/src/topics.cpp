#include "fdi/services/topics.hpp"

namespace fdi::services {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

namespace {

// Deadline of the periodic vehicle topics: a writer that misses it for an instance it has
// written is reported by the reader (diagnostics only; the monitor's own timer decides).
const Duration_t kSampleDeadline(0, 500000000);
// MANUAL_BY_TOPIC liveliness (AUTOMATIC is broken in 2.9, DESIGN §8); each write asserts it.
const Duration_t kSampleLease(1, 0);
// Per-vehicle history of the 100 Hz topics: KEEP_LAST, deep enough to ride out a reader that
// is busy for a few hundred ms at time-scale 10 without losing samples.
constexpr int kVehicleDepth = 64;

template <class Qos>
void Common(Qos* q, ReliabilityQosPolicyKind reliability, DurabilityQosPolicyKind durability,
            int depth, int instances) {
  q->reliability().kind = reliability;
  q->durability().kind = durability;
  q->history().kind = KEEP_LAST_HISTORY_QOS;
  q->history().depth = depth;
  q->resource_limits().max_instances = instances;
  q->resource_limits().max_samples_per_instance = depth;
  q->resource_limits().max_samples = instances * depth;
  q->resource_limits().allocated_samples = std::min(instances * depth, 256);
  q->endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
}

template <class Qos>
void VehicleLiveliness(Qos* q) {
  q->liveliness().kind = MANUAL_BY_TOPIC_LIVELINESS_QOS;
  q->liveliness().lease_duration = kSampleLease;
  q->deadline().period = kSampleDeadline;
}

}  // namespace

DataWriterQos SensorSampleWriterQos() {
  DataWriterQos q = DATAWRITER_QOS_DEFAULT;
  Common(&q, RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, kVehicleDepth, kMaxInstances);
  VehicleLiveliness(&q);
  q.liveliness().announcement_period = Duration_t(0, 250000000);
  return q;
}

DataReaderQos SensorSampleReaderQos() {
  DataReaderQos q = DATAREADER_QOS_DEFAULT;
  Common(&q, RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, kVehicleDepth, kMaxInstances);
  VehicleLiveliness(&q);
  return q;
}

DataWriterQos VehicleTruthWriterQos() {
  DataWriterQos q = DATAWRITER_QOS_DEFAULT;
  // Reliable (DESIGN suggests best effort): neighbours step in lock with this topic, so a lost
  // sample would cost a bounded wait.
  Common(&q, RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, kVehicleDepth, kMaxInstances);
  return q;
}

DataReaderQos VehicleTruthReaderQos() {
  DataReaderQos q = DATAREADER_QOS_DEFAULT;
  Common(&q, RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, kVehicleDepth, kMaxInstances);
  return q;
}

DataWriterQos AlarmWriterQos() {
  DataWriterQos q = DATAWRITER_QOS_DEFAULT;
  Common(&q, RELIABLE_RELIABILITY_QOS, TRANSIENT_LOCAL_DURABILITY_QOS, kAlarmDepth, kMaxInstances);
  return q;
}

DataReaderQos AlarmReaderQos() {
  DataReaderQos q = DATAREADER_QOS_DEFAULT;
  Common(&q, RELIABLE_RELIABILITY_QOS, TRANSIENT_LOCAL_DURABILITY_QOS, kAlarmDepth, kMaxInstances);
  return q;
}

DataWriterQos FleetStatusWriterQos() {
  DataWriterQos q = DATAWRITER_QOS_DEFAULT;
  Common(&q, RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, 1, 1000);
  return q;
}

DataReaderQos FleetStatusReaderQos() {
  DataReaderQos q = DATAREADER_QOS_DEFAULT;
  Common(&q, RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, 1, 1000);
  return q;
}

DataWriterQos AlarmAckWriterQos() {
  DataWriterQos q = DATAWRITER_QOS_DEFAULT;
  Common(&q, RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, 64, 1);
  return q;
}

DataReaderQos AlarmAckReaderQos() {
  DataReaderQos q = DATAREADER_QOS_DEFAULT;
  Common(&q, RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, 64, 1);
  return q;
}

DataWriterQos FaultCommandWriterQos() {
  DataWriterQos q = DATAWRITER_QOS_DEFAULT;
  Common(&q, RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, 8, kMaxInstances);
  return q;
}

DataReaderQos FaultCommandReaderQos() {
  DataReaderQos q = DATAREADER_QOS_DEFAULT;
  Common(&q, RELIABLE_RELIABILITY_QOS, VOLATILE_DURABILITY_QOS, 8, kMaxInstances);
  return q;
}

}  // namespace fdi::services
