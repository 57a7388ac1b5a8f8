#include "alarm_change_columns.hpp"

#include <SQLiteCpp/SQLiteCpp.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "fdi/services/conversions.hpp"

namespace fdi::services {

namespace {

using Statement = SQLite::Statement;
using Column = SQLite::Column;

// A double column: NULL for a value that is not finite (NaN: absent), read back as NaN.
void BindDouble(Statement& s, int i, double v) {
  if (std::isfinite(v)) {
    s.bind(i, v);
  } else {
    s.bind(i);  // NULL
  }
}

double ColumnDouble(const Column& c) { return c.isNull() ? std::nan("") : c.getDouble(); }

// The candidates of an undetermined diagnosis as one TEXT: component names (which have no
// comma) joined by commas; "" for none.
std::string JoinCandidates(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ",") + n;
  return out;
}

std::vector<std::string> SplitCandidates(const std::string& text) {
  std::vector<std::string> out;
  std::size_t from = 0;
  while (from < text.size()) {
    const std::size_t comma = std::min(text.find(',', from), text.size());
    if (comma > from) out.push_back(text.substr(from, comma - from));
    from = comma + 1;
  }
  return out;
}

// Events are stored by name (decision::ToString), so the file reads the same whatever the wire
// enum's numbering.
void ReadEvent(const Column& c, StoredChange* out) {
  const std::string event = c.getString();
  const std::optional<decision::EventType> type = decision::ParseEventType(event);
  if (!type) {
    throw StoreError("row " + std::to_string(out->row) + " has an unknown event '" + event + "'");
  }
  out->alarm.event(ToAlarmEvent(*type));
}

const std::vector<AlarmChangeColumn> kColumns = {
    {"row", "INTEGER PRIMARY KEY", nullptr, nullptr,
     [](const Column& c, StoredChange* o) { o->row = c.getInt64(); }},
    {"monitor_run", "TEXT NOT NULL", nullptr,
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) { s.bind(i, a.monitor_run()); },
     [](const Column& c, StoredChange* o) { o->alarm.monitor_run(c.getString()); }},
    {"alarm_id", "TEXT NOT NULL", nullptr,
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) { s.bind(i, a.alarm_id()); },
     [](const Column& c, StoredChange* o) { o->alarm.alarm_id(c.getString()); }},
    {"seq", "INTEGER NOT NULL", nullptr,
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) {
       s.bind(i, static_cast<std::int64_t>(a.seq()));
     },
     [](const Column& c, StoredChange* o) {
       o->alarm.seq(static_cast<std::uint64_t>(c.getInt64()));
     }},
    {"event", "TEXT NOT NULL", nullptr,
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) {
       s.bind(i, EventName(a.event()));
     },
     ReadEvent},
    {"level", "INTEGER NOT NULL", nullptr,
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) {
       s.bind(i, static_cast<int>(a.level()));
     },
     [](const Column& c, StoredChange* o) {
       o->alarm.level(static_cast<msg::AlarmLevel>(c.getInt()));
     }},
    {"state", "INTEGER NOT NULL", nullptr,
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) {
       s.bind(i, static_cast<int>(a.state()));
     },
     [](const Column& c, StoredChange* o) {
       o->alarm.state(static_cast<msg::AlarmState>(c.getInt()));
     }},
    {"platoon", "INTEGER NOT NULL", nullptr,
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) {
       s.bind(i, static_cast<std::int64_t>(a.platoon_id()));
     },
     [](const Column& c, StoredChange* o) {
       o->alarm.platoon_id(static_cast<std::uint32_t>(c.getInt64()));
     }},
    {"spacing", "INTEGER NOT NULL", nullptr,
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) { s.bind(i, a.spacing()); },
     [](const Column& c, StoredChange* o) { o->alarm.spacing(c.getInt()); }},
    {"vehicle", "INTEGER NOT NULL", nullptr,
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) { s.bind(i, a.vehicle()); },
     [](const Column& c, StoredChange* o) { o->alarm.vehicle(c.getInt()); }},
    {"component", "TEXT NOT NULL", nullptr,
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) { s.bind(i, a.component_name()); },
     [](const Column& c, StoredChange* o) { o->alarm.component_name(c.getString()); }},
    {"residual", "TEXT NOT NULL", nullptr,
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) { s.bind(i, a.residual()); },
     [](const Column& c, StoredChange* o) { o->alarm.residual(c.getString()); }},
    {"value", "REAL", nullptr,
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) { BindDouble(s, i, a.value()); },
     [](const Column& c, StoredChange* o) { o->alarm.value(ColumnDouble(c)); }},
    {"threshold", "REAL", nullptr,
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) {
       BindDouble(s, i, a.threshold());
     },
     [](const Column& c, StoredChange* o) { o->alarm.threshold(ColumnDouble(c)); }},
    {"onset_s", "REAL", nullptr,
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) { BindDouble(s, i, a.onset_s()); },
     [](const Column& c, StoredChange* o) { o->alarm.onset_s(ColumnDouble(c)); }},
    {"t_s", "REAL", nullptr,
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) { BindDouble(s, i, a.t_s()); },
     [](const Column& c, StoredChange* o) { o->alarm.t_s(ColumnDouble(c)); }},
    {"reason", "TEXT NOT NULL", nullptr,
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) { s.bind(i, a.reason()); },
     [](const Column& c, StoredChange* o) { o->alarm.reason(c.getString()); }},
    {"message", "TEXT NOT NULL", nullptr,
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) { s.bind(i, a.message()); },
     [](const Column& c, StoredChange* o) { o->alarm.message(c.getString()); }},
    {"source_stamp_ns", "INTEGER NOT NULL", nullptr,
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) {
       s.bind(i, static_cast<std::int64_t>(a.source_stamp_ns()));
     },
     [](const Column& c, StoredChange* o) { o->alarm.source_stamp_ns(c.getInt64()); }},
    {"received_unix_ms", "INTEGER NOT NULL", nullptr,
     [](Statement& s, int i, const msg::Alarm&, std::int64_t received_unix_ms) {
       s.bind(i, received_unix_ms);
     },
     [](const Column& c, StoredChange* o) { o->received_unix_ms = c.getInt64(); }},
    // Added after the first schema: a correcting diagnosis names what it corrects.
    {"corrects_vehicle", "INTEGER NOT NULL", "-1",
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) {
       s.bind(i, a.corrects_vehicle());
     },
     [](const Column& c, StoredChange* o) { o->alarm.corrects_vehicle(c.getInt()); }},
    {"corrects_component", "TEXT NOT NULL", "''",
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) {
       s.bind(i, a.corrects_component());
     },
     [](const Column& c, StoredChange* o) { o->alarm.corrects_component(c.getString()); }},
    // Added later: an undetermined diagnosis's open candidates, comma-separated.
    {"candidates", "TEXT NOT NULL", "''",
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) {
       s.bind(i, JoinCandidates(a.candidates()));
     },
     [](const Column& c, StoredChange* o) { o->alarm.candidates(SplitCandidates(c.getString())); }},
    // Added later: a motorway's RSU that published the change, and a handover's former RSU.
    {"rsu", "TEXT NOT NULL", "''",
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) { s.bind(i, a.rsu()); },
     [](const Column& c, StoredChange* o) { o->alarm.rsu(c.getString()); }},
    {"from_rsu", "TEXT NOT NULL", "''",
     [](Statement& s, int i, const msg::Alarm& a, std::int64_t) { s.bind(i, a.from_rsu()); },
     [](const Column& c, StoredChange* o) { o->alarm.from_rsu(c.getString()); }},
};

