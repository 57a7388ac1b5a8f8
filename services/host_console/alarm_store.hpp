#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fdiPubSubTypes.h"

namespace SQLite {
class Database;
class Statement;
}  // namespace SQLite

namespace fdi::services {

/// The alarm history file could not be opened, failed its integrity check, or a statement
/// failed. what() names the file.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One stored alarm state change.
struct StoredChange {
  std::int64_t row = 0;
  msg::Alarm alarm;
  std::int64_t received_unix_ms = 0;
  bool acknowledged = false;
  std::string ack_operator{};  ///< Who acknowledged it first since it was received ("" if none).
};

/// Which stored changes History() returns: received in [since, until] (Unix ms, inclusive),
/// of the given levels (all if empty), at most `limit` (the newest ones if `newest_first`).
struct HistoryQuery {
  std::optional<std::int64_t> since_unix_ms;
  std::optional<std::int64_t> until_unix_ms;
  std::vector<msg::AlarmLevel> levels;
  std::optional<std::int64_t> limit;
  bool newest_first = false;
};

/// One stored acknowledgement.
struct StoredAck {
  std::string alarm_id;
  std::string operator_name;
  std::int64_t unix_ms = 0;
};

/// The wire form of an acknowledgement (fdi/alarm_ack).
msg::AlarmAck ToMessage(const StoredAck& ack);

/// The console's durable alarm history: one SQLite file in WAL mode, one row per alarm state
/// change, unique on (monitor run, alarm id, seq) so that a redelivered change (a restarted
/// console gets the TRANSIENT_LOCAL history again) is stored once. Checked with
/// PRAGMA integrity_check when opened; a history written before a column existed gets it
/// added. Events are stored by name (decision::ToString), so the file reads the same
/// whatever the wire enum's numbering.
class AlarmStore {
 public:
  /// @throws StoreError if the file cannot be opened or created, or fails the check.
  explicit AlarmStore(const std::string& path, bool read_only = false);
  ~AlarmStore();
  AlarmStore(const AlarmStore&) = delete;
  AlarmStore& operator=(const AlarmStore&) = delete;

  /// Stores a change; returns its row, or nullopt if it was already there (redelivery).
  std::optional<std::int64_t> Insert(const msg::Alarm& a, std::int64_t received_unix_ms);
  /// Stores an acknowledgement; returns false if it was already there (idempotent).
  bool InsertAck(const std::string& alarm_id, const std::string& operator_name,
                 std::int64_t unix_ms);
  /// The changes `q` selects, in the order received (or newest first).
  std::vector<StoredChange> History(const HistoryQuery& q) const;
  /// Every change of the newest monitor run of each platoon, in the order received: what the
  /// operators' alarm board is made of when a console starts.
  std::vector<StoredChange> LatestRunChanges() const;
  /// Every acknowledgement at or after `since_unix_ms`, oldest first.
  std::vector<StoredAck> Acks(std::int64_t since_unix_ms) const;
  /// The alarm id of a history row, or of an alarm id that has changes.
  std::optional<std::string> ResolveAlarm(const std::string& id_or_row) const;
  std::int64_t Count() const;

 private:
  /// Runs `body`, turning an SQLite failure into a StoreError naming the file.
  template <class Body>
  auto Guarded(Body&& body) const -> decltype(body());
  std::vector<StoredChange> Select(const std::string& where_and_order,
                                   const std::vector<std::int64_t>& params) const;
  std::string path_;
  std::unique_ptr<SQLite::Database> db_;
};

/// The query of text options (`--since`, `--until`, `--level`, `?limit=`): times as
/// ParseTimeMs takes them, levels comma-separated names (system, component, communication,
/// data), limit 1..10000. @throws std::invalid_argument naming the option and the bad value.
HistoryQuery MakeHistoryQuery(const std::optional<std::string>& since,
                              const std::optional<std::string>& until,
                              const std::optional<std::string>& levels,
                              const std::optional<std::string>& limit);

/// A time given as Unix seconds ("1767225600.5") or an ISO-8601 UTC time
/// ("2026-01-31T12:00:00"), in Unix ms; nullopt if it is neither, or outside
/// 1970-01-01 .. 9999-12-31T23:59:59 UTC (0 .. 253402300799 s; NaN, ±Inf, 1e300 included).
std::optional<std::int64_t> ParseTimeMs(const std::string& s);

}  // namespace fdi::services
