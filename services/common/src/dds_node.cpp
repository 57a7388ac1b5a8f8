#include "fdi/services/dds_node.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <spdlog/spdlog.h>
#include <tinyxml2.h>

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fstream>
#include <mutex>
#include <set>
#include <vector>

#include "fdi/common/error.hpp"
#include "fdi/services/security.hpp"
#include "fdi/services/shm_janitor.hpp"
#include "fdi/services/socket_buffers.hpp"
#include "fdi/services/topics.hpp"
#include "fdi/services/unicast_discovery.hpp"

namespace fdi::services {

using namespace eprosima::fastdds::dds;

std::string DefaultProfilesFile() {
  if (const char* env = std::getenv("FDI_PROFILES_FILE"); env != nullptr && *env != '\0') {
    return env;
  }
  return FDI_DEFAULT_PROFILES_FILE;
}

namespace {

// The factory is a process-wide singleton; load each XML file once.
void LoadProfiles(const std::string& file) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count(file) != 0) return;
  if (!std::ifstream(file).good()) throw DdsError("cannot read the QoS profiles file " + file);
  if (DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot load the QoS profiles file " + file);
  }
  loaded.insert(file);
}

}  // namespace

// Asking Fast DDS for an endpoint profile it lacks logs an error, so the names are read first.
EndpointProfiles ReadEndpointProfiles(const std::string& file) {
  tinyxml2::XMLDocument doc;
  EndpointProfiles out;
  if (doc.LoadFile(file.c_str()) != tinyxml2::XML_SUCCESS) return out;  // Fast DDS said why
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (root == nullptr) return out;
  const tinyxml2::XMLElement* profiles = root->FirstChildElement("profiles");
  if (profiles == nullptr && std::string(root->Name()) == "profiles") profiles = root;
  if (profiles == nullptr) return out;
  for (const tinyxml2::XMLElement* e = profiles->FirstChildElement(); e != nullptr;
       e = e->NextSiblingElement()) {
    const char* name = e->Attribute("profile_name");
    if (name == nullptr) continue;
    const std::string tag = e->Name();
    if (tag == "data_writer" || tag == "publisher") out.writers.insert(name);
    if (tag == "data_reader" || tag == "subscriber") out.readers.insert(name);
  }
  return out;
}

namespace {

// ReadEndpointProfiles, once per file (std::map keeps its entries in place).
const EndpointProfiles& EndpointProfilesOf(const std::string& file) {
  static std::mutex mutex;
  static std::map<std::string, EndpointProfiles> by_file;
  std::lock_guard<std::mutex> lock(mutex);
  auto f = by_file.find(file);
  if (f == by_file.end()) f = by_file.emplace(file, ReadEndpointProfiles(file)).first;
  return f->second;
}

}  // namespace

