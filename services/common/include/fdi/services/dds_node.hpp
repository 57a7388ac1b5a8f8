#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "fdi/services/checked_type.hpp"
#include "fdi/services/discovered_writers.hpp"
#include "fdi/services/socket_buffers.hpp"

namespace fdi::services {

/// A DDS entity could not be created (bad profile, unknown domain, incompatible QoS, ...).
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What every service needs to join the DDS data space. Defaults:
///   domain 0; profile "default"; profiles_file = $FDI_PROFILES_FILE if set, else
///   <source>/deploy/profiles/fdi_profiles.xml (compiled in); name "fdi".
struct NodeConfig {
  int domain = 0;
  std::string profile = "default";
  std::string profiles_file;  ///< Empty: DefaultProfilesFile().
  std::string name = "fdi";   ///< Participant name (shows in discovery tools).
  /// Topic QoS variant: TOPIC.VARIANT profiles where the file has them (e.g. best_effort).
  std::string qos_variant;
  /// DDS Security: the PKI folder (deploy/security/make_pki.sh) and this participant's identity
  /// in it (identities/NAME). Empty: no security.
  std::string secure_dir;
  std::string identity;  ///< Empty: the service's own (p<P>_vehicle_<V>, p<P>_monitor, ...).
  /// Shared memory: a profile with Fast DDS's built-in transports (shared memory and UDPv4)
  /// keeps both; without it (the default, `--shared-memory` turns it on) it gets UDPv4 alone.
  /// Why off by default: a process restarted after `kill -9` on shared memory stayed
  /// deaf to its live peers now and then (a restarted console in 1 run of 3, a restarted
  /// monitor in 2 of 11 runs of integration.monitor_restart). With it on, a participant that
  /// finds a dead port of its domain that a live process still maps (RemoveZombieShmFiles) runs
  /// on UDPv4 alone, with a warning: on that port it would not hear that process.
  bool shared_memory = false;
  /// The receive and send buffer of every UDP socket [bytes] (`--socket-buffer`; a size an
  /// XML transport sets is kept): kDefaultSocketBufferBytes (4 MiB), so that a process starved
  /// of CPU for a moment does not drop datagrams (socket_buffers.hpp); 0: the kernel's default.
  std::uint32_t socket_buffer_bytes = kDefaultSocketBufferBytes;
  /// Unicast discovery (`--peers`): the IPv4 addresses this participant announces itself to,
  /// instead of the multicast group (SetUnicastPeers). Empty: the profile's discovery.
  std::vector<std::string> peers;
};

/// $FDI_PROFILES_FILE, else the deploy/profiles/fdi_profiles.xml of the source tree.
std::string DefaultProfilesFile();

/// The names of the data_writer and publisher (`writers`), data_reader and subscriber
/// (`readers`) profiles of a profiles file, as DdsNode reads them beside Fast DDS (tinyxml2):
/// none for a file that cannot be read or parsed (Fast DDS's own load says why). Never throws
/// for bad XML.
struct EndpointProfiles {
  std::set<std::string> writers, readers;
};
EndpointProfiles ReadEndpointProfiles(const std::string& file);

/// Names of the participant profiles the shipped XML defines.
/// "default" (Fast DDS's built-ins: UDPv4, and shared memory with NodeConfig::shared_memory),
/// "udp_only" (UDPv4 only, every interface),
/// "udp_roaming" (udp_only, a participant dropped after 5 min of silence: hosts that leave each
/// other's radio range and come back),
/// "udp_loopback" (UDPv4 on 127.0.0.1 only: network tests on one host),
/// "discovery_client" (client of a Discovery Server at 127.0.0.1:11811).

/// One participant with one publisher and one subscriber, created from an XML profile
/// (transports, discovery) with the domain given on the command line. Owns every entity it
/// creates and deletes them in order on destruction (which also removes its shared-memory
/// segments). Creation failures throw DdsError.
class DdsNode {
 public:
  explicit DdsNode(const NodeConfig& config);
  ~DdsNode();
  DdsNode(const DdsNode&) = delete;
  DdsNode& operator=(const DdsNode&) = delete;

