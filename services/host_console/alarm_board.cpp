#include "alarm_board.hpp"

#include "fdi/services/conversions.hpp"

namespace fdi::services {

const char* IsaStateName(IsaState s) {
  switch (s) {
    case IsaState::kUnacknowledged:
      return "unacknowledged";
    case IsaState::kAcknowledged:
      return "acknowledged";
    case IsaState::kClearedUnacknowledged:
      return "cleared_unacknowledged";
    case IsaState::kCleared:
      return "cleared";
  }
  return "unknown";
}

const char* SeverityName(const msg::Alarm& a) {
  if (decision::IsDiagnosis(ToEventType(a.event())) || a.level() == msg::LEVEL_COMMUNICATION) {
    return "critical";
  }
  switch (a.level()) {
    case msg::LEVEL_SYSTEM:
      return "high";
    case msg::LEVEL_COMPONENT:
      return "medium";
    default:
      return "low";
  }
}

bool BoardEntry::active() const {
  return decision::IsDiagnosis(ToEventType(latest.alarm.event())) ||
         latest.alarm.state() == msg::STATE_RAISED;
}

IsaState BoardEntry::state() const {
  if (active()) return acknowledged() ? IsaState::kAcknowledged : IsaState::kUnacknowledged;
  return acknowledged() ? IsaState::kCleared : IsaState::kClearedUnacknowledged;
}

void AlarmBoard::Load(const AlarmStore& store) {
  entries_.clear();
  run_of_platoon_.clear();
  std::optional<std::int64_t> oldest;
  for (const StoredChange& c : store.LatestRunChanges()) {
    Apply(c);
    if (!oldest || c.received_unix_ms < *oldest) oldest = c.received_unix_ms;
  }
  if (!oldest) return;
  for (const StoredAck& k : store.Acks(*oldest)) Acknowledge(k);
}

const BoardEntry& AlarmBoard::Apply(const StoredChange& c, bool* new_run) {
  const std::uint32_t platoon = c.alarm.platoon_id();
  auto run = run_of_platoon_.find(platoon);
  const bool changed_run = run == run_of_platoon_.end() || run->second != c.alarm.monitor_run();
  if (new_run) *new_run = changed_run && run != run_of_platoon_.end();
  if (changed_run) {
    // A new monitor run of this platoon: the old run's alarms are history now.
    for (auto it = entries_.begin(); it != entries_.end();) {
      it = it->second.latest.alarm.platoon_id() == platoon ? entries_.erase(it) : std::next(it);
    }
    run_of_platoon_[platoon] = c.alarm.monitor_run();
  }
  BoardEntry& e = entries_[c.alarm.alarm_id()];
  const bool was_active = !e.latest.alarm.alarm_id().empty() && e.active();
  e.latest = c;
  // A raise starts a new activation, which needs its own acknowledgement; so does a first
  // change that is a clear (its raise was never seen).
  if (c.alarm.state() == msg::STATE_RAISED || (!was_active && e.raised_unix_ms == 0)) {
    e.raised_unix_ms = c.received_unix_ms;
    e.ack.reset();
  }
  return e;
}

const BoardEntry* AlarmBoard::Acknowledge(const StoredAck& ack) {
  auto it = entries_.find(ack.alarm_id);
  if (it == entries_.end()) return nullptr;
  BoardEntry& e = it->second;
  if (e.ack || ack.unix_ms < e.raised_unix_ms) return nullptr;
  e.ack = ack;
  return &e;
}

const BoardEntry* AlarmBoard::Find(const std::string& alarm_id) const {
  auto it = entries_.find(alarm_id);
  return it == entries_.end() ? nullptr : &it->second;
}

}  // namespace fdi::services