DdsNode::DdsNode(const NodeConfig& config) : config_(config) {
  if (config_.profiles_file.empty()) config_.profiles_file = DefaultProfilesFile();
  if (config_.domain < 0 || config_.domain > 232) {
    throw DdsError("domain " + std::to_string(config_.domain) + " is outside 0..232");
  }
  LoadProfiles(config_.profiles_file);
  if (!config_.qos_variant.empty()) {
    // A variant no profile has would change nothing, silently: refuse it.
    const EndpointProfiles& names = EndpointProfilesOf(config_.profiles_file);
    const std::string suffix = "." + config_.qos_variant;
    bool any = false;
    for (const std::set<std::string>* set : {&names.writers, &names.readers}) {
      for (const std::string& n : *set) {
        any = any || (n.size() > suffix.size() &&
                      n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0);
      }
    }
    if (!any) {
      throw InvalidArgument("--qos-variant " + config_.qos_variant + ": " + config_.profiles_file +
                            " has no data_writer or data_reader profile "
                            "TOPIC" +
                            suffix);
    }
  }
  auto* factory = DomainParticipantFactory::get_instance();
  DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(config_.profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("no participant profile '" + config_.profile + "' in " + config_.profiles_file);
  }
  qos.name(config_.name);
  // What participants killed hard left in shared memory.
  const ShmCleanup shm = RemoveZombieShmFiles();
  if (shm.ports + shm.segments > 0) {
    spdlog::info("shared memory: removed {} port(s) and {} segment(s) left by processes that died",
                 shm.ports, shm.segments);
  }
  bool shared_memory = config_.shared_memory;
  if (shared_memory && qos.transport().use_builtin_transports) {
    std::string dead;
    for (int port : shm.dead_ports_kept) {
      if (PortOfDomain(port, config_.domain))
        dead += (dead.empty() ? "" : ", ") + std::to_string(port);
    }
    if (!dead.empty()) {
      // A participant that takes such a port over would not hear the processes that outlived
      // its old owner (they write to the old port's memory): UDPv4 alone reaches them all.
      spdlog::warn(
          "shared memory: port(s) {} of domain {} belong to processes that died (kill -9?) and "
          "live processes still map them: they write to them (Fast DDS {} keeps a port it "
          "opened), so a participant re-created on such a port would not hear them. This "
          "participant runs on UDPv4 alone, which reaches them all; the dead ports are removed "
          "once no process maps them",
          dead, config_.domain, FASTRTPS_VERSION_STR);
      shared_memory = false;
    }
  }
  if (!shared_memory && qos.transport().use_builtin_transports) {
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  }
  if (!config_.peers.empty()) SetUnicastPeers(config_.peers, &qos);
  // Buffers that ride out a moment without CPU (socket_buffers.hpp); the kernel's caps said.
  if (ApplySocketBuffers(config_.socket_buffer_bytes, &qos) > 0) {
    const std::string cut =
        SocketBufferCapWarning(config_.socket_buffer_bytes, ReadSocketBufferCaps());
    if (!cut.empty()) spdlog::warn("{}", cut);
  }
  if (secure()) {
    // Checked here: Fast DDS 2.9.1 mostly says "initialization error" without a reason.
    const SecurityFiles files = SecurityFilesOf(config_.secure_dir, config_.identity);
    const std::string subject = CheckSecurityFiles(files);
    AddSecurityProperties(files, &qos.properties());
    spdlog::info("security: identity {} ({}), PKI {}", files.identity, subject, config_.secure_dir);
    if (kFastDdsSecureDiscoveryRace) {
      if (const std::string why = MulticastDiscoveryHazard(qos); !why.empty()) {
        spdlog::warn(
            "security: {}: with Fast DDS {} two participants that start together may never "
            "authenticate, or a process may abort (a race fixed upstream in 2.9.2; "
            "docs/SECURITY.md)",
            why, FASTRTPS_VERSION_STR);
      }
    }
  }
  // The listener hears of writers before they match (DiscoveredWriters); no entity callbacks.
  participant_ = factory->create_participant(config_.domain, qos, &writers_, StatusMask::none());
  if (participant_ == nullptr) {
    throw DdsError("cannot create a participant on domain " + std::to_string(config_.domain) +
                   " with profile " + config_.profile +
                   (secure() ? " and DDS Security (see the Fast DDS error above)" : ""));
  }
  publisher_ = participant_->create_publisher(PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    factory->delete_participant(participant_);
    throw DdsError("cannot create a publisher or subscriber");
  }
}

DdsNode::~DdsNode() {
  if (participant_ == nullptr) return;
  // Readers and writers first, then topics, then the participant (which releases its
  // shared-memory segments).
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

Topic* DdsNode::Topic(const std::string& name, TypeSupport type) {
  auto it = topics_.find(name);
  if (it != topics_.end()) return it->second;
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot register the type of " + name);
  }
  auto* t = participant_->create_topic(name, type.get_type_name(), TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw DdsError("cannot create the topic " + name);
  topics_[name] = t;
  return t;
}

DdsNode::ResolvedQos DdsNode::QosOf(const std::string& topic, const DataWriterQos* writer,
                                    const DataReaderQos* reader) {
  // The caller's built-in for its side, the table's for the other.
  const std::optional<TopicQos> builtin = BuiltinTopicQos(topic);
  ResolvedQos q{DataWriterQos(DATAWRITER_QOS_DEFAULT), DataReaderQos(DATAREADER_QOS_DEFAULT),
                "built-in", "built-in"};
  if (builtin) {
    q.writer = builtin->writer;
    q.reader = builtin->reader;
  }
  if (writer != nullptr) q.writer = *writer;
  if (reader != nullptr) q.reader = *reader;
  const EndpointProfiles& names = EndpointProfilesOf(config_.profiles_file);
  // TOPIC.VARIANT where the file has it, else TOPIC, else the built-in.
  std::vector<std::string> candidates;
  if (!config_.qos_variant.empty()) candidates.push_back(topic + "." + config_.qos_variant);
  candidates.push_back(topic);
  for (const std::string& name : candidates) {
    if (q.writer_source == "built-in" && names.writers.count(name) != 0) {
      DataWriterQos w;
      if (publisher_->get_datawriter_qos_from_profile(name, w) != ReturnCode_t::RETCODE_OK) {
        throw DdsError("cannot read the data_writer profile '" + name + "' of " +
                       config_.profiles_file);
      }
      q.writer = w;
      q.writer_source = "profile " + name;
    }
    if (q.reader_source == "built-in" && names.readers.count(name) != 0) {
      DataReaderQos r;
      if (subscriber_->get_datareader_qos_from_profile(name, r) != ReturnCode_t::RETCODE_OK) {
        throw DdsError("cannot read the data_reader profile '" + name + "' of " +
                       config_.profiles_file);
      }
      q.reader = r;
      q.reader_source = "profile " + name;
    }
  }
  // A topic of no table (a tool's own) has only the caller's side: nothing to compare it with.
  const bool writer_known = builtin || writer != nullptr || q.writer_source != "built-in";
  const bool reader_known = builtin || reader != nullptr || q.reader_source != "built-in";
  if (!(writer_known && reader_known)) return q;
  if (std::optional<std::string> why = WhyNeverMatch(q.writer, q.reader)) {
    throw InvalidArgument(topic + ": its writers (" + q.writer_source + ") and readers (" +
                          q.reader_source + ") in " + config_.profiles_file +
                          " would never match: " + *why);
  }
  spdlog::debug("{}: writer QoS from the {}, reader QoS from the {}", topic, q.writer_source,
                q.reader_source);
  return q;
}

namespace {
std::string Joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ";") + n;
  return out;
}
}  // namespace

