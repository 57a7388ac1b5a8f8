#include "alarm_store.hpp"

#include <SQLiteCpp/SQLiteCpp.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>

#include "alarm_change_columns.hpp"

namespace fdi::services {

namespace {

// Beside alarm_change (AlarmChangeSchema): the acknowledgements, and the index of the history's
// reads by time.
const char* kAckSchema = R"sql(
CREATE TABLE IF NOT EXISTS alarm_ack (
  alarm_id TEXT NOT NULL,
  operator TEXT NOT NULL,
  unix_ms INTEGER NOT NULL,
  UNIQUE (alarm_id, operator, unix_ms)
);
CREATE INDEX IF NOT EXISTS alarm_change_received ON alarm_change (received_unix_ms);
)sql";

// Whether the file's alarm_change table has the column `name` (an older file may lack it).
bool HasColumn(SQLite::Database& db, const char* name) {
  SQLite::Statement has(db,
                        "SELECT COUNT(*) FROM pragma_table_info('alarm_change') WHERE name = ?1");
  has.bind(1, name);
  has.executeStep();
  return has.getColumn(0).getInt() != 0;
}

bool IsLock(int code) { return (code & 0xff) == SQLITE_BUSY || (code & 0xff) == SQLITE_LOCKED; }

// What SQLite's failure to open or read `path` means for the one who asked (a
// read-only file was "not an SQLite database").
std::string WhyUnreadable(const std::string& path, const SQLite::Exception& e) {
  const int code = e.getExtendedErrorCode();
  const std::string sqlite = std::string(" (SQLite: ") + e.what() + ")";
  if (::access(path.c_str(), F_OK) != 0) return "there is no such file" + sqlite;
  if (::access(path.c_str(), R_OK) != 0) {
    return "permission denied: this user may not read it" + sqlite;
  }
  switch (code) {
    case SQLITE_NOTADB:
      return "not an SQLite database" + sqlite;
    case SQLITE_READONLY_DIRECTORY:
    case SQLITE_READONLY_CANTINIT:
    case SQLITE_READONLY_RECOVERY:
    case SQLITE_CANTOPEN:
      return "read-only for this user: SQLite needs to create or write " + path + "-wal and " +
             path + "-shm beside a history in WAL mode while it is open" + sqlite;
    default:
      break;
  }
  if (IsLock(code)) return "locked by another process" + sqlite;
  if ((code & 0xff) == SQLITE_CORRUPT) return "the file is damaged" + sqlite;
  if ((code & 0xff) == SQLITE_READONLY || (code & 0xff) == SQLITE_PERM) {
    return "read-only for this user" + sqlite;
  }
  return e.what();
}

// An SQLite URI for `path` that reads it as immutable (no locks, no -wal, no -shm).
std::string ImmutableUri(const std::string& path) {
  std::string uri = "file:";
  for (unsigned char c : std::filesystem::absolute(path).string()) {
    if (c == '%' || c == '?' || c == '#' || c < 0x21 || c > 0x7e) {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", c);
      uri += hex;
    } else {
      uri += static_cast<char>(c);
    }
  }
  return uri + "?immutable=1";
}

}  // namespace

template <class Body>
auto AlarmStore::Guarded(Body&& body) const -> decltype(body()) {
  try {
    return body();
  } catch (const SQLite::Exception& e) {
    if (IsLock(e.getExtendedErrorCode())) {
      throw StoreBusyError(path_ + ": locked by another process (its write transaction) for " +
                           "longer than " + std::to_string(busy_timeout_.count()) +
                           " ms: " + e.what());
    }
    throw StoreError(path_ + ": " + e.what());
  }
}

void AlarmStore::Open(const std::string& uri, int flags) {
  db_.reset();
  db_ = std::make_unique<SQLite::Database>(uri, flags, static_cast<int>(busy_timeout_.count()));
  std::string result;
  SQLite::Statement check(*db_, "PRAGMA integrity_check");
  while (check.executeStep()) {
    if (!result.empty()) result += "; ";
    result += check.getColumn(0).getString();
  }
  if (result != "ok") {
    throw StoreError(path_ + ": the alarm history fails its integrity check: " + result);
  }
}

