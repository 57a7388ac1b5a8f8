#include "fdi/services/discovered_writers.hpp"

#include <fastdds/rtps/builtin/data/WriterProxyData.h>

namespace fdi::services {

using eprosima::fastrtps::rtps::WriterDiscoveryInfo;

void DiscoveredWriters::on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                               WriterDiscoveryInfo&& info) {
  const Handle handle(info.info.guid());
  std::lock_guard<std::mutex> lock(mutex_);
  if (info.status == WriterDiscoveryInfo::REMOVED_WRITER) {
    partitions_.erase(handle);
    return;
  }
  partitions_[handle] = info.info.m_qos.m_partition.names();
}

bool DiscoveredWriters::WritesOnlyIn(const Handle& writer, const std::string& partition) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = partitions_.find(writer);
  return it != partitions_.end() && it->second.size() == 1 && it->second[0] == partition;
}

std::string DiscoveredWriters::PartitionsOf(const Handle& writer) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = partitions_.find(writer);
  if (it == partitions_.end()) return "?";
  std::string out;
  for (const std::string& p : it->second) out += (out.empty() ? "" : ";") + p;
  return out.empty() ? "(default partition)" : out;
}

}  // namespace fdi::services
