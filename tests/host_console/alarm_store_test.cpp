// The host console's SQLite history (services/host_console/alarm_store.hpp) and its JSON form.
#include "alarm_store.hpp"

#include <SQLiteCpp/SQLiteCpp.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "fdi/decision/fdi_event.hpp"
#include "fdi/services/conversions.hpp"
#include "history_command.hpp"
#include "history_writer.hpp"
#include "web_json.hpp"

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

// The bytes of a file, to tell that nothing wrote to it.
std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Another process's write transaction (BEGIN IMMEDIATE) on `path`, held for `hold`, on a thread
// of its own; the constructor returns once the lock is taken.
class LockHolder {
 public:
  LockHolder(const std::string& path, std::chrono::milliseconds hold) {
    std::promise<void> locked;
    std::future<void> taken = locked.get_future();
    thread_ = std::thread([path, hold, locked = std::move(locked)]() mutable {
      SQLite::Database other(path, SQLite::OPEN_READWRITE);
      other.exec("BEGIN IMMEDIATE");
      locked.set_value();
      std::this_thread::sleep_for(hold);
      other.exec("COMMIT");
    });
    taken.wait();
  }
  ~LockHolder() { thread_.join(); }
  LockHolder(const LockHolder&) = delete;
  LockHolder& operator=(const LockHolder&) = delete;

 private:
  std::thread thread_;
};

// A history locked by another process stopped the console at the first alarm. A
// lock shorter than the busy timeout (5 s) is waited out: every change stored.
TEST(HistoryWriter, AShortLockIsWaitedOut) {
  const std::string db = TempDb("short_lock");
  AlarmStore store(db);
  HistoryWriter writer(&store);
  const auto start = std::chrono::steady_clock::now();
  std::size_t stored = 0;
  {
    LockHolder other(db, std::chrono::milliseconds(2000));
    for (std::uint64_t seq = 1; seq <= 20; ++seq)
      stored += writer.AddChange(SystemAlarm(seq), 1000).size();
  }
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(1500));
  EXPECT_EQ(stored, 20u);
  EXPECT_TRUE(writer.held().empty());
  EXPECT_EQ(store.Count(), 20);
}

// A lock longer than the busy timeout: the writes are held, in order, and stored once it lets
// go; AlarmStore itself says what it was (StoreBusyError, naming the file).
TEST(HistoryWriter, ALongerLockLosesNothing) {
  const std::string db = TempDb("long_lock");
  AlarmStore store(db, false, std::chrono::milliseconds(200));
  HistoryWriterOptions o;
  o.retry_busy_timeout = std::chrono::milliseconds(20);
  HistoryWriter writer(&store, o);
  {
    LockHolder other(db, std::chrono::milliseconds(1500));
    try {
      store.Insert(SystemAlarm(100), 1000);
      ADD_FAILURE() << "an insert into a locked file went through";
    } catch (const StoreBusyError& e) {
      EXPECT_NE(std::string(e.what()).find(db), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("locked by another process"), std::string::npos);
    }
    for (std::uint64_t seq = 1; seq <= 10; ++seq) {
      EXPECT_TRUE(
          writer.AddChange(SystemAlarm(seq), 1000 + static_cast<std::int64_t>(seq)).empty());
    }
    EXPECT_EQ(writer.AddAck({"p0/system/r1", "alice", 5000}), std::nullopt);
    EXPECT_EQ(writer.held().size(), 11u);
  }
  const std::vector<StoredChange> stored = writer.Flush();
  ASSERT_EQ(stored.size(), 10u);
  for (std::size_t i = 0; i < stored.size(); ++i) EXPECT_EQ(stored[i].alarm.seq(), i + 1);
  EXPECT_TRUE(writer.held().empty());
  EXPECT_EQ(store.Count(), 10);
  EXPECT_EQ(store.Acks(0).size(), 1u);
  EXPECT_EQ(store.busy_timeout(), std::chrono::milliseconds(200));  // restored
}

// Locked for longer than the console can hold: a StoreError naming the file and how many
// writes are not stored, which are all still there to be told (held()).
TEST(HistoryWriter, HoldingMoreThanItsBoundIsAnErrorNamingTheFile) {
  const std::string db = TempDb("bound");
  AlarmStore store(db, false, std::chrono::milliseconds(50));
  HistoryWriterOptions o;
  o.max_held = 3;
  o.retry_busy_timeout = std::chrono::milliseconds(10);
  HistoryWriter writer(&store, o);
  LockHolder other(db, std::chrono::milliseconds(1000));
  for (std::uint64_t seq = 1; seq <= 3; ++seq) writer.AddChange(SystemAlarm(seq), 1000);
  try {
    writer.AddChange(SystemAlarm(4), 1000);
    FAIL() << "a fourth held write was taken";
  } catch (const StoreError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(db), std::string::npos) << what;
    EXPECT_NE(what.find("4 alarm changes and acknowledgements"), std::string::npos) << what;
    EXPECT_NE(what.find("not stored"), std::string::npos) << what;
  }
  EXPECT_EQ(writer.held().size(), 4u);
}

