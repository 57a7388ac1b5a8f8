// The operators' alarm board (services/host_console/alarm_board.hpp): the ISA-18.2 / IEC 62682
// lifecycle of DESIGN §6, and its rebuild from the SQLite history after a console restart.
#include "alarm_board.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <string>

namespace fdi::services {
namespace {

std::string TempDb(const std::string& name) {
  std::string path = ::testing::TempDir() + "/" + name + "_" + std::to_string(getpid()) + ".sqlite";
  for (const char* suffix : {"", "-wal", "-shm"}) std::remove((path + suffix).c_str());
  return path;
}

msg::Alarm Change(const std::string& id, bool raised, std::uint64_t seq,
                  const std::string& run = "run1", std::uint32_t platoon = 0) {
  msg::Alarm a;
  a.alarm_id(id);
  a.monitor_run(run);
  a.seq(seq);
  a.platoon_id(platoon);
  a.level(msg::LEVEL_SYSTEM);
  a.event(raised ? msg::EVENT_ALARM_RAISED : msg::EVENT_ALARM_CLEARED);
  a.state(raised ? msg::STATE_RAISED : msg::STATE_CLEARED);
  return a;
}

msg::Alarm Diagnosis(const std::string& id) {
  msg::Alarm a = Change(id, true, 1);
  a.event(msg::EVENT_DIAGNOSIS);
  return a;
}

StoredChange Stored(const msg::Alarm& a, std::int64_t received_ms, std::int64_t row = 1) {
  return {row, a, received_ms, false};
}

IsaState StateOf(const AlarmBoard& b, const std::string& id) { return b.Find(id)->state(); }

TEST(AlarmBoard, RaiseAcknowledgeClear) {
  AlarmBoard b;
  b.Apply(Stored(Change("p0/system/r1", true, 1), 1000));
  EXPECT_EQ(StateOf(b, "p0/system/r1"), IsaState::kUnacknowledged);
  ASSERT_NE(b.Acknowledge({"p0/system/r1", "alice", 1500}), nullptr);
  EXPECT_EQ(StateOf(b, "p0/system/r1"), IsaState::kAcknowledged);
  EXPECT_EQ(b.Find("p0/system/r1")->ack->operator_name, "alice");
  b.Apply(Stored(Change("p0/system/r1", false, 2), 2000));
  EXPECT_EQ(StateOf(b, "p0/system/r1"), IsaState::kCleared);
}

TEST(AlarmBoard, AClearedAlarmStaysVisibleUntilAcknowledged) {
  AlarmBoard b;
  b.Apply(Stored(Change("p0/system/r1", true, 1), 1000));
  b.Apply(Stored(Change("p0/system/r1", false, 2), 2000));
  EXPECT_EQ(StateOf(b, "p0/system/r1"), IsaState::kClearedUnacknowledged);
  EXPECT_FALSE(b.Find("p0/system/r1")->active());
  ASSERT_NE(b.Acknowledge({"p0/system/r1", "bob", 2500}), nullptr);
  EXPECT_EQ(StateOf(b, "p0/system/r1"), IsaState::kCleared);
}

TEST(AlarmBoard, ARaiseAfterAnAcknowledgementNeedsANewOne) {
  AlarmBoard b;
  b.Apply(Stored(Change("p0/system/r1", true, 1), 1000));
  b.Acknowledge({"p0/system/r1", "alice", 1500});
  b.Apply(Stored(Change("p0/system/r1", false, 2), 2000));
  b.Apply(Stored(Change("p0/system/r1", true, 3), 3000));
  EXPECT_EQ(StateOf(b, "p0/system/r1"), IsaState::kUnacknowledged);
  EXPECT_FALSE(b.Find("p0/system/r1")->acknowledged());
}

TEST(AlarmBoard, RefusesStaleRepeatedAndUnknownAcknowledgements) {
  AlarmBoard b;
  b.Apply(Stored(Change("p0/system/r1", true, 1), 1000));
  // An acknowledgement older than the activation belongs to an earlier one.
  EXPECT_EQ(b.Acknowledge({"p0/system/r1", "alice", 999}), nullptr);
  EXPECT_EQ(StateOf(b, "p0/system/r1"), IsaState::kUnacknowledged);
  EXPECT_NE(b.Acknowledge({"p0/system/r1", "alice", 1000}), nullptr);
  EXPECT_EQ(b.Acknowledge({"p0/system/r1", "bob", 1200}), nullptr);  // already acknowledged
  EXPECT_EQ(b.Find("p0/system/r1")->ack->operator_name, "alice");
  EXPECT_EQ(b.Acknowledge({"p0/system/r9", "alice", 1200}), nullptr);
  EXPECT_EQ(b.Find("p0/system/r9"), nullptr);
}

TEST(AlarmBoard, ADiagnosisIsLatched) {
  AlarmBoard b;
  b.Apply(Stored(Diagnosis("p0/diagnosis/v1/ir_front"), 1000));
  EXPECT_TRUE(b.Find("p0/diagnosis/v1/ir_front")->active());
  EXPECT_EQ(StateOf(b, "p0/diagnosis/v1/ir_front"), IsaState::kUnacknowledged);
  b.Acknowledge({"p0/diagnosis/v1/ir_front", "alice", 1100});
  EXPECT_EQ(StateOf(b, "p0/diagnosis/v1/ir_front"), IsaState::kAcknowledged);
  EXPECT_STREQ(SeverityName(b.Find("p0/diagnosis/v1/ir_front")->latest.alarm), "critical");
}

TEST(AlarmBoard, ANewMonitorRunSwitchesThatPlatoonOnly) {
  AlarmBoard b;
  bool new_run = true;
  b.Apply(Stored(Change("p0/system/r1", true, 1, "run1", 0), 1000), &new_run);
  EXPECT_FALSE(new_run);  // the first run seen is not a replacement
  b.Apply(Stored(Change("p0/system/r3", true, 1, "run1", 0), 1000));
  b.Apply(Stored(Change("p0/system/r3", false, 2, "run1", 0), 1100));
  b.Acknowledge({"p0/system/r3", "alice", 1200});  // cleared and acknowledged: done
  b.Apply(Stored(Change("p1/system/r1", true, 1, "runB", 1), 1000));
  b.Apply(Stored(Change("p0/system/r2", true, 1, "run2", 0), 2000), &new_run);
  EXPECT_TRUE(new_run);
  EXPECT_EQ(b.Find("p0/system/r3"), nullptr);  // done: gone with its run
  EXPECT_NE(b.Find("p0/system/r1"), nullptr);  // unacknowledged: stays until acknowledged
  EXPECT_NE(b.Find("p0/system/r2"), nullptr);
  EXPECT_NE(b.Find("p1/system/r1"), nullptr);
  // A late change of the run that ended is history only.
  EXPECT_EQ(b.Apply(Stored(Change("p0/system/r1", false, 2, "run1", 0), 2100)), nullptr);
  EXPECT_EQ(StateOf(b, "p0/system/r1"), IsaState::kUnacknowledged);
}

// A restarted monitor's run closes the alarms the dead run left active, with one
// change each and one for the restart, all stored and applied like the monitor's own.
TEST(AlarmBoard, ARestartedMonitorsRunClosesTheOldRunsActiveAlarms) {
  AlarmBoard b;
  EXPECT_TRUE(b.BeginRun(0, "run1", 0.0).empty());  // the first run: nothing to close
  std::int64_t row = 0;
  auto apply = [&](const msg::Alarm& a, std::int64_t ms) { return b.Apply(Stored(a, ms, ++row)); };
  apply(Change("p0/system/r1", true, 1), 1000);
  apply(Diagnosis("p0/diagnosis/v1/ir_front"), 1000);
  b.Acknowledge({"p0/diagnosis/v1/ir_front", "alice", 1500});
  apply(Change("p0/system/r2", true, 1), 1000);
  apply(Change("p0/system/r2", false, 2), 1100);  // cleared, unacknowledged
  apply(Change("p1/system/r1", true, 1, "runB", 1), 1000);
  EXPECT_TRUE(b.BeginRun(0, "run1", 30.0).empty());  // the same run
  const std::vector<msg::Alarm> closing = b.BeginRun(0, "run2", 41.5);
  ASSERT_EQ(closing.size(), 3u);  // the restart, r1, the diagnosis (r2 was not active)
  EXPECT_EQ(closing[0].alarm_id(), "p0/monitor");
  EXPECT_EQ(closing[0].event(), msg::EVENT_MONITOR_RESTARTED);
  EXPECT_NE(closing[0].message().find("monitor run run2 replaced run run1"), std::string::npos);
  for (const msg::Alarm& a : closing) {
    EXPECT_EQ(a.monitor_run(), "run2");
    EXPECT_EQ(a.seq(), 0u);  // the monitor numbers from 1: no clash with its own
    EXPECT_EQ(a.state(), msg::STATE_CLEARED);
    EXPECT_EQ(a.event(), msg::EVENT_MONITOR_RESTARTED);
    EXPECT_DOUBLE_EQ(a.t_s(), 41.5);
    EXPECT_EQ(a.platoon_id(), 0u);
    apply(a, 2000);
  }
  // Nothing of the dead run is active; what no operator acknowledged stays to be acknowledged.
  for (const auto& [id, e] : b.entries()) {
    if (e.latest.alarm.platoon_id() == 0) {
      EXPECT_FALSE(e.active()) << id;
    }
  }
  EXPECT_EQ(StateOf(b, "p0/system/r1"), IsaState::kClearedUnacknowledged);
  EXPECT_EQ(StateOf(b, "p0/diagnosis/v1/ir_front"), IsaState::kCleared);  // acknowledged before
  EXPECT_EQ(StateOf(b, "p0/system/r2"), IsaState::kClearedUnacknowledged);
  EXPECT_EQ(StateOf(b, "p0/monitor"), IsaState::kClearedUnacknowledged);
  EXPECT_EQ(StateOf(b, "p1/system/r1"), IsaState::kUnacknowledged);  // another platoon
  // The new run raises r1 again: a new activation. A late change of run1 changes nothing.
  apply(Change("p0/system/r1", true, 1, "run2"), 3000);
  EXPECT_EQ(StateOf(b, "p0/system/r1"), IsaState::kUnacknowledged);
  EXPECT_EQ(apply(Change("p0/system/r2", true, 3, "run1"), 3100), nullptr);
  EXPECT_TRUE(b.BeginRun(0, "run1", 50.0).empty());  // an ended run starts nothing
  // A second restart, after the first was acknowledged, is a new activation of p0/monitor.
  b.Acknowledge({"p0/monitor", "alice", 3200});
  const std::vector<msg::Alarm> again = b.BeginRun(0, "run3", 60.0);
  ASSERT_EQ(again.size(), 2u);  // the restart and r1
  for (const msg::Alarm& a : again) apply(a, 4000);
  EXPECT_EQ(StateOf(b, "p0/monitor"), IsaState::kClearedUnacknowledged);
}

TEST(AlarmBoard, SeverityFollowsTheLevel) {
  msg::Alarm a = Change("p0/system/r1", true, 1);
  EXPECT_STREQ(SeverityName(a), "high");
  a.level(msg::LEVEL_COMPONENT);
  EXPECT_STREQ(SeverityName(a), "medium");
  a.level(msg::LEVEL_DATA);
  EXPECT_STREQ(SeverityName(a), "low");
  a.level(msg::LEVEL_COMMUNICATION);
  EXPECT_STREQ(SeverityName(a), "critical");
}

// A restarted console shows what it showed before: the board rebuilt from the store equals
// the one built change by change, acknowledgements included, and older runs are left out.
TEST(AlarmBoard, LoadFromTheStoreEqualsTheLiveBoard) {
  const std::string db = TempDb("board_load");
  AlarmStore store(db);
  AlarmBoard live;
  auto insert = [&](const msg::Alarm& a, std::int64_t ms) {
    const std::optional<std::int64_t> row = store.Insert(a, ms);
    ASSERT_TRUE(row.has_value());
    live.Apply({*row, a, ms, false});
  };
  auto ack = [&](const std::string& id, std::int64_t ms) {
    store.InsertAck(id, "alice", ms);
    live.Acknowledge({id, "alice", ms});
  };
  insert(Change("p0/system/r1", true, 1, "old"), 100);  // an older monitor run
  ack("p0/system/r1", 150);
  insert(Change("p0/system/r1", true, 1), 1000);
  insert(Change("p0/system/r2", true, 1), 1100);
  ack("p0/system/r1", 1200);
  insert(Change("p0/system/r2", false, 2), 1300);
  insert(Change("p0/system/r1", false, 2), 1400);
  insert(Diagnosis("p0/diagnosis/v1/ir_front"), 1500);
  ack("p0/diagnosis/v1/ir_front", 1600);

  AlarmBoard loaded;
  loaded.Load(AlarmStore(db, /*read_only=*/true));
  ASSERT_EQ(loaded.entries().size(), live.entries().size());
  for (const auto& [id, e] : live.entries()) {
    const BoardEntry* l = loaded.Find(id);
    ASSERT_NE(l, nullptr) << id;
    EXPECT_EQ(l->state(), e.state()) << id;
    EXPECT_EQ(l->latest.row, e.latest.row) << id;
    EXPECT_EQ(l->raised_unix_ms, e.raised_unix_ms) << id;
  }
  EXPECT_EQ(StateOf(loaded, "p0/system/r1"), IsaState::kCleared);
  EXPECT_EQ(StateOf(loaded, "p0/system/r2"), IsaState::kClearedUnacknowledged);
  EXPECT_EQ(StateOf(loaded, "p0/diagnosis/v1/ir_front"), IsaState::kAcknowledged);
}

}  // namespace
}  // namespace fdi::services
