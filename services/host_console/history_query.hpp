#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fdiPubSubTypes.h"

namespace fdi::services {

/// Which stored changes AlarmStore::History() returns: received in [since, until] (Unix ms,
/// inclusive), of the given levels (all if empty), at most `limit` (the newest ones if
/// `newest_first`).
struct HistoryQuery {
  std::optional<std::int64_t> since_unix_ms;
  std::optional<std::int64_t> until_unix_ms;
  std::vector<msg::AlarmLevel> levels;
  std::optional<std::int64_t> limit;
  bool newest_first = false;
};

/// The most history rows one read may ask for, and the web API's default when it names no
/// limit: 500 rows are ≈ 310 kB of JSON (1000 answered 618 kB). A larger limit is refused, not
/// cut short unseen. `host_console history` names no limit: it prints every row selected.
inline constexpr std::int64_t kMaxHistoryRows = 500;

/// The query of text options (`--since`, `--until`, `--level`; the web API's `?since=`,
/// `&until=`, `&level=`, `&limit=`): times as ParseTimeMs takes them, levels comma-separated
/// names (system, component, communication, data), limit decimal digits in
/// 1..kMaxHistoryRows (none given: no limit). @throws fdi::InvalidArgument naming the option
/// and the bad value.
HistoryQuery MakeHistoryQuery(const std::optional<std::string>& since,
                              const std::optional<std::string>& until,
                              const std::optional<std::string>& levels,
                              const std::optional<std::string>& limit);

/// A time given as Unix seconds ("1767225600.5") or an ISO-8601 UTC time
/// ("2026-01-31T12:00:00"), in Unix ms; nullopt if it is neither, or outside
/// 1970-01-01 .. 9999-12-31T23:59:59 UTC (0 .. 253402300799 s; NaN, ±Inf, 1e300 included).
std::optional<std::int64_t> ParseTimeMs(const std::string& s);

}  // namespace fdi::services
