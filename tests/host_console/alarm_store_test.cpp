// The host console's SQLite history (services/host_console/alarm_store.hpp) and its JSON form.
#include "alarm_store.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "fdi/decision/fdi_event.hpp"
#include "fdi/services/conversions.hpp"
#include "host_console_app.hpp"

namespace fdi::services {
namespace {

std::string TempDb(const std::string& name) {
  std::string path = ::testing::TempDir() + "/" + name + "_" + std::to_string(getpid()) + ".sqlite";
  std::remove(path.c_str());
  std::remove((path + "-wal").c_str());
  std::remove((path + "-shm").c_str());
  return path;
}

msg::Alarm SystemAlarm(std::uint64_t seq) {
  decision::FdiEvent e;
  e.t_s = 28.88;
  e.type = decision::EventType::kAlarmRaised;
  e.level = decision::EventLevel::kSystem;
  e.residual = "r1";
  e.spacing = 0;
  e.value = 0.0374;
  e.threshold = 0.0273;
  e.message = "r1 above its threshold (spacing d0)";
  msg::Alarm a;
  FillAlarm(e, 0, &a);
  a.alarm_id("p0/system/r1");
  a.monitor_run("run1");
  a.seq(seq);
  return a;
}

TEST(AlarmStore, ARedeliveredChangeIsStoredOnce) {
  const std::string db = TempDb("redelivery");
  AlarmStore store(db);
  EXPECT_TRUE(store.Insert(SystemAlarm(1), 1000));
  EXPECT_FALSE(store.Insert(SystemAlarm(1), 2000));
  EXPECT_TRUE(store.Insert(SystemAlarm(2), 3000));
  msg::Alarm other_run = SystemAlarm(1);
  other_run.monitor_run("run2");
  EXPECT_TRUE(store.Insert(other_run, 4000));
  EXPECT_EQ(store.Count(), 3);
}

TEST(AlarmStore, SurvivesReopeningAndKeepsNaNAsAbsent) {
  const std::string db = TempDb("reopen");
  {
    AlarmStore store(db);
    ASSERT_TRUE(store.Insert(SystemAlarm(1), 1000));
  }
  AlarmStore store(db);
  const auto history = store.History({});
  ASSERT_EQ(history.size(), 1u);
  EXPECT_EQ(history[0].alarm.alarm_id(), "p0/system/r1");
  EXPECT_DOUBLE_EQ(history[0].alarm.value(), 0.0374);
  EXPECT_TRUE(std::isnan(history[0].alarm.onset_s()));
  HistoryQuery late;
  late.since_unix_ms = 2000;
  EXPECT_TRUE(store.History(late).empty());
}

TEST(AlarmStore, JsonLineHasTheFieldsOfFdiDiagnoseEvents) {
  const std::string db = TempDb("json");
  AlarmStore store(db);
  const msg::Alarm a = SystemAlarm(1);
  ASSERT_TRUE(store.Insert(a, 1000));
  const StoredChange c = store.History({}).at(0);
  const auto line = nlohmann::json::parse(ChangeJsonLine(c));
  const auto offline = nlohmann::json::parse(decision::ToJsonLine(ToFdiEvent(a)));
  for (const auto& [key, value] : offline.items()) {
    ASSERT_TRUE(line.contains(key)) << key;
    EXPECT_EQ(line[key], value) << key;
  }
  EXPECT_EQ(line["alarm_id"], "p0/system/r1");
  EXPECT_EQ(line["state"], "raised");
  EXPECT_EQ(line["seq"], 1);
}

TEST(AlarmStore, AcknowledgementMarksTheAlarm) {
  const std::string db = TempDb("ack");
  AlarmStore store(db);
  ASSERT_TRUE(store.Insert(SystemAlarm(1), 1000));
  EXPECT_EQ(store.ResolveAlarm("1"), "p0/system/r1");
  EXPECT_EQ(store.ResolveAlarm("p0/system/r1"), "p0/system/r1");
  EXPECT_FALSE(store.ResolveAlarm("p0/nothing"));
  EXPECT_FALSE(store.History({}).at(0).acknowledged);
  EXPECT_EQ(store.History({}).at(0).ack_operator, "");
  store.InsertAck("p0/system/r1", "alice", 1500);
  store.InsertAck("p0/system/r1", "alice", 1500);  // idempotent
  store.InsertAck("p0/system/r1", "bob", 1600);    // later: the first one counts
  const StoredChange c = store.History({}).at(0);
  EXPECT_TRUE(c.acknowledged);
  EXPECT_EQ(c.ack_operator, "alice");
}

TEST(AlarmStore, ACorruptFileIsRefusedWithItsName) {
  const std::string db = TempDb("corrupt");
  std::ofstream(db) << "this is not a database, just some text long enough to be read";
  try {
    AlarmStore store(db);
    FAIL() << "a corrupt file was accepted";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find(db), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fdi::services
