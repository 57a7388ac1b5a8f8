#pragma once

#include <string>
#include <vector>

namespace fdi::services {

/// What RemoveZombieShmFiles found in the shared-memory folder.
struct ShmCleanup {
  int ports = 0;     ///< dead fastrtps_port<N> files (with their lock and mutex) removed
  int segments = 0;  ///< dead fastrtps_<16 characters> segments (with their lock) removed
  int in_use = 0;    ///< ports and segments a live process holds: left alone
  /// Dead ports left in place because a live process still maps them (it writes to them): a
  /// participant on one of these port numbers would not hear that process.
  std::vector<int> dead_ports_kept;
};

/// Removes what Fast DDS 2.9 participants that died (SIGKILL, SIGABRT) left in shared memory:
/// each port and segment has a lock file (`_el`, `_sl`) that its owner holds with flock() while
/// it lives; one that can be locked belongs to a process that died (as `fastdds shm clean`
/// tells). Dead segments are removed. A dead port is removed unless a live process still maps
/// it: Fast DDS 2.9 caches a port it opened by number, so a process that wrote to the dead
/// participant keeps writing to that memory until it happens to regenerate the port, and a
/// participant that re-created the port on the same number would not hear it (a
/// shared-memory reader killed and started again heard under 300 of ≈ 900 samples in 7 of 10
/// cycles while the janitor removed every dead port). Every service calls it before it creates
/// its participant. `dir`: /dev/shm unless a test gives another.
ShmCleanup RemoveZombieShmFiles(const std::string& dir = "/dev/shm");

/// Fast DDS's port numbers of a domain (RTPS 2.x well-known ports, PB 7400, DG 250):
/// [7400 + 250·domain, 7400 + 250·(domain + 1)).
bool PortOfDomain(int port, int domain);

}  // namespace fdi::services
