#pragma once

#include <fastdds/rtps/common/InstanceHandle.h>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace fdi::services {

/// The partitions every writer this participant discovered was announced with. A vehicle's
/// samples and truth are written in its partition (VehiclePartition), which DDS Security grants
/// to that vehicle's identity alone; a reader checks that a sample claiming vehicle V comes from
/// a writer in V's partition, so one identity cannot speak for another inside its own
/// partition either. A stream's owner (WriterOwnership) passed this check when it became the
/// owner, so readers ask it only for other writers (no lookup per sample). Fast DDS 2.9 tells the
/// participant listener of a writer before pairing it with any local reader
/// (PDP::addWriterProxyData, then EDP pairing), so the writer of every sample taken is known here.
/// Thread-safe (discovery runs on Fast DDS's thread).
class DiscoveredWriters : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  using Handle = eprosima::fastrtps::rtps::InstanceHandle_t;

  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;

  /// True iff `writer` was announced with exactly one partition, `partition`.
  bool WritesOnlyIn(const Handle& writer, const std::string& partition) const;
  /// The partitions of `writer` joined with ';' ("?" if never discovered), for messages.
  std::string PartitionsOf(const Handle& writer) const;

 private:
  mutable std::mutex mutex_;
  std::map<Handle, std::vector<std::string>> partitions_;
};

}  // namespace fdi::services
