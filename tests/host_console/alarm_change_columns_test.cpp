// The history's column table (services/host_console/alarm_change_columns.hpp): the schema, the
// INSERT, the SELECT list and the reading of a row made from it agree, and the table they make
// is the file format every earlier console wrote.
#include "alarm_change_columns.hpp"

#include <SQLiteCpp/SQLiteCpp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <tuple>
#include <vector>

namespace fdi::services {
namespace {

// An alarm with every field set (none at its default), so that a column bound or read into the
// wrong field shows.
msg::Alarm EveryFieldSet() {
  msg::Alarm a;
  a.alarm_id("p3/diagnosis/v2/gps");
  a.monitor_run("run-42");
  a.seq(7);
  a.event(msg::EVENT_DIAGNOSIS_CORRECTED);
  a.level(msg::LEVEL_COMPONENT);
  a.state(msg::STATE_CLEARED);
  a.platoon_id(3);
  a.spacing(1);
  a.vehicle(2);
  a.component_name("gps");
  a.residual("R4");
  a.value(0.5);
  a.threshold(0.25);
  a.onset_s(12.5);
  a.t_s(13.75);
  a.reason("stuck");
  a.corrects_vehicle(1);
  a.corrects_component("ir_front");
  a.candidates({"ir_front", "ir_rear", "actuator"});
  a.message("vehicle 2 gps, not vehicle 1 ir_front");
  a.source_stamp_ns(123456789012345);
  a.rsu("rsu_b");
  a.from_rsu("rsu_a");
  return a;
}

class AlarmChangeColumnsTest : public ::testing::Test {
 protected:
  AlarmChangeColumnsTest() : db_(":memory:", SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE) {
    db_.exec(AlarmChangeSchema());
  }
  void Insert(const msg::Alarm& a, std::int64_t received_unix_ms) {
    SQLite::Statement insert(db_, AlarmChangeInsert());
    BindChange(insert, a, received_unix_ms);
    ASSERT_EQ(insert.exec(), 1);
  }
  StoredChange ReadFirst(const std::vector<std::string>& missing = {}) {
    SQLite::Statement select(db_,
                             "SELECT " + AlarmChangeSelectList(missing) + " FROM alarm_change");
    EXPECT_TRUE(select.executeStep());
    StoredChange c;
    ReadChange(select, &c);
    return c;
  }
  SQLite::Database db_;
};

// The table the schema makes: name, type, NOT NULL, default, primary key — the one the
// console has always written (an older file opens as it was).
TEST_F(AlarmChangeColumnsTest, TheSchemaIsTheHistorysFileFormat) {
  using Column = std::tuple<std::string, std::string, int, std::string, int>;
  const std::vector<Column> expected = {
      {"row", "INTEGER", 0, "", 1},
      {"monitor_run", "TEXT", 1, "", 0},
      {"alarm_id", "TEXT", 1, "", 0},
      {"seq", "INTEGER", 1, "", 0},
      {"event", "TEXT", 1, "", 0},
      {"level", "INTEGER", 1, "", 0},
      {"state", "INTEGER", 1, "", 0},
      {"platoon", "INTEGER", 1, "", 0},
      {"spacing", "INTEGER", 1, "", 0},
      {"vehicle", "INTEGER", 1, "", 0},
      {"component", "TEXT", 1, "", 0},
      {"residual", "TEXT", 1, "", 0},
      {"value", "REAL", 0, "", 0},
      {"threshold", "REAL", 0, "", 0},
      {"onset_s", "REAL", 0, "", 0},
      {"t_s", "REAL", 0, "", 0},
      {"reason", "TEXT", 1, "", 0},
      {"message", "TEXT", 1, "", 0},
      {"source_stamp_ns", "INTEGER", 1, "", 0},
      {"received_unix_ms", "INTEGER", 1, "", 0},
      {"corrects_vehicle", "INTEGER", 1, "-1", 0},
      {"corrects_component", "TEXT", 1, "''", 0},
      {"candidates", "TEXT", 1, "''", 0},
      {"rsu", "TEXT", 1, "''", 0},
      {"from_rsu", "TEXT", 1, "''", 0},
  };
  SQLite::Statement info(db_,
                         "SELECT name, type, \"notnull\", dflt_value, pk "
                         "FROM pragma_table_info('alarm_change') ORDER BY cid");
  std::vector<Column> actual;
  while (info.executeStep()) {
    actual.emplace_back(info.getColumn(0).getString(), info.getColumn(1).getString(),
                        info.getColumn(2).getInt(), info.getColumn(3).getString(),
                        info.getColumn(4).getInt());
  }
  EXPECT_EQ(actual, expected);
  ASSERT_EQ(AlarmChangeColumns().size(), expected.size());
  // Unique on (monitor run, alarm id, seq): a redelivered change is stored once.
  Insert(EveryFieldSet(), 1000);
  SQLite::Statement again(db_, AlarmChangeInsert());
  BindChange(again, EveryFieldSet(), 2000);
  EXPECT_EQ(again.exec(), 0);
}

TEST_F(AlarmChangeColumnsTest, TheInsertBindsEveryColumnButTheRow) {
  EXPECT_EQ(AlarmChangeInsert(),
            "INSERT OR IGNORE INTO alarm_change (monitor_run, alarm_id, seq, event, level, state, "
            "platoon, spacing, vehicle, component, residual, value, threshold, onset_s, t_s, "
            "reason, message, source_stamp_ns, received_unix_ms, corrects_vehicle, "
            "corrects_component, candidates, rsu, from_rsu) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, "
            "?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22, ?23, ?24)");
}

TEST_F(AlarmChangeColumnsTest, AChangeReadsBackFieldForField) {
  const msg::Alarm a = EveryFieldSet();
  Insert(a, 1767225600123);
  const StoredChange c = ReadFirst();
  EXPECT_EQ(c.row, 1);
  EXPECT_EQ(c.received_unix_ms, 1767225600123);
  EXPECT_TRUE(c.alarm == a) << "a field was bound or read into another";
  EXPECT_EQ(db_.execAndGet("SELECT candidates FROM alarm_change").getString(),
            "ir_front,ir_rear,actuator");
  // Events are stored by name, whatever the wire enum's numbering.
  EXPECT_EQ(db_.execAndGet("SELECT event FROM alarm_change").getString(), "diagnosis_corrected");
}

TEST_F(AlarmChangeColumnsTest, ANonFiniteValueIsStoredAsNullAndReadAsNaN) {
  msg::Alarm a = EveryFieldSet();
  a.value(std::nan(""));
  a.threshold(INFINITY);
  Insert(a, 1000);
  EXPECT_EQ(db_.execAndGet("SELECT COUNT(*) FROM alarm_change WHERE value IS NULL AND "
                           "threshold IS NULL AND onset_s IS NOT NULL")
                .getInt(),
            1);
  const StoredChange c = ReadFirst();
  EXPECT_TRUE(std::isnan(c.alarm.value()));
  EXPECT_TRUE(std::isnan(c.alarm.threshold()));
  EXPECT_DOUBLE_EQ(c.alarm.onset_s(), 12.5);
}

// An older history (read-only: no column added to it) reads the added columns' defaults.
TEST_F(AlarmChangeColumnsTest, MissingAddedColumnsReadAsTheirDefaults) {
  Insert(EveryFieldSet(), 1000);
  db_.exec("ALTER TABLE alarm_change DROP COLUMN corrects_component");
  db_.exec("ALTER TABLE alarm_change DROP COLUMN corrects_vehicle");
  db_.exec("ALTER TABLE alarm_change DROP COLUMN candidates");
  db_.exec("ALTER TABLE alarm_change DROP COLUMN rsu");
  db_.exec("ALTER TABLE alarm_change DROP COLUMN from_rsu");
  const std::vector<std::string> missing{"corrects_vehicle", "corrects_component", "candidates",
                                         "rsu", "from_rsu"};
  EXPECT_NE(AlarmChangeSelectList(missing).find("-1 AS corrects_vehicle, '' AS corrects_component"),
            std::string::npos)
      << AlarmChangeSelectList(missing);
  const StoredChange c = ReadFirst(missing);
  EXPECT_EQ(c.alarm.corrects_vehicle(), -1);
  EXPECT_EQ(c.alarm.corrects_component(), "");
  EXPECT_TRUE(c.alarm.candidates().empty());
  EXPECT_EQ(c.alarm.rsu(), "");
  EXPECT_EQ(c.alarm.from_rsu(), "");
  EXPECT_EQ(c.alarm.message(), EveryFieldSet().message());
  // The console, writing, adds them back with their defaults.
  for (const AlarmChangeColumn& column : AlarmChangeColumns()) {
    if (column.added_default != nullptr) db_.exec(AddAlarmChangeColumn(column));
  }
  EXPECT_EQ(ReadFirst().alarm.corrects_vehicle(), -1);
}

TEST_F(AlarmChangeColumnsTest, AnUnknownEventIsAnErrorNamingTheRow) {
  Insert(EveryFieldSet(), 1000);
  db_.exec("UPDATE alarm_change SET event = 'meteor_strike'");
  SQLite::Statement select(db_, "SELECT " + AlarmChangeSelectList() + " FROM alarm_change");
  ASSERT_TRUE(select.executeStep());
  StoredChange c;
  try {
    ReadChange(select, &c);
    FAIL() << "an unknown event was read";
  } catch (const StoreError& e) {
    EXPECT_STREQ(e.what(), "row 1 has an unknown event 'meteor_strike'");
  }
}

}  // namespace
}  // namespace fdi::services
