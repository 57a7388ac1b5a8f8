// RemoveZombieShmFiles (services/common/shm_janitor.hpp): the shared-memory ports and segments
// of dead participants are removed with their lock and mutex files; those whose lock a live
// process holds, and every other file, are left alone.
#include "fdi/services/shm_janitor.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace fdi::services {
namespace {

namespace fs = std::filesystem;

void Touch(const fs::path& p) { std::ofstream(p) << "x"; }

TEST(ShmJanitor, RemovesWhatNoLiveProcessHoldsAndNothingElse) {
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

  const ShmCleanup c = RemoveZombieShmFiles(dir.string());
  EXPECT_EQ(c.ports, 1);
  EXPECT_EQ(c.segments, 1);
  EXPECT_EQ(c.in_use, 1);
  for (const char* gone :
       {"fastrtps_port7411", "fastrtps_port7411_el", "sem.fastrtps_port7411_mutex",
        "fastrtps_0123456789abcdef", "fastrtps_0123456789abcdef_el"}) {
    EXPECT_FALSE(fs::exists(dir / gone)) << gone;
  }
  for (const char* kept : {"fastrtps_port7412", "fastrtps_port7412_el",
                           "sem.fastrtps_port7412_mutex", "other_el", "fastrtps_port7411.bak"}) {
    EXPECT_TRUE(fs::exists(dir / kept)) << kept;
  }
  // Once its owner is gone, the live port is a zombie too.
  ::close(live);
  EXPECT_EQ(RemoveZombieShmFiles(dir.string()).ports, 1);
  EXPECT_FALSE(fs::exists(dir / "fastrtps_port7412"));
  // A folder that is not there: nothing to do.
  const ShmCleanup none = RemoveZombieShmFiles((dir / "absent").string());
  EXPECT_EQ(none.ports + none.segments + none.in_use, 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fdi::services