// `history` on a read-only file said "not an SQLite database". It opens the file
// read-only: it reads a 0444 file and writes nothing to it, nor beside it (as root, where 0444
// stops no write, the file's bytes and time tell: a writing open would have switched the
// rollback-journal history to WAL, and a read-only WAL open would have made a -wal and -shm).
TEST(AlarmStore, HistoryReadsAReadOnlyFileAndWritesNothing) {
  for (const char* journal : {"wal", "delete"}) {
    SCOPED_TRACE(journal);
    const std::string db = TempDb(std::string("read_only_") + journal);
    {
      AlarmStore store(db);
      ASSERT_TRUE(store.Insert(SystemAlarm(1), 1000));
      ASSERT_TRUE(store.Insert(SystemAlarm(2), 2000));
    }
    {
      SQLite::Database raw(db, SQLite::OPEN_READWRITE);
      raw.exec(std::string("PRAGMA journal_mode=") + journal);
    }
    ASSERT_FALSE(std::filesystem::exists(db + "-wal"));
    ASSERT_EQ(::chmod(db.c_str(), 0444), 0);
    const std::string before = Bytes(db);
    struct stat st_before {};
    ASSERT_EQ(::stat(db.c_str(), &st_before), 0);
    HistoryOptions options;
    options.json = true;
    ::testing::internal::CaptureStdout();
    const int status = PrintHistory(db, options);
    const std::string out = ::testing::internal::GetCapturedStdout();
    EXPECT_EQ(status, 0);
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 2) << out;
    EXPECT_NE(out.find("p0/system/r1"), std::string::npos) << out;
    struct stat st_after {};
    ASSERT_EQ(::stat(db.c_str(), &st_after), 0);
    EXPECT_EQ(Bytes(db), before) << "history wrote to the file";
    EXPECT_EQ(st_after.st_size, st_before.st_size);
    EXPECT_EQ(st_after.st_mtim.tv_sec, st_before.st_mtim.tv_sec);
    EXPECT_EQ(st_after.st_mtim.tv_nsec, st_before.st_mtim.tv_nsec);
    EXPECT_FALSE(std::filesystem::exists(db + "-wal")) << "history made a -wal";
    EXPECT_FALSE(std::filesystem::exists(db + "-shm")) << "history made a -shm";
    if (::geteuid() != 0) {
      // Not root: the console, which writes, is told the truth.
      try {
        AlarmStore writing(db);
        ADD_FAILURE() << "the console opened a file it may not write";
      } catch (const StoreError& e) {
        EXPECT_NE(std::string(e.what()).find("read-only"), std::string::npos) << e.what();
      }
      // A file this user may not read at all: permission, not "not an SQLite database".
      ASSERT_EQ(::chmod(db.c_str(), 0000), 0);
      try {
        AlarmStore reading(db, /*read_only=*/true);
        ADD_FAILURE() << "an unreadable file was read";
      } catch (const StoreError& e) {
        EXPECT_NE(std::string(e.what()).find("permission denied"), std::string::npos) << e.what();
        EXPECT_EQ(std::string(e.what()).find("not an SQLite database"), std::string::npos);
      }
    }
    ::chmod(db.c_str(), 0644);
  }
}

// While the console has the file open (its -wal beside it), history reads what it stored.
TEST(AlarmStore, HistoryReadsAFileTheConsoleHasOpen) {
  const std::string db = TempDb("open");
  AlarmStore console(db);
  ASSERT_TRUE(console.Insert(SystemAlarm(1), 1000));
  ASSERT_TRUE(std::filesystem::exists(db + "-wal"));
  AlarmStore reader(db, /*read_only=*/true);
  EXPECT_EQ(reader.Count(), 1);
  ASSERT_TRUE(console.Insert(SystemAlarm(2), 2000));
  EXPECT_EQ(reader.Count(), 2);
}

// `history` on an unrelated SQLite file added the console's tables to it and
// switched it to WAL. It says the file is not a history (exit 2) and leaves it byte for byte.
TEST(AlarmStore, HistoryLeavesAnUnrelatedSqliteFileAsItWas) {
  const std::string db = TempDb("unrelated");
  {
    SQLite::Database other(db, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    other.exec("CREATE TABLE recipes (name TEXT, minutes INTEGER)");
    other.exec("INSERT INTO recipes VALUES ('soup', 40)");
  }
  const std::string before = Bytes(db);
  EXPECT_EQ(PrintHistory(db, {}), 2);
  EXPECT_EQ(Bytes(db), before) << "history wrote to an unrelated file";
  EXPECT_FALSE(std::filesystem::exists(db + "-wal"));
  EXPECT_FALSE(std::filesystem::exists(db + "-shm"));
  try {
    AlarmStore store(db, /*read_only=*/true);
    FAIL() << "an unrelated file was taken for a history";
  } catch (const NotAHistoryError& e) {
    EXPECT_EQ(std::string(e.what()), db + " is not a host_console history (no alarm_change table)");
  }
  SQLite::Database check(db, SQLite::OPEN_READONLY);
  EXPECT_EQ(check.execAndGet("PRAGMA journal_mode").getString(), "delete");
  EXPECT_FALSE(check.tableExists("alarm_change"));
}

// A history written before the corrects_* columns existed reads (read-only) with their
// defaults: history adds no column to it.
TEST(AlarmStore, AnOlderHistoryReadsReadOnlyWithTheAddedColumnsDefaults) {
  const std::string db = TempDb("older");
  {
    AlarmStore store(db);
    ASSERT_TRUE(store.Insert(SystemAlarm(1), 1000));
  }
  {
    SQLite::Database raw(db, SQLite::OPEN_READWRITE);
    raw.exec("ALTER TABLE alarm_change DROP COLUMN corrects_component");
    raw.exec("ALTER TABLE alarm_change DROP COLUMN corrects_vehicle");
  }
  const std::string before = Bytes(db);
  AlarmStore store(db, /*read_only=*/true);
  const auto rows = store.History({});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].alarm.corrects_vehicle(), -1);
  EXPECT_EQ(rows[0].alarm.corrects_component(), "");
  EXPECT_EQ(Bytes(db), before);
}

}  // namespace
}  // namespace fdi::services
