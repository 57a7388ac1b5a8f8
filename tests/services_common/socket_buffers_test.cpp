// Socket buffers (communication alarms under CPU load): every UDP transport that
// leaves its buffers to the kernel gets the services' size (a profile's own size is kept, shared
// memory has none); a participant's UDP sockets really have it, up to the kernel's cap; a cap
// below the size asked for is said with the sysctl that lifts it.
#include "fdi/services/socket_buffers.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include "fdi/services/dds_node.hpp"

namespace fdi::services {
namespace {

using eprosima::fastdds::rtps::SharedMemTransportDescriptor;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;

TEST(SocketBuffers, EveryUdpTransportWithoutASizeOfItsOwnGetsTheServicesSize) {
  eprosima::fastdds::dds::DomainParticipantQos qos;
  auto bare = std::make_shared<UDPv4TransportDescriptor>();
  auto sized = std::make_shared<UDPv4TransportDescriptor>();
  sized->receiveBufferSize = 1 << 20;  // a profile's own choice
  auto shm = std::make_shared<SharedMemTransportDescriptor>();
  qos.transport().user_transports = {bare, sized, shm};
  EXPECT_EQ(ApplySocketBuffers(kDefaultSocketBufferBytes, &qos), 2);
  EXPECT_EQ(bare->receiveBufferSize, kDefaultSocketBufferBytes);
  EXPECT_EQ(bare->sendBufferSize, kDefaultSocketBufferBytes);
  EXPECT_EQ(sized->receiveBufferSize, 1u << 20) << "a size the profile sets is kept";
  EXPECT_EQ(sized->sendBufferSize, kDefaultSocketBufferBytes);
  EXPECT_EQ(ApplySocketBuffers(kDefaultSocketBufferBytes, &qos), 0) << "nothing left to set";

  auto other = std::make_shared<UDPv4TransportDescriptor>();
  qos.transport().user_transports = {other};
  EXPECT_EQ(ApplySocketBuffers(0, &qos), 0);
  EXPECT_EQ(other->receiveBufferSize, 0u) << "0: the kernel's default";
}

TEST(SocketBuffers, TheKernelsCapsAreReadAndACapBelowTheSizeIsSaid) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("socket_buffers_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "rmem_max") << "212992\n";
  std::ofstream(dir / "wmem_max") << "8388608\n";
  const SocketBufferCaps caps = ReadSocketBufferCaps(dir.string());
  ASSERT_TRUE(caps.receive && caps.send);
  EXPECT_EQ(*caps.receive, 212992u);
  EXPECT_EQ(*caps.send, 8388608u);
  const std::string w = SocketBufferCapWarning(kDefaultSocketBufferBytes, caps);
  EXPECT_NE(w.find("net.core.rmem_max is 212992"), std::string::npos) << w;
  EXPECT_EQ(w.find("wmem_max is"), std::string::npos) << "the send cap is high enough: " << w;
  EXPECT_NE(w.find("sysctl -w net.core.rmem_max=4194304"), std::string::npos) << w;
  EXPECT_EQ(SocketBufferCapWarning(1 << 20, {std::uint64_t{1} << 22, std::uint64_t{1} << 22}), "");
  EXPECT_EQ(SocketBufferCapWarning(0, caps), "") << "the kernel's default asked for";
  std::filesystem::remove_all(dir);
  const SocketBufferCaps none = ReadSocketBufferCaps(dir.string());
  EXPECT_FALSE(none.receive.has_value());
  EXPECT_EQ(SocketBufferCapWarning(kDefaultSocketBufferBytes, none), "") << "unknown caps";
}

// The receive and send buffers (SO_RCVBUF, SO_SNDBUF) of this process's UDPv4 sockets.
struct Buffers {
  int receive = 0, send = 0;
  int port = 0;  // the local port
};
std::vector<Buffers> UdpSocketBuffers() {
  std::vector<Buffers> sockets;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/fd")) {
    const int fd = std::atoi(e.path().filename().c_str());
    int type = 0;
    socklen_t len = sizeof type;
    if (getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &len) != 0 || type != SOCK_DGRAM) continue;
    sockaddr_storage address{};
    len = sizeof address;
    if (getsockname(fd, reinterpret_cast<sockaddr*>(&address), &len) != 0 ||
        address.ss_family != AF_INET) {
      continue;  // not UDP over IPv4 (netlink, a Unix datagram socket)
    }
    Buffers b;
    b.port = ntohs(reinterpret_cast<const sockaddr_in*>(&address)->sin_port);
    if (b.port == 0) continue;  // never bound: it neither receives nor has sent
    len = sizeof b.receive;
    getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &b.receive, &len);
    len = sizeof b.send;
    getsockopt(fd, SOL_SOCKET, SO_SNDBUF, &b.send, &len);
    sockets.push_back(b);
  }
  return sockets;
}

// Fast DDS receives on sockets of their own (their receive buffer set) and sends on others
// (their send buffer set): each has the one it uses.
TEST(SocketBuffers, AParticipantsUdpSocketsGetTheSizeUpToTheKernelsCap) {
  const SocketBufferCaps caps = ReadSocketBufferCaps();
  if (!caps.receive || !caps.send) GTEST_SKIP() << "no /proc/sys/net/core/rmem_max, wmem_max";
  NodeConfig c;
  c.domain = 232;
  c.name = "socket_buffers_test";
  DdsNode node(c);
  // Linux reports twice what was set (its bookkeeping), the setting capped at the sysctl.
  // (Where the caps are the defaults', 208 KiB, every socket passes: nothing can be seen.)
  const auto twice_capped = [](std::uint64_t cap) {
    return static_cast<int>(2 * std::min<std::uint64_t>(kDefaultSocketBufferBytes, cap));
  };
  const int receive = twice_capped(*caps.receive), send = twice_capped(*caps.send);
  int receiving = 0;
  const std::vector<Buffers> sockets = UdpSocketBuffers();
  ASSERT_FALSE(sockets.empty()) << "the participant has no UDP socket";
  for (const Buffers& b : sockets) {
    if (b.receive >= receive) ++receiving;
    EXPECT_TRUE(b.receive >= receive || b.send >= send)
        << "UDP port " << b.port << " has the kernel's default buffers (receive " << b.receive
        << ", send " << b.send << " bytes; rmem_max " << *caps.receive << ", wmem_max "
        << *caps.send << ")";
  }
  EXPECT_GE(receiving, 2) << "a participant receives on at least a metatraffic and a user port";
}

}  // namespace
}  // namespace fdi::services
