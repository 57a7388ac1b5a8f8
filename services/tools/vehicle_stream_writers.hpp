#pragma once

// The writers of the test and load tools that publish as vehicle agents do (platoon_publisher,
// rogue_publisher): a SensorSample and a VehicleTruth writer with the agents' QoS in one
// vehicle's partition, and a bounded wait for the monitor to match.
#include <spdlog/spdlog.h>

#include <chrono>

#include "fdi/services/dds_node.hpp"
#include "fdi/services/listeners.hpp"
#include "fdi/services/topics.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::services {

struct VehicleStreamWriters {
  eprosima::fastdds::dds::DataWriter* samples = nullptr;
  eprosima::fastdds::dds::DataWriter* truth = nullptr;

  /// Creates both writers (the truth writer only `with_truth`) on `node` in `partition`
  /// (VehiclePartition: the monitor fuses a vehicle's samples only from its partition) and
  /// waits up to `match_timeout` for a sample reader (a monitor); publishing starts anyway
  /// after that, with a warning.
  VehicleStreamWriters(DdsNode& node, const std::string& partition,
                       std::chrono::steady_clock::duration match_timeout, bool with_truth = true) {
    samples = node.CreateWriter(node.topic<msg::SensorSamplePubSubType>(kSensorSampleTopic),
                                SensorSampleWriterQos(), nullptr, partition);
    if (with_truth) {
      truth = node.CreateWriter(node.topic<msg::VehicleTruthPubSubType>(kVehicleTruthTopic),
                                VehicleTruthWriterQos(), nullptr, partition);
    }
    if (!WaitForMatch(samples, 1, match_timeout)) {
      spdlog::warn("no monitor matched within {} s; publishing anyway",
                   std::chrono::duration<double>(match_timeout).count());
    }
  }
};

}  // namespace fdi::services
