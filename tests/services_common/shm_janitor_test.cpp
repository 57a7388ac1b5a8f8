// RemoveZombieShmFiles (services/common/shm_janitor.hpp): the shared-memory segments of dead
// participants are removed with their lock files; their ports too, unless a live process still
// maps one (it writes to it: a participant re-created on that port number would not hear it;
//). Live files and every other file are left alone.
#include "fdi/services/shm_janitor.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <vector>

namespace fdi::services {
namespace {

namespace fs = std::filesystem;

void Touch(const fs::path& p) { std::ofstream(p) << "x"; }

TEST(ShmJanitor, RemovesDeadSegmentsAndTheDeadPortsNoLiveProcessMaps) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("shm_janitor_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A dead participant's port 7411 and segment; a live one's port 7412 (its lock held here);
  // files of other programs.
  for (const char* f : {"fastrtps_port7411", "fastrtps_port7411_el", "sem.fastrtps_port7411_mutex",
                        "fastrtps_0123456789abcdef", "fastrtps_0123456789abcdef_el",
                        "fastrtps_port7412", "fastrtps_port7412_el", "sem.fastrtps_port7412_mutex",
                        "other_el", "fastrtps_port7411.bak"}) {
    Touch(dir / f);
  }
  const int live = ::open((dir / "fastrtps_port7412_el").c_str(), O_RDONLY);
  ASSERT_GE(live, 0);
  ASSERT_EQ(::flock(live, LOCK_EX | LOCK_NB), 0);

  // A live process (this one) maps the dead port 7411, as a writer that wrote to it does.
  const int port_fd = ::open((dir / "fastrtps_port7411").c_str(), O_RDONLY);
  ASSERT_GE(port_fd, 0);
  void* mapped = ::mmap(nullptr, 1, PROT_READ, MAP_SHARED, port_fd, 0);
  ASSERT_NE(mapped, MAP_FAILED);
  const ShmCleanup c = RemoveZombieShmFiles(dir.string());
  EXPECT_EQ(c.ports, 0);
  EXPECT_EQ(c.segments, 1);
  EXPECT_EQ(c.in_use, 1);
  EXPECT_EQ(c.dead_ports_kept, std::vector<int>{7411});
  for (const char* gone : {"fastrtps_0123456789abcdef", "fastrtps_0123456789abcdef_el"}) {
    EXPECT_FALSE(fs::exists(dir / gone)) << gone;
  }
  for (const char* kept :
       {"fastrtps_port7411", "fastrtps_port7411_el", "sem.fastrtps_port7411_mutex",
        "fastrtps_port7412", "fastrtps_port7412_el", "sem.fastrtps_port7412_mutex", "other_el",
        "fastrtps_port7411.bak"}) {
    EXPECT_TRUE(fs::exists(dir / kept)) << kept;
  }
  // Unmapped, the dead port goes; once its owner is gone, the live one is dead and goes too.
  ::munmap(mapped, 1);
  ::close(port_fd);
  EXPECT_EQ(RemoveZombieShmFiles(dir.string()).ports, 1);
  EXPECT_FALSE(fs::exists(dir / "fastrtps_port7411_el"));
  EXPECT_FALSE(fs::exists(dir / "sem.fastrtps_port7411_mutex"));
  EXPECT_TRUE(fs::exists(dir / "fastrtps_port7412"));
  ::close(live);
  const ShmCleanup after = RemoveZombieShmFiles(dir.string());
  EXPECT_EQ(after.ports, 1);
  EXPECT_TRUE(after.dead_ports_kept.empty());
  EXPECT_FALSE(fs::exists(dir / "fastrtps_port7412"));
  EXPECT_TRUE(fs::exists(dir / "other_el"));
  // A folder that is not there: nothing to do.
  const ShmCleanup none = RemoveZombieShmFiles((dir / "absent").string());
  EXPECT_EQ(none.ports + none.segments + none.in_use, 0);
  fs::remove_all(dir);
}

TEST(ShmJanitor, TellsTheDomainOfAPort) {
  EXPECT_TRUE(PortOfDomain(7410, 0));
  EXPECT_TRUE(PortOfDomain(7649, 0));
  EXPECT_FALSE(PortOfDomain(7650, 0));
  EXPECT_TRUE(PortOfDomain(45660, 153));  // 7400 + 250 · 153 + 10
  EXPECT_FALSE(PortOfDomain(45660, 152));
}

}  // namespace
}  // namespace fdi::services
