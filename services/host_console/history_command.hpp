#pragma once

#include <optional>
#include <string>

#include "alarm_store.hpp"

namespace fdi::services {

/// What `host_console history` prints: the changes received since / until (Unix seconds or an
/// ISO-8601 UTC time, 2026-01-31T12:00:00) of the given levels (comma-separated), every one
/// of them (no limit: MakeHistoryQuery).
struct HistoryOptions {
  std::optional<std::string> since, until, levels;
  bool json = false;
};

/// `host_console history`: prints the stored changes, oldest first (text: HistoryTextLine, or
/// one JSON line per change with the fields of `fdi diagnose --events` plus alarm_id, state,
/// seq, platoon, received_unix_ms, acknowledged). Reads the file once, read-only
/// (StoreAccess::kReadOnce). kExitBadInput (logged): no such file, a bad option, a file that
/// is not a history. @throws StoreError (exit 1) if it cannot be read.
int PrintHistory(const std::string& db, const HistoryOptions& options);

/// One change of `history`'s text: its row (width 5), when it was received
/// (YYYY-MM-DDTHH:MM:SSZ), DescribeChange, and "  [ack]" if it is acknowledged.
std::string HistoryTextLine(const StoredChange& c);

}  // namespace fdi::services
