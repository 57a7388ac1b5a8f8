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
/// partition either. Fast DDS 2.9 tells the participant listener of a writer before pairing it
/// with any local reader (PDP::addWriterProxyData, then EDP pairing), so the writer of every
/// sample taken is known here. Thread-safe (discovery runs on Fast DDS's thread).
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

/// Remembers the one writer verified for a stream, so that the partition is looked up once per
/// writer and not once per sample.
class VerifiedWriter {
 public:
  using Handle = DiscoveredWriters::Handle;
  /// True iff `writer` writes only in `partition` (cached for the last writer that did).
  bool Check(const DiscoveredWriters& writers, const Handle& writer, const std::string& partition) {
    if (has_ && writer == handle_) return true;
    if (!writers.WritesOnlyIn(writer, partition)) return false;
    handle_ = writer;
    has_ = true;
    return true;
  }

 private:
  bool has_ = false;
  Handle handle_{};
};

}  // namespace fdi::services
