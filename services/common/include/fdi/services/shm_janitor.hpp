#pragma once

#include <string>

namespace fdi::services {

/// What RemoveZombieShmFiles found in the shared-memory folder.
struct ShmCleanup {
  int ports = 0;     ///< fastrtps_port<N> files (with their lock and mutex) removed
  int segments = 0;  ///< fastrtps_<16 characters> segments (with their lock) removed
  int in_use = 0;    ///< ports and segments a live process holds: left alone
};

/// Removes the Fast DDS 2.9 shared-memory ports and segments that no live process holds, as
/// `fastdds shm clean` does: each has a lock file (`_el`, `_sl`) that its owner holds with
/// flock() while it lives; one that can be locked belongs to a process that died. A participant
/// killed hard (SIGKILL, SIGABRT) leaves them behind, and a participant started later on the same
/// port numbers could stay deaf: issue #13 saw every console restarted after `kill -9` on the
/// default profile hear nothing in 1 run of 3. Every service calls it before it creates its
/// participant. `dir`: /dev/shm unless a test gives another.
ShmCleanup RemoveZombieShmFiles(const std::string& dir = "/dev/shm");

}  // namespace fdi::services
