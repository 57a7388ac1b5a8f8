#include "fdi/services/shm_janitor.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <regex>
#include <system_error>
#include <vector>

namespace fdi::services {
namespace {

// Whether a live process holds the lock file: flock(LOCK_EX | LOCK_NB) fails then. A file that
// cannot be opened counts as held (nothing is removed on doubt).
bool Held(const std::string& lock_file) {
  const int fd = ::open(lock_file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return true;
  const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  ::close(fd);  // releases the lock if it was taken
  return held;
}

void Remove(const std::filesystem::path& p) {
  std::error_code ignored;
  std::filesystem::remove(p, ignored);
}

}  // namespace

ShmCleanup RemoveZombieShmFiles(const std::string& dir) {
  // The names of Fast DDS 2.9's SharedMemGlobal (as its tool `fastdds shm clean` matches them).
  static const std::regex kPortLock("fastrtps_port[0-9]{1,5}_(el|sl)");
  static const std::regex kSegmentLock("fastrtps_[0-9a-z]{16}_el");
  ShmCleanup out;
  std::error_code ec;
  std::vector<std::filesystem::path> locks;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    locks.push_back(entry.path());
  }
  for (const std::filesystem::path& lock : locks) {
    const std::string name = lock.filename().string();
    const bool port = std::regex_match(name, kPortLock);
    if (!port && !std::regex_match(name, kSegmentLock)) continue;
    if (Held(lock.string())) {
      ++out.in_use;
      continue;
    }
    const std::string owner = name.substr(0, name.size() - 3);  // without _el / _sl
    Remove(lock.parent_path() / owner);
    Remove(lock);
    if (port) {
      Remove(lock.parent_path() / ("sem." + owner + "_mutex"));
      ++out.ports;
    } else {
      ++out.segments;
    }
  }
  return out;
}

}  // namespace fdi::services