  /// The topic `name` of type T (a fastddsgen PubSubType), registered on first use, with a
  /// deserialize() that refuses malformed payloads (CheckedPubSubType).
  template <class PubSubType>
  eprosima::fastdds::dds::Topic* topic(const std::string& name) {
    eprosima::fastdds::dds::TypeSupport type(new CheckedPubSubType<PubSubType>());
    return Topic(name, type);
  }

  /// `qos` is the topic's built-in QoS (topics.hpp); the data_writer / data_reader profiles
  /// named after the topic in the profiles file (TOPIC.VARIANT first with a qos_variant)
  /// replace it. Both sides of a topic are resolved together: a pair that could never match
  /// throws fdi::InvalidArgument (bad configuration: exit 2) naming the topic, the profiles
  /// and the policy.
  /// `partition`: the writer's publisher's partition ("" the default one; VehiclePartition for a
  /// vehicle's streams). Under DDS Security a partition the identity is not granted fails here
  /// (DdsError).
  eprosima::fastdds::dds::DataWriter* CreateWriter(
      eprosima::fastdds::dds::Topic* topic, const eprosima::fastdds::dds::DataWriterQos& qos,
      eprosima::fastdds::dds::DataWriterListener* listener = nullptr,
      const std::string& partition = {});
  /// `partitions`: the reader's subscriber's partitions (none: the default one; wildcards match
  /// as in Fast DDS, e.g. VehiclePartitionPattern).
  eprosima::fastdds::dds::DataReader* CreateReader(
      eprosima::fastdds::dds::TopicDescription* topic,
      const eprosima::fastdds::dds::DataReaderQos& qos,
      eprosima::fastdds::dds::DataReaderListener* listener = nullptr,
      const std::vector<std::string>& partitions = {});

  /// Where a topic's writer and reader QoS come from (see CreateWriter) and what they are.
  struct ResolvedQos {
    eprosima::fastdds::dds::DataWriterQos writer;
    eprosima::fastdds::dds::DataReaderQos reader;
    std::string writer_source, reader_source;  ///< "built-in" or "profile NAME"
  };
  /// Both sides of `topic` as CreateWriter / CreateReader would use them (throws DdsError as
  /// they do).
  ResolvedQos TopicQosOf(const std::string& topic) { return QosOf(topic, nullptr, nullptr); }

  eprosima::fastdds::dds::DomainParticipant* participant() const { return participant_; }
  const NodeConfig& config() const { return config_; }
  /// The partitions of the writers this participant discovered (a sample's origin).
  const DiscoveredWriters& discovered_writers() const { return writers_; }
  /// Whether this participant runs DDS Security (NodeConfig::secure_dir).
  bool secure() const { return !config_.secure_dir.empty(); }

 private:
  eprosima::fastdds::dds::Topic* Topic(const std::string& name,
                                       eprosima::fastdds::dds::TypeSupport type);
  ResolvedQos QosOf(const std::string& topic, const eprosima::fastdds::dds::DataWriterQos* writer,
                    const eprosima::fastdds::dds::DataReaderQos* reader);

  eprosima::fastdds::dds::Publisher* PublisherIn(const std::string& partition);
  std::string WhyNoEntity(const std::string& qos_source) const;
  eprosima::fastdds::dds::Subscriber* SubscriberIn(const std::vector<std::string>& partitions);

  NodeConfig config_;
  DiscoveredWriters writers_;  // the participant's listener: outlives the participant
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;    // the default partition
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;  // the default partition
  std::map<std::string, eprosima::fastdds::dds::Publisher*> partition_publishers_;
  std::map<std::string, eprosima::fastdds::dds::Subscriber*> partition_subscribers_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace fdi::services
