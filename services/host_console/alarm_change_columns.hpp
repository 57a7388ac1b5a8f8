#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "alarm_store.hpp"
#include "fdiPubSubTypes.h"

namespace SQLite {
class Column;
class Statement;
}  // namespace SQLite

namespace fdi::services {

/// One column of the history's alarm_change table: the one place that says its name, its SQL
/// type, and how a change is bound to it (INSERT) and read from it (SELECT). The schema, the
/// INSERT, the SELECT list and the reading of a row are all made from AlarmChangeColumns(),
/// so that they cannot disagree.
struct AlarmChangeColumn {
  using Bind = void (*)(SQLite::Statement& s, int index, const msg::Alarm& a,
                        std::int64_t received_unix_ms);
  using Read = void (*)(const SQLite::Column& c, StoredChange* out);

  const char* name;
  const char* sql_type;  ///< As CREATE TABLE takes it ("TEXT NOT NULL"), without the default.
  /// A column added after the first schema: its DEFAULT (SQL), which an older file gets by
  /// ALTER TABLE when the console opens it, and a read-only open reads in its place; nullptr
  /// for a column of the first schema.
  const char* added_default;
  Bind bind;  ///< nullptr: not inserted (row: SQLite numbers it).
  Read read;
};

/// Every column of alarm_change, in the order of the table and of the SELECT list.
const std::vector<AlarmChangeColumn>& AlarmChangeColumns();

/// CREATE TABLE IF NOT EXISTS alarm_change (every column; UNIQUE (monitor_run, alarm_id, seq):
/// a redelivered change is stored once).
std::string AlarmChangeSchema();

/// ALTER TABLE alarm_change ADD COLUMN for an added column (its type and default).
std::string AddAlarmChangeColumn(const AlarmChangeColumn& column);

/// INSERT OR IGNORE INTO alarm_change (the bound columns) VALUES (?1, ...): BindChange's
/// parameters.
std::string AlarmChangeInsert();

/// The SELECT list of alarm_change: every column, those named in `missing` (added columns an
/// older file lacks) as their default. ReadChange reads it from column 0.
std::string AlarmChangeSelectList(const std::vector<std::string>& missing = {});

/// Binds `a`, received at `received_unix_ms`, to AlarmChangeInsert()'s parameters.
void BindChange(SQLite::Statement& insert, const msg::Alarm& a, std::int64_t received_unix_ms);

/// The change of the current row of a statement that selects AlarmChangeSelectList() first.
/// @throws StoreError "row N has an unknown event 'E'" (the caller names the file).
void ReadChange(const SQLite::Statement& select, StoredChange* out);

}  // namespace fdi::services
