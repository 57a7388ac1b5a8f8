#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fdiPubSubTypes.h"
#include "history_query.hpp"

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

/// Another process held the file locked (SQLITE_BUSY, SQLITE_LOCKED: its write transaction)
/// for longer than the busy timeout. Nothing was written; the same write may succeed later.
class StoreBusyError : public StoreError {
 public:
  using StoreError::StoreError;
};

/// A read-only open found an SQLite database that is not a console history (no alarm_change
/// table). Nothing was written to it.
class NotAHistoryError : public StoreError {
 public:
  using StoreError::StoreError;
};

/// How long a write waits for another process's lock on the file before StoreBusyError.
inline constexpr std::chrono::milliseconds kDefaultBusyTimeout{5000};

/// How an AlarmStore opens its file.
enum class StoreAccess {
  kWrite,     ///< The console: creates the file, its schema and WAL mode.
  kRead,      ///< A reader beside a running console (the web console): SQLITE_OPEN_READONLY.
  kReadOnce,  ///< One look (`history`): kRead, immutable when no one has the file open.
};

/// One stored alarm state change.
struct StoredChange {
  std::int64_t row = 0;
  msg::Alarm alarm;
  std::int64_t received_unix_ms = 0;
  bool acknowledged = false;
  std::string ack_operator{};  ///< Who acknowledged it first since it was received ("" if none).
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
///
/// Read-only (`history`, the web console's reads) it never writes: no schema, no journal mode,
/// no added column (an older history reads with the column's default); a file without the
/// alarm_change table is refused (NotAHistoryError). Read once (kReadOnce), a file with no
/// -wal or -journal beside it (no one has it open) is read as immutable: no lock, no -wal or
/// -shm made beside it (a long-lived reader may not: a console could open the file after it).
/// Writes wait up to `busy_timeout` for another process's lock (StoreBusyError after it:
/// HistoryWriter holds them meanwhile).
class AlarmStore {
 public:
  /// @throws StoreError if the file cannot be opened or created (the message says why:
  /// permission, read-only, not an SQLite database, locked), fails the check, or — to write —
  /// is read-only for this user; NotAHistoryError (read-only) if it has no alarm_change table.
  AlarmStore(const std::string& path, StoreAccess access,
             std::chrono::milliseconds busy_timeout = kDefaultBusyTimeout);
  /// kRead if `read_only`, else kWrite.
  explicit AlarmStore(const std::string& path, bool read_only = false,
                      std::chrono::milliseconds busy_timeout = kDefaultBusyTimeout);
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
  const std::string& path() const { return path_; }
  std::chrono::milliseconds busy_timeout() const { return busy_timeout_; }
  void set_busy_timeout(std::chrono::milliseconds timeout);

 private:
  /// Opens `path_` (`uri`: an SQLite URI instead) and runs PRAGMA integrity_check.
  void Open(const std::string& uri, int flags);
  /// Runs `body`, turning an SQLite failure into a StoreError naming the file.
  template <class Body>
  auto Guarded(Body&& body) const -> decltype(body());
  /// The changes of alarm_change `c` that `where_and_order` selects (?1.. bound to `params`).
  std::vector<StoredChange> Select(const std::string& where_and_order,
                                   const std::vector<std::int64_t>& params) const;
  std::string path_;
  std::chrono::milliseconds busy_timeout_;
  std::unique_ptr<SQLite::Database> db_;
  std::string columns_;  ///< The SELECT list of alarm_change (defaults for missing columns).
};

}  // namespace fdi::services
