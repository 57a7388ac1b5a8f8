#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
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
  std::vector<StoredChange> Select(const std::string& where_and_order,
                                   const std::vector<std::int64_t>& params) const;
  std::string path_;
  std::chrono::milliseconds busy_timeout_;
  std::unique_ptr<SQLite::Database> db_;
  std::string columns_;  ///< The SELECT list of alarm_change (defaults for missing columns).
};

/// HistoryWriter's bound. Defaults: at most 10000 writes held (≈ 100 s of a platoon in
/// trouble; some MB); while the file is locked, each retry waits 100 ms for it.
struct HistoryWriterOptions {
  std::size_t max_held = 10000;
  std::chrono::milliseconds retry_busy_timeout{100};
};

/// The console's writes to its AlarmStore — changes and acknowledgements, in the order they
/// came — none lost to a file that another process holds locked (issue #13: the console
/// exited at the first alarm). A write waits the store's busy timeout for the lock; a write
/// that still finds the file locked is held in memory with every later one (Add then only
/// holds), and they are retried, oldest first, at each Flush, which then waits only
/// `retry_busy_timeout`, so that the console's loop goes on. Held too many, it gives up:
/// StoreError naming the file, how long it has been locked and how many writes are held
/// (held() lists them, so that the caller can say what was not stored).
class HistoryWriter {
 public:
  /// A write that is held or done.
  struct Write {
    std::optional<msg::Alarm> change;  ///< A change, or else `ack`.
    std::int64_t received_unix_ms = 0;
    StoredAck ack;
  };
  explicit HistoryWriter(AlarmStore* store, HistoryWriterOptions options = {});

  /// Stores `a` after what is held. Returns the changes stored now, oldest first (new ones
  /// only: a redelivered change is not among them): `a` with its row unless the file is still
  /// locked. @throws StoreError (not StoreBusyError) as Flush.
  std::vector<StoredChange> AddChange(const msg::Alarm& a, std::int64_t received_unix_ms);
  /// Stores an acknowledgement after what is held: whether it was new to the store, nullopt
  /// if it is held. The changes that were stored first are left for the next Flush.
  std::optional<bool> AddAck(const StoredAck& ack);
  /// Retries what is held; returns the changes stored (as AddChange). @throws StoreError for
  /// another failure than a lock, or with more than `max_held` writes held.
  std::vector<StoredChange> Flush();
  /// The last Flush, waiting up to the store's own busy timeout once more. @throws StoreError
  /// if writes are still held (held() lists them), or as Flush.
  std::vector<StoredChange> Finish();
  const std::deque<Write>& held() const { return held_; }

 private:
  /// Writes the oldest held write; false if the file is locked.
  bool WriteOldest(std::vector<StoredChange>* stored, std::optional<bool>* ack_new);
  /// After writing: the end of a lock (the busy timeout restored), the bound.
  void EndTurn();

  AlarmStore* store_;
  HistoryWriterOptions options_;
  std::chrono::milliseconds busy_timeout_;  ///< The store's own, restored when unlocked.
  std::deque<Write> held_;
  std::optional<std::chrono::steady_clock::time_point> locked_since_;
  std::chrono::steady_clock::time_point next_warning_{};
  std::vector<StoredChange> stored_;  ///< Stored by AddAck, returned by the next call.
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
