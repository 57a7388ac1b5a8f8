#include "fdi/services/socket_buffers.hpp"

#include <fastdds/rtps/transport/UDPTransportDescriptor.h>
#include <spdlog/fmt/fmt.h>

#include <fstream>
#include <memory>

namespace fdi::services {

int ApplySocketBuffers(std::uint32_t bytes, eprosima::fastdds::dds::DomainParticipantQos* qos) {
  if (bytes == 0) return 0;
  int set = 0;
  for (const auto& t : qos->transport().user_transports) {
    auto* udp = dynamic_cast<eprosima::fastdds::rtps::UDPTransportDescriptor*>(t.get());
    if (udp == nullptr) continue;
    bool changed = false;
    if (udp->receiveBufferSize == 0) {
      udp->receiveBufferSize = bytes;
      changed = true;
    }
    if (udp->sendBufferSize == 0) {
      udp->sendBufferSize = bytes;
      changed = true;
    }
    if (changed) ++set;
  }
  return set;
}

namespace {
std::optional<std::uint64_t> ReadNumber(const std::string& path) {
  std::ifstream in(path);
  std::uint64_t v = 0;
  if (in >> v) return v;
  return std::nullopt;
}
}  // namespace

SocketBufferCaps ReadSocketBufferCaps(const std::string& proc_sys_net_core) {
  return {ReadNumber(proc_sys_net_core + "/rmem_max"), ReadNumber(proc_sys_net_core + "/wmem_max")};
}

std::string SocketBufferCapWarning(std::uint32_t bytes, const SocketBufferCaps& caps) {
  if (bytes == 0) return "";
  std::string cut;
  const auto add = [&](const char* name, const std::optional<std::uint64_t>& cap) {
    if (cap && *cap < bytes) {
      cut += fmt::format("{}net.core.{} is {}", cut.empty() ? "" : ", ", name, *cap);
    }
  };
  add("rmem_max", caps.receive);
  add("wmem_max", caps.send);
  if (cut.empty()) return "";
  return fmt::format(
      "UDP socket buffers of {} bytes were asked for (--socket-buffer), but {}: the kernel "
      "gives no more. A process starved of CPU then drops datagrams sooner, and a vehicle's "
      "stream can stall long enough to be called silent (docs/ROBUSTNESS.md, \"CPU "
      "overload\"). Raise the caps: sysctl -w net.core.rmem_max={} net.core.wmem_max={} "
      "(deploy/setup.sh does, and keeps it in /etc/sysctl.d)",
      bytes, cut, bytes, bytes);
}

}  // namespace fdi::services
