// The per-host profiles that fdi_site writes, read back by Fast DDS itself: UDPv4 only on the
// host's address, and the discovery the inventory asks for (multicast, initial peers at every
// host, or CLIENT of the site's server with Fast DDS's own prefix for the server id).
#include "site_profile.hpp"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <memory>
#include <sstream>
#include <string>

#include "site_inventory.hpp"

namespace fdi::site {
namespace {

using namespace eprosima::fastdds::dds;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;
using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
using eprosima::fastrtps::rtps::IPLocator;

int ThreeVehicles(const std::string&) { return 3; }

std::string SiteText(const std::string& discovery, const std::string& first_address = "10.0.0.1",
                     const std::string& second_address = "10.0.0.2") {
  return "site: t\ndiscovery:\n" + discovery +
         "run:\n  scenario: ../scenarios/paper_c.yaml\n"
         "hosts:\n"
         "  - name: rsu\n    address: " +
         first_address + "\n    roles: [monitor, console" +
         (discovery.find("mode: server") != std::string::npos ? ", discovery_server" : "") +
         "]\n"
         "  - name: cars\n    address: " +
         second_address + "\n    roles: [{agent: [0, 1, 2]}]\n";
}

SiteInventory Parse(const std::string& text) {
  return ParseSiteInventory(text, "t.yaml", std::string(FDI_SOURCE_DIR) + "/deploy/sites",
                            &ThreeVehicles);
}

// Loads the XML of `host` under a profile name of its own (the factory is process-wide and
// keeps every profile it loaded) and returns the participant QoS Fast DDS makes of it.
DomainParticipantQos LoadQos(const SiteInventory& site, const std::string& host) {
  static int counter = 0;
  const std::string name = "site_test_" + std::to_string(++counter);
  const std::string xml = ParticipantProfileXml(site, site.host(host), name);
  auto* factory = DomainParticipantFactory::get_instance();
  EXPECT_EQ(factory->load_XML_profiles_string(xml.c_str(), xml.size()), ReturnCode_t::RETCODE_OK)
      << xml;
  DomainParticipantQos qos;
  EXPECT_EQ(factory->get_participant_qos_from_profile(name, qos), ReturnCode_t::RETCODE_OK);
  return qos;
}

// The only transport is UDPv4 restricted to `address`.
void ExpectUdpOnlyOn(const DomainParticipantQos& qos, const std::string& address) {
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  ASSERT_EQ(qos.transport().user_transports.size(), 1u);
  auto udp =
      std::dynamic_pointer_cast<UDPv4TransportDescriptor>(qos.transport().user_transports[0]);
  ASSERT_NE(udp, nullptr);
  EXPECT_EQ(udp->interfaceWhiteList, std::vector<std::string>{address});
}

TEST(SiteProfile, MulticastIsSimpleDiscoveryOverUdp) {
  const SiteInventory site = Parse(SiteText("  mode: multicast\n"));
  const DomainParticipantQos qos = LoadQos(site, "cars");
  ExpectUdpOnlyOn(qos, "10.0.0.2");
  const auto& builtin = qos.wire_protocol().builtin;
  EXPECT_EQ(builtin.discovery_config.discoveryProtocol, DiscoveryProtocol_t::SIMPLE);
  EXPECT_TRUE(builtin.initialPeersList.empty());
  EXPECT_EQ(builtin.discovery_config.leaseDuration.seconds, 10);
}

TEST(SiteProfile, UnicastPeersAreEveryHost) {
  const SiteInventory site = Parse(SiteText("  mode: unicast\n"));
  const DomainParticipantQos qos = LoadQos(site, "rsu");
  ExpectUdpOnlyOn(qos, "10.0.0.1");
  const auto& builtin = qos.wire_protocol().builtin;
  EXPECT_EQ(builtin.discovery_config.discoveryProtocol, DiscoveryProtocol_t::SIMPLE);
  std::vector<std::string> peers;
  for (const auto& locator : builtin.initialPeersList)
    peers.push_back(IPLocator::ip_to_string(locator));
  EXPECT_EQ(peers, (std::vector<std::string>{"10.0.0.1", "10.0.0.2"}));
  // The host with the most participants (cars: 3 agents) plus the spare ones.
  EXPECT_EQ(qos.transport().user_transports[0]->max_initial_peers_range(), 3u + 4u);
}

TEST(SiteProfile, ServerModeMakesClientsOfTheServer) {
  const SiteInventory site =
      Parse(SiteText("  mode: server\n  server: {host: rsu, port: 11900, id: 3}\n"));
  const DomainParticipantQos qos = LoadQos(site, "cars");
  ExpectUdpOnlyOn(qos, "10.0.0.2");
  const auto& discovery = qos.wire_protocol().builtin.discovery_config;
  EXPECT_EQ(discovery.discoveryProtocol, DiscoveryProtocol_t::CLIENT);
  ASSERT_EQ(discovery.m_DiscoveryServers.size(), 1u);
  const auto& server = discovery.m_DiscoveryServers.front();
  eprosima::fastrtps::rtps::GuidPrefix_t expected;
  ASSERT_TRUE(eprosima::fastdds::rtps::get_server_client_default_guidPrefix(3, expected));
  EXPECT_EQ(server.guidPrefix, expected);
  ASSERT_EQ(server.metatrafficUnicastLocatorList.size(), 1u);
  const auto& locator = *server.metatrafficUnicastLocatorList.begin();
  EXPECT_EQ(IPLocator::ip_to_string(locator), "10.0.0.1");
  EXPECT_EQ(locator.port, 11900u);
}

TEST(SiteProfile, ServerPrefixIsFastDdsDefaultForEveryId) {
  for (int id : {0, 1, 10, 255}) {
    eprosima::fastrtps::rtps::GuidPrefix_t expected;
    ASSERT_TRUE(eprosima::fastdds::rtps::get_server_client_default_guidPrefix(id, expected));
    std::ostringstream os;
    os << expected;
    EXPECT_EQ(DiscoveryServerPrefix(id), os.str()) << id;
  }
}

TEST(SiteProfile, ServerCommandAndProcessOrder) {
  const SiteInventory site =
      Parse(SiteText("  mode: server\n  server: {host: rsu, port: 11900, id: 3}\n"));
  EXPECT_EQ(DiscoveryServerCommand(site),
            (std::vector<std::string>{"fast-discovery-server", "-i", "3", "-l", "10.0.0.1", "-p",
                                      "11900"}));
  EXPECT_EQ(
      HostProcesses(site, site.host("rsu")),
      (std::vector<std::string>{"discovery_server fast-discovery-server -i 3 -l 10.0.0.1 -p 11900",
                                "console", "monitor"}));
  EXPECT_EQ(HostProcesses(site, site.host("cars")),
            (std::vector<std::string>{"agent 0", "agent 1", "agent 2"}));
}

// Fast DDS creates a participant from a generated profile (the loopback stands for the hosts).
TEST(SiteProfile, FastDdsCreatesAParticipantFromIt) {
  const SiteInventory site = Parse(SiteText("  mode: unicast\n", "127.0.0.1", "127.0.0.2"));
  DomainParticipantQos qos = LoadQos(site, "rsu");
  auto* factory = DomainParticipantFactory::get_instance();
  DomainParticipant* participant = factory->create_participant(231, qos);
  ASSERT_NE(participant, nullptr);
  EXPECT_EQ(factory->delete_participant(participant), ReturnCode_t::RETCODE_OK);
}

}  // namespace
}  // namespace fdi::site
