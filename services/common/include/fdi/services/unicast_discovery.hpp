#pragma once

#include <fastrtps/config.h>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <string>
#include <vector>

namespace fdi::services {

/// Fast DDS 2.9.0 and 2.9.1 (Debian 12's libfastrtps) share four temporary proxy records of the
/// SecurityManager between the receive threads without a lock (match_builtin_endpoints and
/// match_builtin_key_exchange_endpoints, SecurityManager.cpp; fixed upstream in 2.9.2 by
/// eProsima/Fast-DDS#3373). Two participants discovered, or authenticated, at the same moment on
/// two receive threads then race: a pair of participants can stay unauthenticated for good (a
/// vehicle its monitor never hears), or the process aborts on the assertion
/// `data.guid() != c_Guid_Unknown` of StatelessWriter::matched_reader_add. Discovery that reaches
/// a participant on one socket only (unicast announcements, UDPv4 alone) serialises both.
constexpr bool kFastDdsSecureDiscoveryRace =
#if FASTRTPS_VERSION_MAJOR == 2 && FASTRTPS_VERSION_MINOR == 9 && FASTRTPS_VERSION_MICRO < 2
    true;
#else
    false;
#endif

/// Why a secure participant of this QoS is exposed to the race above: its SIMPLE discovery
/// announces to a multicast group (no initial peers, or a multicast one), so announcements reach
/// it on the multicast and the unicast sockets; or shared memory beside UDPv4 gives it a second
/// unicast socket. Empty when its discovery arrives on one socket (unicast initial peers over
/// UDPv4 alone, or a discovery-server client).
std::string MulticastDiscoveryHazard(const eprosima::fastdds::dds::DomainParticipantQos& qos);

/// `--peers A,B,...`: the participant announces itself to these IPv4 addresses (on every
/// participant port of the domain: Fast DDS tries participant ids 0 .. maxInitialPeersRange − 1)
/// instead of the multicast group. Replaces the profile's initial peers. Every UDPv4 transport
/// gets a range of at least `kPeersRange` participants per host; Fast DDS's built-in transports
/// (range 4) become UDPv4 with that range and shared memory.
/// @throws fdi::InvalidArgument naming an entry that is not a dotted IPv4 address, a multicast
///         one, or a list with an empty entry.
void SetUnicastPeers(const std::vector<std::string>& addresses,
                     eprosima::fastdds::dds::DomainParticipantQos* qos);

/// Participants per host that `--peers` reaches on a transport made by the node.
constexpr int kPeersRange = 64;

}  // namespace fdi::services
