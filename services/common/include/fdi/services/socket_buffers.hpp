#pragma once

#include <cstdint>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <optional>
#include <string>

namespace fdi::services {

/// The UDP socket buffers the services ask for (communication alarms under CPU
/// load). With the kernel's default receive buffer (net.core.rmem_default, 208 KiB on Linux:
/// a few hundred small datagrams, under 0.1 s of the 4000/s of samples and truth a monitor of
/// 20 vehicles receives) a process starved of CPU for a moment drops
/// datagrams; each writer's reliable stream then waits for its repair (in order, head of line),
/// one vehicle falls 0.3 s behind the others and is called silent, and the repairs add load
/// until the stream collapses. Measured (docs/ROBUSTNESS.md, "CPU overload"): 20 agents at
/// 100 Hz beside 16 busy loops on 2 cores, 40 s — the kernel's buffers: 77–207 communication
/// alarms and 97 k–385 k datagrams dropped in 7 of 8 runs; 4 MiB: 0 and 0 in 7 of 7.
inline constexpr std::uint32_t kDefaultSocketBufferBytes = 4u << 20;
/// The smallest buffer that holds one datagram of Fast DDS (its maxMessageSize, 65500 bytes).
inline constexpr std::uint32_t kMinSocketBufferBytes = 65536;

/// Sets `bytes` as the receive and send buffer of every UDP transport of `qos` that leaves
/// them to the system (0): the UDPv4 one DdsNode adds in place of the built-ins, and those of
/// an XML profile (a size the profile sets is kept). Shared memory has no socket buffers.
/// `bytes` 0: nothing is changed (the kernel's defaults). Returns how many transports it set.
int ApplySocketBuffers(std::uint32_t bytes, eprosima::fastdds::dds::DomainParticipantQos* qos);

/// The kernel's cap on a socket buffer that a process asks for (net.core.rmem_max for
/// receive, wmem_max for send), read from `proc_sys_net_core` (/proc/sys/net/core); none where
/// it cannot be read (not Linux, a container without it).
struct SocketBufferCaps {
  std::optional<std::uint64_t> receive, send;
};
SocketBufferCaps ReadSocketBufferCaps(const std::string& proc_sys_net_core = "/proc/sys/net/core");

/// The warning for buffers of `bytes` that the caps cut short ("" when they do not): what the
/// kernel gives instead, what that costs, and the sysctl that lifts it.
std::string SocketBufferCapWarning(std::uint32_t bytes, const SocketBufferCaps& caps);

}  // namespace fdi::services