AlarmStore::AlarmStore(const std::string& path, bool read_only,
                       std::chrono::milliseconds busy_timeout)
    : AlarmStore(path, read_only ? StoreAccess::kRead : StoreAccess::kWrite, busy_timeout) {}

AlarmStore::AlarmStore(const std::string& path, StoreAccess access,
                       std::chrono::milliseconds busy_timeout)
    : path_(path), busy_timeout_(busy_timeout), columns_(AlarmChangeSelectList()) {
  const bool read_only = access != StoreAccess::kWrite;
  // Read-only means SQLITE_OPEN_READONLY: `history` and the web console never create a file,
  // a table or a journal mode.
  const int flags =
      read_only ? SQLite::OPEN_READONLY : SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE;
  try {
    // Read once, with no -wal or -journal beside it no one has the file open (SQLite removes
    // them at the last close): read it as immutable, which takes no lock and makes no -wal or
    // -shm — a read-only WAL open would create both (owned by this user, left behind), or fail
    // in a folder it may not write. A console that opens it meanwhile writes to its new -wal,
    // not to the file, until a checkpoint.
    namespace fs = std::filesystem;
    std::error_code ec;
    if (access == StoreAccess::kReadOnce && ::access(path.c_str(), R_OK) == 0 &&
        !fs::exists(path + "-wal", ec) && !fs::exists(path + "-journal", ec)) {
      Open(ImmutableUri(path), SQLite::OPEN_READONLY | SQLite::OPEN_URI);
    } else {
      Open(path, flags);
    }
  } catch (const SQLite::Exception& e) {
    throw StoreError(path + ": cannot read the alarm history: " + WhyUnreadable(path, e));
  }
  if (read_only) {
    Guarded([&] {
      if (!db_->tableExists("alarm_change")) {
        throw NotAHistoryError(path + " is not a host_console history (no alarm_change table)");
      }
      std::vector<std::string> missing;
      for (const AlarmChangeColumn& column : AlarmChangeColumns()) {
        if (column.added_default != nullptr && !HasColumn(*db_, column.name)) {
          missing.emplace_back(column.name);
        }
      }
      columns_ = AlarmChangeSelectList(missing);
    });
    return;
  }
  // The console writes: a file it may only read would fail at the first alarm.
  if (sqlite3_db_readonly(db_->getHandle(), "main") == 1) {
    throw StoreError(path + ": read-only for this user: the console stores its alarm history " +
                     "there (host_console history only reads it)");
  }
  Guarded([&] {
    db_->exec("PRAGMA journal_mode=WAL");
    db_->exec("PRAGMA synchronous=NORMAL");
    db_->exec(AlarmChangeSchema());
    db_->exec(kAckSchema);
    // A history written before a column existed gets it (with its default).
    for (const AlarmChangeColumn& column : AlarmChangeColumns()) {
      if (column.added_default != nullptr && !HasColumn(*db_, column.name)) {
        db_->exec(AddAlarmChangeColumn(column));
      }
    }
  });
}

AlarmStore::~AlarmStore() = default;

void AlarmStore::set_busy_timeout(std::chrono::milliseconds timeout) {
  busy_timeout_ = timeout;
  db_->setBusyTimeout(static_cast<int>(timeout.count()));
}

std::optional<std::int64_t> AlarmStore::Insert(const msg::Alarm& a, std::int64_t received_unix_ms) {
  return Guarded([&]() -> std::optional<std::int64_t> {
    SQLite::Statement s(*db_, AlarmChangeInsert());
    BindChange(s, a, received_unix_ms);
    if (s.exec() == 0) return std::nullopt;
    return db_->getLastInsertRowid();
  });
}

bool AlarmStore::InsertAck(const std::string& alarm_id, const std::string& operator_name,
                           std::int64_t unix_ms) {
  return Guarded([&] {
    SQLite::Statement s(*db_,
                        "INSERT OR IGNORE INTO alarm_ack (alarm_id, operator, unix_ms) "
                        "VALUES (?1, ?2, ?3)");
    s.bind(1, alarm_id);
    s.bind(2, operator_name);
    s.bind(3, unix_ms);
    return s.exec() > 0;
  });
}

