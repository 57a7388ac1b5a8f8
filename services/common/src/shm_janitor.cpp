#include "fdi/services/shm_janitor.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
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

// Whether a process maps the file (a line of its /proc/PID/maps names it). A process whose maps
// cannot be read belongs to another user, who cannot write to this user's ports.
bool Mapped(const std::string& path) {
  std::error_code ec;
  std::string line;
  for (const auto& entry : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string pid = entry.path().filename().string();
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream maps(entry.path() / "maps");
    while (std::getline(maps, line)) {
      if (line.size() >= path.size() &&
          line.compare(line.size() - path.size(), path.size(), path) == 0) {
        return true;
      }
    }
  }
  return false;
}

void Remove(const std::filesystem::path& p) {
  std::error_code ignored;
  std::filesystem::remove(p, ignored);
}

}  // namespace

ShmCleanup RemoveZombieShmFiles(const std::string& dir) {
  // The names of Fast DDS 2.9's SharedMemGlobal (as its tool `fastdds shm clean` matches them).
  static const std::regex kPortLock("fastrtps_port([0-9]{1,5})_(el|sl)");
  static const std::regex kSegmentLock("fastrtps_[0-9a-z]{16}_el");
  ShmCleanup out;
  std::error_code ec;
  struct Dead {
    std::filesystem::path lock;
    int port = -1;  // -1: a segment
  };
  std::vector<Dead> dead;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    std::smatch m;
    const bool port = std::regex_match(name, m, kPortLock);
    if (!port && !std::regex_match(name, kSegmentLock)) continue;
    if (Held(entry.path().string())) {
      ++out.in_use;
      continue;
    }
    dead.push_back({entry.path(), port ? std::stoi(m[1].str()) : -1});
  }
  for (const Dead& d : dead) {
    const std::string name = d.lock.filename().string();
    const std::string owner = name.substr(0, name.size() - 3);  // without _el / _sl
    // A live process that still maps a dead port writes to it: kept, and said.
    if (d.port >= 0 && Mapped((d.lock.parent_path() / owner).string())) {
      out.dead_ports_kept.push_back(d.port);
      continue;
    }
    Remove(d.lock.parent_path() / owner);
    Remove(d.lock);
    if (d.port >= 0) {
      Remove(d.lock.parent_path() / ("sem." + owner + "_mutex"));
      ++out.ports;
    } else {
      ++out.segments;
    }
  }
  return out;
}

bool PortOfDomain(int port, int domain) {
  const int base = 7400 + 250 * domain;
  return port >= base && port < base + 250;
}

}  // namespace fdi::services
