// `host_console history` (services/host_console/history_command.hpp): its text line, and what
// it refuses before reading anything (exit 2).
#include "history_command.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "fdi/services/runtime.hpp"
#include "terminal_view.hpp"

namespace fdi::services {
namespace {

StoredChange Stored() {
  StoredChange c;
  c.row = 42;
  c.received_unix_ms = 1767225600999;  // 2026-01-01T00:00:00.999Z: the second, not rounded
  c.alarm.alarm_id("p0/system/r1");
  c.alarm.event(msg::EVENT_ALARM_RAISED);
  c.alarm.level(msg::LEVEL_SYSTEM);
  c.alarm.state(msg::STATE_RAISED);
  c.alarm.t_s(28.88);
  c.alarm.message("r1 above its threshold");
  return c;
}

TEST(HistoryCommand, ATextLineIsRowReceivedTimeAndTheChange) {
  StoredChange c = Stored();
  EXPECT_EQ(HistoryTextLine(c), "   42 2026-01-01T00:00:00Z " + DescribeChange(c.alarm));
  c.acknowledged = true;
  c.ack_operator = "alice";
  EXPECT_EQ(HistoryTextLine(c),
            "   42 2026-01-01T00:00:00Z " + DescribeChange(c.alarm) + "  [ack]");
  c.row = 1234567;
  EXPECT_EQ(HistoryTextLine(c).rfind("1234567 2026-01-01T00:00:00Z RAISED ", 0), 0u);
}

TEST(HistoryCommand, NoSuchFileIsBadInput) {
  const std::string db = ::testing::TempDir() + "/no_history_" + std::to_string(getpid());
  std::remove(db.c_str());
  EXPECT_EQ(PrintHistory(db, {}), kExitBadInput);
}

// The options are checked before the file is read: an empty file (not a history) with a bad
// time or level is refused for it.
TEST(HistoryCommand, ABadTimeOrLevelIsBadInput) {
  const std::string db = ::testing::TempDir() + "/empty_history_" + std::to_string(getpid());
  { std::ofstream touch(db); }
  HistoryOptions since;
  since.since = "1e300";
  HistoryOptions level;
  level.levels = "system,meteor";
  for (const HistoryOptions& o : {since, level}) EXPECT_EQ(PrintHistory(db, o), kExitBadInput);
  std::remove(db.c_str());
}

}  // namespace
}  // namespace fdi::services