std::vector<StoredChange> AlarmStore::Select(const std::string& where_and_order,
                                             const std::vector<std::int64_t>& params) const {
  return Guarded([&] {
    SQLite::Statement s(*db_, "SELECT " + columns_ +
                                  // The first acknowledgement since the change, and by whom.
                                  ", (SELECT k.operator FROM alarm_ack k WHERE k.alarm_id = "
                                  "c.alarm_id AND k.unix_ms >= c.received_unix_ms "
                                  "ORDER BY k.unix_ms, k.rowid LIMIT 1) "
                                  "FROM alarm_change c " +
                                  where_and_order);
    for (std::size_t i = 0; i < params.size(); ++i) s.bind(static_cast<int>(i + 1), params[i]);
    std::vector<StoredChange> out;
    while (s.executeStep()) {
      StoredChange c;
      try {
        ReadChange(s, &c);
      } catch (const StoreError& e) {
        throw StoreError(path_ + ": " + e.what());
      }
      // The first acknowledgement since the change, after the table's columns.
      const SQLite::Column ack = s.getColumn(static_cast<int>(AlarmChangeColumns().size()));
      c.acknowledged = !ack.isNull();
      if (c.acknowledged) c.ack_operator = ack.getString();
      out.push_back(std::move(c));
    }
    return out;
  });
}

std::vector<StoredChange> AlarmStore::History(const HistoryQuery& q) const {
  std::string where = "WHERE received_unix_ms >= ?1 AND received_unix_ms <= ?2";
  std::vector<std::int64_t> params{q.since_unix_ms.value_or(0),
                                   q.until_unix_ms.value_or(INT64_MAX)};
  if (!q.levels.empty()) {
    where += " AND level IN (";
    for (std::size_t i = 0; i < q.levels.size(); ++i) {
      params.push_back(static_cast<std::int64_t>(q.levels[i]));
      where += (i ? ", ?" : "?") + std::to_string(params.size());
    }
    where += ")";
  }
  where += q.newest_first ? " ORDER BY row DESC" : " ORDER BY row";
  if (q.limit) {
    params.push_back(*q.limit);
    where += " LIMIT ?" + std::to_string(params.size());
  }
  return Select(where, params);
}

std::vector<StoredChange> AlarmStore::LatestRunChanges() const {
  return Select(
      "WHERE monitor_run = (SELECT n.monitor_run FROM alarm_change n WHERE n.platoon = c.platoon "
      "ORDER BY n.row DESC LIMIT 1) ORDER BY row",
      {});
}

std::vector<StoredAck> AlarmStore::Acks(std::int64_t since_unix_ms) const {
  return Guarded([&] {
    SQLite::Statement s(*db_,
                        "SELECT alarm_id, operator, unix_ms FROM alarm_ack WHERE unix_ms >= ?1 "
                        "ORDER BY unix_ms");
    s.bind(1, since_unix_ms);
    std::vector<StoredAck> out;
    while (s.executeStep()) {
      out.push_back(
          {s.getColumn(0).getString(), s.getColumn(1).getString(), s.getColumn(2).getInt64()});
    }
    return out;
  });
}

std::optional<std::string> AlarmStore::ResolveAlarm(const std::string& id_or_row) const {
  return Guarded([&]() -> std::optional<std::string> {
    SQLite::Statement s(*db_,
                        "SELECT alarm_id FROM alarm_change WHERE alarm_id = ?1 OR "
                        "CAST(row AS TEXT) = ?1 ORDER BY alarm_id = ?1 DESC LIMIT 1");
    s.bind(1, id_or_row);
    if (s.executeStep()) return s.getColumn(0).getString();
    return std::nullopt;
  });
}

std::int64_t AlarmStore::Count() const {
  return Guarded([&] { return db_->execAndGet("SELECT COUNT(*) FROM alarm_change").getInt64(); });
}

msg::AlarmAck ToMessage(const StoredAck& ack) {
  msg::AlarmAck k;
  k.alarm_id(ack.alarm_id);
  k.operator_name(ack.operator_name);
  k.unix_ms(ack.unix_ms);
  return k;
}

}  // namespace fdi::services