Publisher* DdsNode::PublisherIn(const std::string& partition) {
  if (partition.empty()) return publisher_;
  auto it = partition_publishers_.find(partition);
  if (it != partition_publishers_.end()) return it->second;
  PublisherQos qos = PUBLISHER_QOS_DEFAULT;
  qos.partition().push_back(partition.c_str());
  Publisher* p = participant_->create_publisher(qos);
  if (p == nullptr) throw DdsError("cannot create a publisher in the partition " + partition);
  partition_publishers_[partition] = p;
  return p;
}

Subscriber* DdsNode::SubscriberIn(const std::vector<std::string>& partitions) {
  if (partitions.empty()) return subscriber_;
  const std::string key = Joined(partitions);
  auto it = partition_subscribers_.find(key);
  if (it != partition_subscribers_.end()) return it->second;
  SubscriberQos qos = SUBSCRIBER_QOS_DEFAULT;
  for (const std::string& p : partitions) qos.partition().push_back(p.c_str());
  Subscriber* s = participant_->create_subscriber(qos);
  if (s == nullptr) throw DdsError("cannot create a subscriber in the partitions " + key);
  partition_subscribers_[key] = s;
  return s;
}

// Why an entity could not be created, for the message (under DDS Security the likely reason).
std::string DdsNode::WhyNoEntity(const std::string& source) const {
  return secure() ? " (the permissions of identity " + config_.identity +
                        " do not grant it? see the Fast DDS error above)"
                  : " with the QoS of the " + source +
                        " (inconsistent limits? see the Fast DDS error above)";
}

DataWriter* DdsNode::CreateWriter(eprosima::fastdds::dds::Topic* topic, const DataWriterQos& qos,
                                  DataWriterListener* listener, const std::string& partition) {
  const ResolvedQos q = QosOf(topic->get_name(), &qos, nullptr);
  DataWriter* w = PublisherIn(partition)->create_datawriter(topic, q.writer, listener);
  if (w == nullptr) {
    throw DdsError("cannot create a writer on " + topic->get_name() +
                   (partition.empty() ? "" : " in the partition " + partition) +
                   WhyNoEntity(q.writer_source));
  }
  return w;
}

DataReader* DdsNode::CreateReader(TopicDescription* topic, const DataReaderQos& qos,
                                  DataReaderListener* listener,
                                  const std::vector<std::string>& partitions) {
  const ResolvedQos q = QosOf(topic->get_name(), nullptr, &qos);
  DataReader* r = SubscriberIn(partitions)->create_datareader(topic, q.reader, listener);
  if (r == nullptr) {
    throw DdsError("cannot create a reader on " + topic->get_name() +
                   (partitions.empty() ? "" : " in the partitions " + Joined(partitions)) +
                   WhyNoEntity(q.reader_source));
  }
  return r;
}

}  // namespace fdi::services
