#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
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
///
/// A monitor restart: the alarms of the run it ended are closed, never left active.
/// BeginRun gives the changes that record it — each alarm still active in the old run, closed
/// as monitor_restarted, and the restart itself (p<P>/monitor) — which the console stores in
/// its history and applies like the monitor's own. Closed but unacknowledged, they stay on the
/// board until an operator acknowledges them (ISA-18.2: cleared_unacknowledged); the new run
/// raises again what its own warm-up finds.
class AlarmBoard {
 public:
  /// Rebuilds the board from the store (AlarmStore::LatestRunChanges and Acks).
  void Load(const AlarmStore& store);
  /// The changes that record `run` replacing the run the board shows for `platoon`, to be
  /// stored and applied in their order: the restart (alarm id p<P>/monitor), then one per
  /// alarm of the old run still active (its id and fields, event monitor_restarted, state
  /// cleared, in the new run with seq 0: the monitor numbers from 1). `t_s`: the new run's
  /// simulation time. Empty when `run` is the board's run or one it ended (a late change); when
  /// the platoon has no run yet, `run` becomes its run and nothing is closed.
  std::vector<msg::Alarm> BeginRun(std::uint32_t platoon, const std::string& run, double t_s);
  /// Applies a newly stored change and returns its entry; nullptr for a late change of a run
  /// the board ended (history only). A change of another run switches the platoon's run as
  /// BeginRun does, without closing anything (sets `*new_run`).
  const BoardEntry* Apply(const StoredChange& c, bool* new_run = nullptr);
  /// Acknowledges the current activation of `alarm_id` if the acknowledgement is not older
  /// than it. Returns the entry if it changed, nullptr otherwise (unknown alarm, already
  /// acknowledged, or an acknowledgement of an earlier activation).
  const BoardEntry* Acknowledge(const StoredAck& ack);
  /// nullptr if the alarm is not on the board.
  const BoardEntry* Find(const std::string& alarm_id) const;
  const std::map<std::string, BoardEntry>& entries() const { return entries_; }

 private:
  /// Makes `run` the platoon's run: the old one ended, its cleared and acknowledged alarms
  /// dropped from the board (the others stay until closed and acknowledged).
  void SwitchRun(std::uint32_t platoon, const std::string& run);

  std::map<std::string, BoardEntry> entries_;
  std::map<std::uint32_t, std::string> run_of_platoon_;
  std::map<std::uint32_t, std::set<std::string>> ended_runs_;
};

}  // namespace fdi::services
