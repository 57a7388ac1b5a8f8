#include "fdi/services/dds_node.hpp"

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fstream>
#include <mutex>
#include <set>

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

DdsNode::DdsNode(const NodeConfig& config) : config_(config) {
  if (config_.profiles_file.empty()) config_.profiles_file = DefaultProfilesFile();
  if (config_.domain < 0 || config_.domain > 232) {
    throw DdsError("domain " + std::to_string(config_.domain) + " is outside 0..232");
  }
  LoadProfiles(config_.profiles_file);
  auto* factory = DomainParticipantFactory::get_instance();
  DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(config_.profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("no participant profile '" + config_.profile + "' in " + config_.profiles_file);
  }
  qos.name(config_.name);
  participant_ = factory->create_participant(config_.domain, qos);
  if (participant_ == nullptr) {
    throw DdsError("cannot create a participant on domain " + std::to_string(config_.domain) +
                   " with profile " + config_.profile);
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

DataWriter* DdsNode::CreateWriter(eprosima::fastdds::dds::Topic* topic, const DataWriterQos& qos,
                                  DataWriterListener* listener) {
  DataWriter* w = publisher_->create_datawriter(topic, qos, listener);
  if (w == nullptr) throw DdsError("cannot create a writer on " + topic->get_name());
  return w;
}

DataReader* DdsNode::CreateReader(TopicDescription* topic, const DataReaderQos& qos,
                                  DataReaderListener* listener) {
  DataReader* r = subscriber_->create_datareader(topic, qos, listener);
  if (r == nullptr) throw DdsError("cannot create a reader on " + topic->get_name());
  return r;
}

}  // namespace fdi::services
