#include "alarm_store.hpp"

#include <SQLiteCpp/SQLiteCpp.h>
#include <spdlog/spdlog.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "fdi/services/conversions.hpp"

namespace fdi::services {

namespace {

const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS alarm_change (
  row INTEGER PRIMARY KEY,
  monitor_run TEXT NOT NULL,
  alarm_id TEXT NOT NULL,
  seq INTEGER NOT NULL,
  event TEXT NOT NULL,
  level INTEGER NOT NULL,
  state INTEGER NOT NULL,
  platoon INTEGER NOT NULL,
  spacing INTEGER NOT NULL,
  vehicle INTEGER NOT NULL,
  component TEXT NOT NULL,
  residual TEXT NOT NULL,
  value REAL,
  threshold REAL,
  onset_s REAL,
  t_s REAL,
  reason TEXT NOT NULL,
  message TEXT NOT NULL,
  source_stamp_ns INTEGER NOT NULL,
  received_unix_ms INTEGER NOT NULL,
  corrects_vehicle INTEGER NOT NULL DEFAULT -1,
  corrects_component TEXT NOT NULL DEFAULT '',
  UNIQUE (monitor_run, alarm_id, seq)
);
CREATE TABLE IF NOT EXISTS alarm_ack (
  alarm_id TEXT NOT NULL,
  operator TEXT NOT NULL,
  unix_ms INTEGER NOT NULL,
  UNIQUE (alarm_id, operator, unix_ms)
);
CREATE INDEX IF NOT EXISTS alarm_change_received ON alarm_change (received_unix_ms);
)sql";

// Columns added after the first schema: (name, definition) for ALTER TABLE on an older file.
const std::pair<const char*, const char*> kAddedColumns[] = {
    {"corrects_vehicle", "INTEGER NOT NULL DEFAULT -1"},
    {"corrects_component", "TEXT NOT NULL DEFAULT ''"},
};

// Whether the file's alarm_change table has the column `name` (an older file may lack it).
bool HasColumn(SQLite::Database& db, const char* name) {
  SQLite::Statement has(db,
                        "SELECT COUNT(*) FROM pragma_table_info('alarm_change') WHERE name = ?1");
  has.bind(1, name);
  has.executeStep();
  return has.getColumn(0).getInt() != 0;
}

const char* kColumns =
    "row, monitor_run, alarm_id, seq, event, level, state, platoon, spacing, vehicle, "
    "component, residual, value, threshold, onset_s, t_s, reason, message, source_stamp_ns, "
    "received_unix_ms, corrects_vehicle, corrects_component";

// The columns' SELECT list where some added columns are missing (an older history read-only).
std::string ColumnsWithDefaults(const std::vector<std::string>& missing) {
  std::string out = kColumns;
  for (const std::string& name : missing) {
    for (const auto& [added, definition] : kAddedColumns) {
      if (name != added) continue;
      const std::string def(definition);
      const std::string value = def.substr(def.find("DEFAULT ") + 8);
      const auto at = out.find(name);
      out.replace(at, name.size(), value + " AS " + name);
    }
  }
  return out;
}

bool IsLock(int code) { return (code & 0xff) == SQLITE_BUSY || (code & 0xff) == SQLITE_LOCKED; }

// What SQLite's failure to open or read `path` means for the one who asked (issue #13: a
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

double ColumnDouble(const SQLite::Column& c) { return c.isNull() ? std::nan("") : c.getDouble(); }

void BindDouble(SQLite::Statement& s, int i, double v) {
  if (std::isfinite(v)) {
    s.bind(i, v);
  } else {
    s.bind(i);  // NULL
  }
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
    : path_(path), busy_timeout_(busy_timeout), columns_(kColumns) {
  const bool read_only = access != StoreAccess::kWrite;
  // Read-only means SQLITE_OPEN_READONLY: `history` and the web console never create a file,
  // a table or a journal mode (issue #13).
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
      for (const auto& [name, definition] : kAddedColumns) {
        if (!HasColumn(*db_, name)) missing.emplace_back(name);
      }
      columns_ = ColumnsWithDefaults(missing);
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
    db_->exec(kSchema);
    for (const auto& [name, definition] : kAddedColumns) {
      if (!HasColumn(*db_, name)) {
        db_->exec(std::string("ALTER TABLE alarm_change ADD COLUMN ") + name + " " + definition);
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
    SQLite::Statement s(
        *db_,
        "INSERT OR IGNORE INTO alarm_change (monitor_run, alarm_id, seq, event, level, state, "
        "platoon, spacing, vehicle, component, residual, value, threshold, onset_s, t_s, reason, "
        "message, source_stamp_ns, received_unix_ms, corrects_vehicle, corrects_component) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, "
        "?18, ?19, ?20, ?21)");
    s.bind(1, a.monitor_run());
    s.bind(2, a.alarm_id());
    s.bind(3, static_cast<std::int64_t>(a.seq()));
    s.bind(4, EventName(a.event()));
    s.bind(5, static_cast<int>(a.level()));
    s.bind(6, static_cast<int>(a.state()));
    s.bind(7, static_cast<std::int64_t>(a.platoon_id()));
    s.bind(8, a.spacing());
    s.bind(9, a.vehicle());
    s.bind(10, a.component_name());
    s.bind(11, a.residual());
    BindDouble(s, 12, a.value());
    BindDouble(s, 13, a.threshold());
    BindDouble(s, 14, a.onset_s());
    BindDouble(s, 15, a.t_s());
    s.bind(16, a.reason());
    s.bind(17, a.message());
    s.bind(18, static_cast<std::int64_t>(a.source_stamp_ns()));
    s.bind(19, received_unix_ms);
    s.bind(20, a.corrects_vehicle());
    s.bind(21, a.corrects_component());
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
      c.row = s.getColumn(0).getInt64();
      msg::Alarm& a = c.alarm;
      a.monitor_run(s.getColumn(1).getString());
      a.alarm_id(s.getColumn(2).getString());
      a.seq(static_cast<std::uint64_t>(s.getColumn(3).getInt64()));
      const std::string event = s.getColumn(4).getString();
      const std::optional<decision::EventType> type = decision::ParseEventType(event);
      if (!type)
        throw StoreError(path_ + ": row " + std::to_string(c.row) + " has an unknown event '" +
                         event + "'");
      a.event(ToAlarmEvent(*type));
      a.level(static_cast<msg::AlarmLevel>(s.getColumn(5).getInt()));
      a.state(static_cast<msg::AlarmState>(s.getColumn(6).getInt()));
      a.platoon_id(static_cast<std::uint32_t>(s.getColumn(7).getInt64()));
      a.spacing(s.getColumn(8).getInt());
      a.vehicle(s.getColumn(9).getInt());
      a.component_name(s.getColumn(10).getString());
      a.residual(s.getColumn(11).getString());
      a.value(ColumnDouble(s.getColumn(12)));
      a.threshold(ColumnDouble(s.getColumn(13)));
      a.onset_s(ColumnDouble(s.getColumn(14)));
      a.t_s(ColumnDouble(s.getColumn(15)));
      a.reason(s.getColumn(16).getString());
      a.message(s.getColumn(17).getString());
      a.source_stamp_ns(s.getColumn(18).getInt64());
      c.received_unix_ms = s.getColumn(19).getInt64();
      a.corrects_vehicle(s.getColumn(20).getInt());
      a.corrects_component(s.getColumn(21).getString());
      c.acknowledged = !s.getColumn(22).isNull();
      if (c.acknowledged) c.ack_operator = s.getColumn(22).getString();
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

HistoryWriter::HistoryWriter(AlarmStore* store, HistoryWriterOptions options)
    : store_(store), options_(options), busy_timeout_(store->busy_timeout()) {}

bool HistoryWriter::WriteOldest(std::vector<StoredChange>* stored, std::optional<bool>* ack_new) {
  const Write& w = held_.front();
  try {
    if (w.change) {
      if (const std::optional<std::int64_t> row = store_->Insert(*w.change, w.received_unix_ms)) {
        stored->push_back({*row, *w.change, w.received_unix_ms, false});
      }
    } else {
      const bool fresh = store_->InsertAck(w.ack.alarm_id, w.ack.operator_name, w.ack.unix_ms);
      if (ack_new != nullptr) *ack_new = fresh;
    }
  } catch (const StoreBusyError& e) {
    const auto now = std::chrono::steady_clock::now();
    if (!locked_since_) {
      locked_since_ = now;
      // Retried at every turn of the console's loop: wait a little each time, not the whole
      // busy timeout, so that the loop goes on (acknowledgements, statuses).
      store_->set_busy_timeout(options_.retry_busy_timeout);
    }
    if (now >= next_warning_) {
      const auto locked_s =
          std::chrono::duration_cast<std::chrono::seconds>(now - *locked_since_).count();
      spdlog::warn(
          "{}: locked by another process for {} s: {} alarm change(s) and acknowledgement(s) "
          "held in memory, retried until it lets go (the console stops at {} held)",
          store_->path(), locked_s, held_.size(), options_.max_held);
      next_warning_ = now + std::chrono::seconds(10);
    }
    return false;
  }
  held_.pop_front();
  return true;
}

std::vector<StoredChange> HistoryWriter::Flush() {
  std::vector<StoredChange> stored = std::move(stored_);
  stored_.clear();
  while (!held_.empty() && WriteOldest(&stored, nullptr)) {
  }
  EndTurn();
  return stored;
}

void HistoryWriter::EndTurn() {
  if (held_.empty() && locked_since_) {
    const auto locked_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                               std::chrono::steady_clock::now() - *locked_since_)
                               .count();
    spdlog::info("{}: no longer locked (after {} ms); every held write is stored", store_->path(),
                 locked_ms);
    store_->set_busy_timeout(busy_timeout_);
    locked_since_.reset();
    next_warning_ = {};
  }
  if (held_.size() > options_.max_held) {
    const auto locked_s = std::chrono::duration_cast<std::chrono::seconds>(
                              std::chrono::steady_clock::now() - *locked_since_)
                              .count();
    throw StoreError(store_->path() + ": locked by another process for " +
                     std::to_string(locked_s) + " s: " + std::to_string(held_.size()) +
                     " alarm changes and acknowledgements held in memory are not stored (at "
                     "most " +
                     std::to_string(options_.max_held) +
                     " are held); end the other process's transaction and restart the console");
  }
}

std::vector<StoredChange> HistoryWriter::Finish() {
  if (held_.empty()) return Flush();
  store_->set_busy_timeout(busy_timeout_);
  std::vector<StoredChange> stored = Flush();
  if (!held_.empty()) {
    throw StoreError(store_->path() +
                     ": still locked by another process: " + std::to_string(held_.size()) +
                     " alarm changes and acknowledgements held in memory are not stored");
  }
  return stored;
}

std::vector<StoredChange> HistoryWriter::AddChange(const msg::Alarm& a,
                                                   std::int64_t received_unix_ms) {
  Write w;
  w.change = a;
  w.received_unix_ms = received_unix_ms;
  held_.push_back(std::move(w));
  if (locked_since_) {  // retried at the next Flush: a burst costs one wait, not one each
    EndTurn();
    return {};
  }
  return Flush();
}

std::optional<bool> HistoryWriter::AddAck(const StoredAck& ack) {
  Write w;
  w.ack = ack;
  held_.push_back(std::move(w));
  if (locked_since_) {
    EndTurn();
    return std::nullopt;
  }
  std::optional<bool> fresh;
  while (!held_.empty() && WriteOldest(&stored_, &fresh)) {
  }
  EndTurn();
  return held_.empty() ? fresh : std::nullopt;
}

msg::AlarmAck ToMessage(const StoredAck& ack) {
  msg::AlarmAck k;
  k.alarm_id(ack.alarm_id);
  k.operator_name(ack.operator_name);
  k.unix_ms(ack.unix_ms);
  return k;
}

HistoryQuery MakeHistoryQuery(const std::optional<std::string>& since,
                              const std::optional<std::string>& until,
                              const std::optional<std::string>& levels,
                              const std::optional<std::string>& limit) {
  HistoryQuery q;
  auto time = [](const char* name, const std::string& v) {
    const std::optional<std::int64_t> ms = ParseTimeMs(v);
    if (!ms) {
      throw std::invalid_argument(std::string(name) + " '" + v +
                                  "': expected Unix seconds (0 .. 253402300799) or "
                                  "YYYY-MM-DDTHH:MM:SS (UTC, 1970 .. 9999)");
    }
    return *ms;
  };
  if (since) q.since_unix_ms = time("since", *since);
  if (until) q.until_unix_ms = time("until", *until);
  if (q.since_unix_ms && q.until_unix_ms && *q.until_unix_ms < *q.since_unix_ms) {
    throw std::invalid_argument("until is before since");
  }
  if (levels) {
    static const char* kNames[] = {"system", "component", "communication", "data"};
    std::istringstream in(*levels);
    std::string name;
    while (std::getline(in, name, ',')) {
      if (name.empty()) continue;
      const auto* it = std::find(std::begin(kNames), std::end(kNames), name);
      if (it == std::end(kNames)) {
        throw std::invalid_argument("level '" + name +
                                    "': expected system, component, communication or data");
      }
      q.levels.push_back(static_cast<msg::AlarmLevel>(it - std::begin(kNames)));
    }
  }
  if (limit) {
    char* end = nullptr;
    const long long n = std::strtoll(limit->c_str(), &end, 10);
    if (limit->empty() || *end != '\0' || n < 1 || n > 10000) {
      throw std::invalid_argument("limit '" + *limit + "': expected an integer in 1..10000");
    }
    q.limit = n;
  }
  return q;
}

std::optional<std::int64_t> ParseTimeMs(const std::string& s) {
  // 1970-01-01 .. 9999-12-31T23:59:59 UTC: no change is received outside it, and a time far
  // beyond it (1e300) would not fit the milliseconds.
  constexpr double kMaxUnixSeconds = 253402300799.0;
  char* end = nullptr;
  const double secs = std::strtod(s.c_str(), &end);
  if (!s.empty() && end != s.c_str() && *end == '\0') {
    if (!(secs >= 0.0 && secs <= kMaxUnixSeconds)) return std::nullopt;  // NaN too
    return static_cast<std::int64_t>(std::llround(secs * 1000.0));
  }
  std::tm tm{};
  std::istringstream in(s);
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) return std::nullopt;
  in >> std::ws;
  if (in.peek() == 'Z') in.get();
  if (in.peek() != std::char_traits<char>::eof()) return std::nullopt;
  const std::int64_t secs_iso = static_cast<std::int64_t>(timegm(&tm));
  if (secs_iso < 0 || secs_iso > static_cast<std::int64_t>(kMaxUnixSeconds)) return std::nullopt;
  return secs_iso * 1000;
}

}  // namespace fdi::services
