// libFuzzer target: the text of a Fast DDS XML profiles file, as every service loads the one
// named by --profiles / $FDI_PROFILES_FILE (services/common/src/dds_node.cpp, DdsNode): Fast
// DDS's DomainParticipantFactory::load_XML_profiles_file, the participant profile asked for
// (get_participant_qos_from_profile, for each shipped profile name), then the endpoint profile
// names read beside it with tinyxml2 (ReadEndpointProfiles) and the attributes of each
// (XMLProfileManager::fillPublisherAttributes / fillSubscriberAttributes: what
// get_datawriter_qos_from_profile / get_datareader_qos_from_profile, which CreateWriter /
// CreateReader ask, read before converting them; those need a participant). The input is given as
// an in-memory file; the profiles are forgotten after each input
// (XMLProfileManager::DeleteInstance), as each service process loads its file once. No participant
// is created (no sockets, no threads per input).
//
// Fast DDS refusing a file (RETCODE_ERROR: the service throws DdsError, exit status 1 with
// "cannot load the QoS profiles file") is a normal outcome; a crash, a sanitizer report or a
// hang in our code or Fast DDS's are findings. Fast DDS and tinyxml2 are Debian's builds, not
// instrumented: their crashes are caught, not their coverage.
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <cstddef>
#include <cstdint>
#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <string>

#include "fdi/services/dds_node.hpp"
#include "fuzz_support.hpp"

namespace {
using namespace eprosima::fastdds::dds;
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // Fast DDS logs every refusal; the fuzzer's output stays readable without them.
  Log::SetVerbosity(Log::Kind::Error);
  Log::ClearConsumers();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fdi::fuzz::MemoryFile file(data, size);
  if (!file.ok()) return 0;
  DomainParticipantFactory* factory = DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(file.path()) == ReturnCode_t::RETCODE_OK) {
    for (const char* name : {"default", "udp_only", "udp_loopback", "discovery_client"}) {
      DomainParticipantQos qos;
      (void)factory->get_participant_qos_from_profile(name, qos);
    }
    const fdi::services::EndpointProfiles names = fdi::services::ReadEndpointProfiles(file.path());
    for (const std::string& name : names.writers) {
      eprosima::fastrtps::PublisherAttributes attributes;
      (void)eprosima::fastrtps::xmlparser::XMLProfileManager::fillPublisherAttributes(name,
                                                                                      attributes);
    }
    for (const std::string& name : names.readers) {
      eprosima::fastrtps::SubscriberAttributes attributes;
      (void)eprosima::fastrtps::xmlparser::XMLProfileManager::fillSubscriberAttributes(name,
                                                                                       attributes);
    }
  }
  eprosima::fastrtps::xmlparser::XMLProfileManager::DeleteInstance();
  return 0;
}
