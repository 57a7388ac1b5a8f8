#pragma once

// Writers as Fast DDS's discovery announces them, without a participant: what the tests of
// DiscoveredWriters, PieceGate, PlatoonMonitor and NeighbourTruth feed the participant listener.

#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "fdi/services/discovered_writers.hpp"

namespace fdi::services::discovery_fakes {

using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;
using eprosima::fastrtps::rtps::WriterProxyData;

/// The GUID of writer `entity` of participant `participant` (a user-defined writer's kind).
inline GUID_t WriterGuid(std::uint8_t participant, std::uint8_t entity = 1) {
  GUID_t g;
  g.guidPrefix.value[0] = participant;
  g.entityId.value[2] = entity;
  g.entityId.value[3] = 0x02;
  return g;
}

/// What Fast DDS tells the participant listener of writer `guid` announced (or changed,
/// removed: `status`) with `partitions`.
inline void Announce(
    DiscoveredWriters* writers, const GUID_t& guid, const std::vector<std::string>& partitions,
    WriterDiscoveryInfo::DISCOVERY_STATUS status = WriterDiscoveryInfo::DISCOVERED_WRITER) {
  WriterProxyData data(4, 4);
  data.guid(guid);
  for (const std::string& p : partitions) data.m_qos.m_partition.push_back(p.c_str());
  WriterDiscoveryInfo info(data);
  info.status = status;
  writers->on_publisher_discovery(nullptr, std::move(info));
}

}  // namespace fdi::services::discovery_fakes
