#include "alarm_store.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <iomanip>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace fdi::services {

namespace {

struct StmtDeleter {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Stmt = std::unique_ptr<sqlite3_stmt, StmtDeleter>;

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

double ColumnDouble(sqlite3_stmt* s, int i) {
  return sqlite3_column_type(s, i) == SQLITE_NULL ? std::nan("") : sqlite3_column_double(s, i);
}

std::string ColumnText(sqlite3_stmt* s, int i) {
  const unsigned char* t = sqlite3_column_text(s, i);
  return t != nullptr ? reinterpret_cast<const char*>(t) : "";
}

void BindDouble(sqlite3_stmt* s, int i, double v) {
  if (std::isfinite(v)) {
    sqlite3_bind_double(s, i, v);
  } else {
    sqlite3_bind_null(s, i);
  }
}

}  // namespace

AlarmStore::AlarmStore(const std::string& path, bool read_only) : path_(path) {
  const int flags = read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string why = db_ != nullptr ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError(path + ": cannot open the alarm history: " + why);
  }
  sqlite3_busy_timeout(db_, 5000);
  try {
    {
      sqlite3_stmt* raw = nullptr;
      if (sqlite3_prepare_v2(db_, "PRAGMA integrity_check", -1, &raw, nullptr) != SQLITE_OK) {
        throw StoreError(path + ": not an SQLite database: " + sqlite3_errmsg(db_));
      }
      Stmt s(raw);
      std::string result;
      while (sqlite3_step(raw) == SQLITE_ROW) {
        if (!result.empty()) result += "; ";
        result += ColumnText(raw, 0);
      }
      if (result != "ok")
        throw StoreError(path + ": the alarm history fails its integrity check: " + result);
    }
    if (!read_only) {
      Exec("PRAGMA journal_mode=WAL");
      Exec("PRAGMA synchronous=NORMAL");
      Exec(kSchema);
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

AlarmStore::~AlarmStore() { sqlite3_close(db_); }

void AlarmStore::Exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string why = err != nullptr ? err : "unknown error";
    sqlite3_free(err);
    throw StoreError(path_ + ": " + why);
  }
}

std::optional<std::int64_t> AlarmStore::Insert(const msg::Alarm& a, std::int64_t received_unix_ms) {
  static const char* kSql =
      "INSERT OR IGNORE INTO alarm_change (monitor_run, alarm_id, seq, event, level, state, "
      "platoon, spacing, vehicle, component, residual, value, threshold, onset_s, t_s, reason, "
      "message, source_stamp_ns, received_unix_ms) VALUES "
      "(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19)";
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db_, kSql, -1, &raw, nullptr) != SQLITE_OK) {
    throw StoreError(path_ + ": " + sqlite3_errmsg(db_));
  }
  Stmt s(raw);
  sqlite3_bind_text(raw, 1, a.monitor_run().c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(raw, 2, a.alarm_id().c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int64(raw, 3, static_cast<sqlite3_int64>(a.seq()));
  sqlite3_bind_text(raw, 4, a.event().c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int(raw, 5, static_cast<int>(a.level()));
  sqlite3_bind_int(raw, 6, static_cast<int>(a.state()));
  sqlite3_bind_int64(raw, 7, a.platoon_id());
  sqlite3_bind_int(raw, 8, a.spacing());
  sqlite3_bind_int(raw, 9, a.vehicle());
  sqlite3_bind_text(raw, 10, a.component_name().c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(raw, 11, a.residual().c_str(), -1, SQLITE_TRANSIENT);
  BindDouble(raw, 12, a.value());
  BindDouble(raw, 13, a.threshold());
  BindDouble(raw, 14, a.onset_s());
  BindDouble(raw, 15, a.t_s());
  sqlite3_bind_text(raw, 16, a.reason().c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(raw, 17, a.message().c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int64(raw, 18, a.source_stamp_ns());
  sqlite3_bind_int64(raw, 19, received_unix_ms);
  if (sqlite3_step(raw) != SQLITE_DONE) throw StoreError(path_ + ": " + sqlite3_errmsg(db_));
  if (sqlite3_changes(db_) == 0) return std::nullopt;
  return sqlite3_last_insert_rowid(db_);
}

bool AlarmStore::InsertAck(const std::string& alarm_id, const std::string& operator_name,
                           std::int64_t unix_ms) {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db_,
                         "INSERT OR IGNORE INTO alarm_ack (alarm_id, operator, unix_ms) "
                         "VALUES (?1, ?2, ?3)",
                         -1, &raw, nullptr) != SQLITE_OK) {
    throw StoreError(path_ + ": " + sqlite3_errmsg(db_));
  }
  Stmt s(raw);
  sqlite3_bind_text(raw, 1, alarm_id.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(raw, 2, operator_name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int64(raw, 3, unix_ms);
  if (sqlite3_step(raw) != SQLITE_DONE) throw StoreError(path_ + ": " + sqlite3_errmsg(db_));
  return sqlite3_changes(db_) > 0;
}

std::vector<StoredChange> AlarmStore::Select(const std::string& where_and_order,
                                             const std::vector<std::int64_t>& params) const {
  const std::string sql =
      "SELECT row, monitor_run, alarm_id, seq, event, level, state, platoon, spacing, vehicle, "
      "component, residual, value, threshold, onset_s, t_s, reason, message, source_stamp_ns, "
      "received_unix_ms, EXISTS (SELECT 1 FROM alarm_ack k WHERE k.alarm_id = c.alarm_id AND "
      "k.unix_ms >= c.received_unix_ms) FROM alarm_change c " +
      where_and_order;
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &raw, nullptr) != SQLITE_OK) {
    throw StoreError(path_ + ": " + sqlite3_errmsg(db_));
  }
  Stmt s(raw);
  for (std::size_t i = 0; i < params.size(); ++i) {
    sqlite3_bind_int64(raw, static_cast<int>(i + 1), params[i]);
  }
  std::vector<StoredChange> out;
  int rc;
  while ((rc = sqlite3_step(raw)) == SQLITE_ROW) {
    StoredChange c;
    c.row = sqlite3_column_int64(raw, 0);
    msg::Alarm& a = c.alarm;
    a.monitor_run(ColumnText(raw, 1));
    a.alarm_id(ColumnText(raw, 2));
    a.seq(static_cast<std::uint64_t>(sqlite3_column_int64(raw, 3)));
    a.event(ColumnText(raw, 4));
    a.level(static_cast<msg::AlarmLevel>(sqlite3_column_int(raw, 5)));
    a.state(static_cast<msg::AlarmState>(sqlite3_column_int(raw, 6)));
    a.platoon_id(static_cast<std::uint32_t>(sqlite3_column_int64(raw, 7)));
    a.spacing(sqlite3_column_int(raw, 8));
    a.vehicle(sqlite3_column_int(raw, 9));
    a.component_name(ColumnText(raw, 10));
    a.residual(ColumnText(raw, 11));
    a.value(ColumnDouble(raw, 12));
    a.threshold(ColumnDouble(raw, 13));
    a.onset_s(ColumnDouble(raw, 14));
    a.t_s(ColumnDouble(raw, 15));
    a.reason(ColumnText(raw, 16));
    a.message(ColumnText(raw, 17));
    a.source_stamp_ns(sqlite3_column_int64(raw, 18));
    c.received_unix_ms = sqlite3_column_int64(raw, 19);
    c.acknowledged = sqlite3_column_int(raw, 20) != 0;
    out.push_back(std::move(c));
  }
  if (rc != SQLITE_DONE) throw StoreError(path_ + ": " + sqlite3_errmsg(db_));
  return out;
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
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db_,
                         "SELECT alarm_id, operator, unix_ms FROM alarm_ack WHERE unix_ms >= ?1 "
                         "ORDER BY unix_ms",
                         -1, &raw, nullptr) != SQLITE_OK) {
    throw StoreError(path_ + ": " + sqlite3_errmsg(db_));
  }
  Stmt s(raw);
  sqlite3_bind_int64(raw, 1, since_unix_ms);
  std::vector<StoredAck> out;
  int rc;
  while ((rc = sqlite3_step(raw)) == SQLITE_ROW) {
    out.push_back({ColumnText(raw, 0), ColumnText(raw, 1), sqlite3_column_int64(raw, 2)});
  }
  if (rc != SQLITE_DONE) throw StoreError(path_ + ": " + sqlite3_errmsg(db_));
  return out;
}

std::optional<std::string> AlarmStore::ResolveAlarm(const std::string& id_or_row) const {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db_,
                         "SELECT alarm_id FROM alarm_change WHERE alarm_id = ?1 OR "
                         "CAST(row AS TEXT) = ?1 ORDER BY alarm_id = ?1 DESC LIMIT 1",
                         -1, &raw, nullptr) != SQLITE_OK) {
    throw StoreError(path_ + ": " + sqlite3_errmsg(db_));
  }
  Stmt s(raw);
  sqlite3_bind_text(raw, 1, id_or_row.c_str(), -1, SQLITE_TRANSIENT);
  if (sqlite3_step(raw) == SQLITE_ROW) return ColumnText(raw, 0);
  return std::nullopt;
}

std::int64_t AlarmStore::Count() const {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db_, "SELECT COUNT(*) FROM alarm_change", -1, &raw, nullptr) !=
      SQLITE_OK) {
    throw StoreError(path_ + ": " + sqlite3_errmsg(db_));
  }
  Stmt s(raw);
  sqlite3_step(raw);
  return sqlite3_column_int64(raw, 0);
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
                                  "': expected Unix seconds or YYYY-MM-DDTHH:MM:SS (UTC)");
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
  char* end = nullptr;
  const double secs = std::strtod(s.c_str(), &end);
  if (!s.empty() && end != s.c_str() && *end == '\0' && std::isfinite(secs)) {
    return static_cast<std::int64_t>(std::llround(secs * 1000.0));
  }
  std::tm tm{};
  std::istringstream in(s);
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) return std::nullopt;
  in >> std::ws;
  if (in.peek() == 'Z') in.get();
  if (in.peek() != std::char_traits<char>::eof()) return std::nullopt;
  return static_cast<std::int64_t>(timegm(&tm)) * 1000;
}

}  // namespace fdi::services
