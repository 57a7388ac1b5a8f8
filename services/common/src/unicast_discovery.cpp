#include "fdi/services/unicast_discovery.hpp"

#include <arpa/inet.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <algorithm>
#include <cstdint>
#include <memory>

#include "fdi/common/error.hpp"

namespace fdi::services {

using eprosima::fastdds::rtps::SharedMemTransportDescriptor;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;
using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

namespace {

// Whether the participant has a shared-memory transport beside UDP (two unicast sockets).
bool HasSharedMemory(const eprosima::fastdds::dds::DomainParticipantQos& qos) {
  if (qos.transport().use_builtin_transports) return true;  // built-in: UDPv4 and shared memory
  for (const auto& t : qos.transport().user_transports) {
    if (std::dynamic_pointer_cast<SharedMemTransportDescriptor>(t) != nullptr) return true;
  }
  return false;
}

}  // namespace

std::string MulticastDiscoveryHazard(const eprosima::fastdds::dds::DomainParticipantQos& qos) {
  const auto& builtin = qos.wire_protocol().builtin;
  if (builtin.discovery_config.discoveryProtocol == DiscoveryProtocol_t::SIMPLE) {
    bool multicast = builtin.initialPeersList.empty();  // Fast DDS then announces to 239.255.0.1
    for (const Locator_t& l : builtin.initialPeersList) {
      multicast = multicast || IPLocator::isMulticast(l);
    }
    if (multicast) {
      return "its discovery announces to the multicast group (no unicast initial peers: give "
             "--peers ADDRESS,... or a profile with an initialPeersList)";
    }
  }
  if (HasSharedMemory(qos)) {
    return "shared memory beside UDPv4 gives it two unicast sockets (drop --shared-memory)";
  }
  return "";
}

void SetUnicastPeers(const std::vector<std::string>& addresses,
                     eprosima::fastdds::dds::DomainParticipantQos* qos) {
  eprosima::fastrtps::rtps::LocatorList_t peers;
  for (const std::string& a : addresses) {
    in_addr parsed{};
    if (a.empty()) throw InvalidArgument("--peers: an empty address in the list");
    if (inet_pton(AF_INET, a.c_str(), &parsed) != 1) {
      throw InvalidArgument("--peers: '" + a + "' is not an IPv4 address (dotted, e.g. 10.0.0.2)");
    }
    Locator_t l;
    l.kind = LOCATOR_KIND_UDPv4;
    IPLocator::setIPv4(l, a);
    if (IPLocator::isMulticast(l)) {
      throw InvalidArgument("--peers: " + a + " is a multicast address (give hosts' addresses)");
    }
    l.port = 0;  // every participant port of the domain, up to the transport's range
    peers.push_back(l);
  }
  qos->wire_protocol().builtin.initialPeersList = peers;
  auto& transport = qos->transport();
  if (transport.use_builtin_transports) {
    transport.use_builtin_transports = false;
    transport.user_transports.push_back(std::make_shared<SharedMemTransportDescriptor>());
    transport.user_transports.push_back(std::make_shared<UDPv4TransportDescriptor>());
  }
  for (const auto& t : transport.user_transports) {
    if (auto udp = std::dynamic_pointer_cast<UDPv4TransportDescriptor>(t); udp != nullptr) {
      udp->maxInitialPeersRange = std::max<std::uint32_t>(udp->maxInitialPeersRange, kPeersRange);
    }
  }
}

}  // namespace fdi::services
