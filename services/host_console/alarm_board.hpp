#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "alarm_store.hpp"

namespace fdi::services {

/// The alarm states operators work with (ISA-18.2 / IEC 62682, DESIGN §6): an alarm is raised
/// unacknowledged; acknowledging it keeps it active; when it returns to normal it stays visible
/// until acknowledged (cleared_unacknowledged); cleared and acknowledged, it is back to normal.
enum class IsaState { kUnacknowledged, kAcknowledged, kClearedUnacknowledged, kCleared };

/// "unacknowledged", "acknowledged", "cleared_unacknowledged", "cleared".
const char* IsaStateName(IsaState s);

/// How urgent an alarm is for operators: a diagnosis and a silent vehicle are critical, a
/// system alarm high, a component alarm medium, refused data low.
const char* SeverityName(const msg::Alarm& a);

/// One alarm (one alarm id) as the board shows it.
struct BoardEntry {
  StoredChange latest;              ///< Its latest stored change.
  std::int64_t raised_unix_ms = 0;  ///< When its current activation was received.
  std::optional<StoredAck> ack;     ///< The acknowledgement of the current activation.

  /// A diagnosis is latched: it has no return to normal of its own.
  bool active() const;
  bool acknowledged() const { return ack.has_value(); }
  IsaState state() const;
};

/// The operators' alarm board: the current state of every alarm of the newest monitor run of
/// each platoon, built from the stored changes and acknowledgements (so a restarted console
/// shows what it showed before). Not thread-safe: the console's main loop owns it.
class AlarmBoard {
 public:
  /// Rebuilds the board from the store (AlarmStore::LatestRunChanges and Acks).
  void Load(const AlarmStore& store);
  /// Applies a newly stored change. A change of a new monitor run of its platoon first clears
  /// that platoon's alarms of the old run (and sets `*new_run`). Returns the entry.
  const BoardEntry& Apply(const StoredChange& c, bool* new_run = nullptr);
  /// Acknowledges the current activation of `alarm_id` if the acknowledgement is not older
  /// than it. Returns the entry if it changed, nullptr otherwise (unknown alarm, already
  /// acknowledged, or an acknowledgement of an earlier activation).
  const BoardEntry* Acknowledge(const StoredAck& ack);
  /// nullptr if the alarm is not on the board.
  const BoardEntry* Find(const std::string& alarm_id) const;
  const std::map<std::string, BoardEntry>& entries() const { return entries_; }

 private:
  std::map<std::string, BoardEntry> entries_;
  std::map<std::uint32_t, std::string> run_of_platoon_;
};

}  // namespace fdi::services
