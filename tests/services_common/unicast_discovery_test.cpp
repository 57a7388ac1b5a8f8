#include "fdi/services/unicast_discovery.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <memory>
#include <string>

#include "fdi/common/error.hpp"
#include "fdi/services/dds_node.hpp"

namespace fdi::services {
namespace {

using eprosima::fastdds::dds::DomainParticipantFactory;
using eprosima::fastdds::dds::DomainParticipantQos;
using eprosima::fastdds::rtps::SharedMemTransportDescriptor;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;
using eprosima::fastrtps::rtps::IPLocator;

// A participant profile of the shipped profiles file, as DdsNode reads it.
DomainParticipantQos ShippedProfile(const std::string& name) {
  auto* factory = DomainParticipantFactory::get_instance();
  EXPECT_EQ(factory->load_XML_profiles_file(DefaultProfilesFile()),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  DomainParticipantQos qos;
  EXPECT_EQ(factory->get_participant_qos_from_profile(name, qos),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      << name;
  return qos;
}

// What DdsNode does without --shared-memory: UDPv4 alone instead of the built-in transports.
void UdpAlone(DomainParticipantQos* qos) {
  if (!qos->transport().use_builtin_transports) return;
  qos->transport().use_builtin_transports = false;
  qos->transport().user_transports.push_back(std::make_shared<UDPv4TransportDescriptor>());
}

TEST(MulticastDiscoveryHazard, MulticastProfilesAreExposedUnicastOnesAreNot) {
  DomainParticipantQos def = ShippedProfile("default");
  UdpAlone(&def);
  EXPECT_NE(MulticastDiscoveryHazard(def).find("multicast group"), std::string::npos);
  EXPECT_NE(MulticastDiscoveryHazard(ShippedProfile("udp_only")).find("multicast group"),
            std::string::npos);
  // 127.0.0.1 as the one initial peer, UDPv4 alone: one socket for discovery.
  EXPECT_EQ(MulticastDiscoveryHazard(ShippedProfile("udp_loopback")), "");
  // A client talks to its server alone.
  DomainParticipantQos client = ShippedProfile("discovery_client");
  UdpAlone(&client);
  EXPECT_EQ(MulticastDiscoveryHazard(client), "");
}

TEST(MulticastDiscoveryHazard, AMulticastInitialPeerIsMulticastDiscovery) {
  DomainParticipantQos qos = ShippedProfile("udp_loopback");
  eprosima::fastrtps::rtps::Locator_t group;
  group.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(group, "239.255.0.1");
  qos.wire_protocol().builtin.initialPeersList.push_back(group);
  EXPECT_NE(MulticastDiscoveryHazard(qos).find("multicast group"), std::string::npos);
}

TEST(SetUnicastPeers, ReplacesTheMulticastAnnouncementsAndWidensTheRange) {
  DomainParticipantQos qos = ShippedProfile("default");
  UdpAlone(&qos);
  SetUnicastPeers({"127.0.0.1", "10.213.4.11"}, &qos);
  const auto& peers = qos.wire_protocol().builtin.initialPeersList;
  ASSERT_EQ(peers.size(), 2u);
  EXPECT_EQ(IPLocator::toIPv4string(*peers.begin()), "127.0.0.1");
  EXPECT_EQ(peers.begin()->port, 0u);  // every participant port of the domain
  ASSERT_EQ(qos.transport().user_transports.size(), 1u);
  auto udp =
      std::dynamic_pointer_cast<UDPv4TransportDescriptor>(qos.transport().user_transports[0]);
  ASSERT_NE(udp, nullptr);
  EXPECT_EQ(udp->maxInitialPeersRange, static_cast<std::uint32_t>(kPeersRange));
  EXPECT_EQ(MulticastDiscoveryHazard(qos), "");
}

TEST(SetUnicastPeers, SharedMemoryStaysAndIsStillAHazard) {
  // --shared-memory --peers: the built-in transports become shared memory and UDPv4 of the
  // wider range; shared memory is a second unicast socket.
  DomainParticipantQos qos = ShippedProfile("default");
  SetUnicastPeers({"127.0.0.1"}, &qos);
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  int shm = 0, udp = 0;
  for (const auto& t : qos.transport().user_transports) {
    shm += std::dynamic_pointer_cast<SharedMemTransportDescriptor>(t) != nullptr;
    if (auto u = std::dynamic_pointer_cast<UDPv4TransportDescriptor>(t)) {
      ++udp;
      EXPECT_EQ(u->maxInitialPeersRange, static_cast<std::uint32_t>(kPeersRange));
    }
  }
  EXPECT_EQ(shm, 1);
  EXPECT_EQ(udp, 1);
  EXPECT_NE(MulticastDiscoveryHazard(qos).find("shared memory"), std::string::npos);
}

TEST(SetUnicastPeers, RefusesWhatIsNotAHostAddress) {
  for (const char* bad : {"300.1.1.1", "rsu.local", "10.0.0", "::1"}) {
    DomainParticipantQos qos = ShippedProfile("udp_only");
    try {
      SetUnicastPeers({"127.0.0.1", bad}, &qos);
      ADD_FAILURE() << bad << " was taken";
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + bad + "' is not an IPv4 address"),
                std::string::npos)
          << e.what();
    }
  }
  DomainParticipantQos qos = ShippedProfile("udp_only");
  EXPECT_THROW(SetUnicastPeers({"239.255.0.1"}, &qos), InvalidArgument);
  EXPECT_THROW(SetUnicastPeers({""}, &qos), InvalidArgument);
  // Nothing was changed by a refused list.
  EXPECT_TRUE(qos.wire_protocol().builtin.initialPeersList.empty());
}

}  // namespace
}  // namespace fdi::services
