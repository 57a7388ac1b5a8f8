#include "history_command.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>

#include "fdi/common/error.hpp"
#include "fdi/services/runtime.hpp"
#include "history_query.hpp"
#include "terminal_view.hpp"
#include "web_json.hpp"

namespace fdi::services {

std::string HistoryTextLine(const StoredChange& c) {
  const std::time_t secs = static_cast<std::time_t>(c.received_unix_ms / 1000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tm);
  char row[32];
  std::snprintf(row, sizeof row, "%5lld", static_cast<long long>(c.row));
  return std::string(row) + " " + when + " " + DescribeChange(c.alarm) +
         (c.acknowledged ? "  [ack]" : "");
}

int PrintHistory(const std::string& db, const HistoryOptions& options) {
  // Whether it is there (an unreadable file is, and AlarmStore says why it cannot be read).
  std::error_code missing;
  if (!std::filesystem::exists(db, missing)) {
    spdlog::error("{}: no alarm history there (--db names the console's SQLite file)", db);
    return kExitBadInput;
  }
  HistoryQuery query;
  try {
    // No limit: the command prints every change selected.
    query = MakeHistoryQuery(options.since, options.until, options.levels, std::nullopt);
  } catch (const InvalidArgument& e) {
    spdlog::error("history: {}", e.what());
    return kExitBadInput;
  }
  // Read-only (SQLITE_OPEN_READONLY): history never writes, not even to a file that is not a
  // history (it must not add the console's tables nor switch the file to WAL).
  std::unique_ptr<AlarmStore> opened;
  try {
    opened = std::make_unique<AlarmStore>(db, StoreAccess::kReadOnce);
  } catch (const NotAHistoryError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  for (const StoredChange& c : opened->History(query)) {
    const std::string line = options.json ? ChangeJsonLine(c) : HistoryTextLine(c);
    std::printf("%s\n", line.c_str());
  }
  return kExitOk;
}

}  // namespace fdi::services