// "name type[ DEFAULT d]", as CREATE TABLE and ALTER TABLE ADD COLUMN take it.
std::string Definition(const AlarmChangeColumn& c) {
  std::string d = std::string(c.name) + " " + c.sql_type;
  if (c.added_default != nullptr) d += std::string(" DEFAULT ") + c.added_default;
  return d;
}

}  // namespace

const std::vector<AlarmChangeColumn>& AlarmChangeColumns() { return kColumns; }

std::string AlarmChangeSchema() {
  std::string sql = "CREATE TABLE IF NOT EXISTS alarm_change (\n";
  for (const AlarmChangeColumn& c : kColumns) sql += "  " + Definition(c) + ",\n";
  return sql + "  UNIQUE (monitor_run, alarm_id, seq)\n);";
}

std::string AddAlarmChangeColumn(const AlarmChangeColumn& column) {
  return "ALTER TABLE alarm_change ADD COLUMN " + Definition(column);
}

std::string AlarmChangeInsert() {
  std::string names, values;
  int n = 0;
  for (const AlarmChangeColumn& c : kColumns) {
    if (c.bind == nullptr) continue;
    const char* comma = n++ > 0 ? ", " : "";
    names += comma + std::string(c.name);
    values += comma + ("?" + std::to_string(n));
  }
  return "INSERT OR IGNORE INTO alarm_change (" + names + ") VALUES (" + values + ")";
}

std::string AlarmChangeSelectList(const std::vector<std::string>& missing) {
  std::string list;
  for (const AlarmChangeColumn& c : kColumns) {
    if (!list.empty()) list += ", ";
    const bool absent = c.added_default != nullptr &&
                        std::find(missing.begin(), missing.end(), c.name) != missing.end();
    list += absent ? std::string(c.added_default) + " AS " + c.name : std::string(c.name);
  }
  return list;
}

void BindChange(SQLite::Statement& insert, const msg::Alarm& a, std::int64_t received_unix_ms) {
  int index = 0;
  for (const AlarmChangeColumn& c : kColumns) {
    if (c.bind != nullptr) c.bind(insert, ++index, a, received_unix_ms);
  }
}

void ReadChange(const SQLite::Statement& select, StoredChange* out) {
  for (std::size_t i = 0; i < kColumns.size(); ++i) {
    kColumns[i].read(select.getColumn(static_cast<int>(i)), out);
  }
}

}  // namespace fdi::services
