#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fdiPubSubTypes.h"

struct sqlite3;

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
};

/// The console's durable alarm history: one SQLite file in WAL mode, one row per alarm state
/// change, unique on (monitor run, alarm id, seq) so that a redelivered change (a restarted
/// console gets the TRANSIENT_LOCAL history again) is stored once. Checked with
/// PRAGMA integrity_check when opened.
class AlarmStore {
 public:
  /// @throws StoreError if the file cannot be opened or created, or fails the check.
  explicit AlarmStore(const std::string& path, bool read_only = false);
  ~AlarmStore();
  AlarmStore(const AlarmStore&) = delete;
  AlarmStore& operator=(const AlarmStore&) = delete;

  /// Stores a change; returns false if it was already there (redelivery).
  bool Insert(const msg::Alarm& a, std::int64_t received_unix_ms);
  /// Stores an acknowledgement (idempotent).
  void InsertAck(const std::string& alarm_id, const std::string& operator_name,
                 std::int64_t unix_ms);
  /// Every change received at or after `since_unix_ms`, in the order received.
  std::vector<StoredChange> History(std::optional<std::int64_t> since_unix_ms) const;
  /// The alarm id of a history row, or of an alarm id that has changes.
  std::optional<std::string> ResolveAlarm(const std::string& id_or_row) const;
  std::int64_t Count() const;

 private:
  void Exec(const std::string& sql) const;
  std::string path_;
  sqlite3* db_ = nullptr;
};

}  // namespace fdi::services
