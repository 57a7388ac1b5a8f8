#include "alarm_board.hpp"

#include "fdi/services/alarm_id.hpp"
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

void AlarmBoard::SwitchRun(std::uint32_t platoon, const std::string& run) {
  auto old = run_of_platoon_.find(platoon);
  if (old != run_of_platoon_.end()) ended_runs_[platoon].insert(old->second);
  run_of_platoon_[platoon] = run;
  for (auto it = entries_.begin(); it != entries_.end();) {
    const bool done =
        it->second.latest.alarm.platoon_id() == platoon && it->second.state() == IsaState::kCleared;
    it = done ? entries_.erase(it) : std::next(it);
  }
}

std::vector<msg::Alarm> AlarmBoard::BeginRun(std::uint32_t platoon, const std::string& run,
                                             double t_s) {
  auto current = run_of_platoon_.find(platoon);
  if (current == run_of_platoon_.end()) {
    run_of_platoon_[platoon] = run;
    return {};
  }
  if (current->second == run || ended_runs_[platoon].count(run)) return {};
  const std::string old_run = current->second;
  std::vector<msg::Alarm> closing;
  for (const auto& [id, e] : entries_) {
    if (e.latest.alarm.platoon_id() != platoon || !e.active()) continue;
    msg::Alarm a = e.latest.alarm;
    a.monitor_run(run);
    a.seq(0);
    a.event(msg::EVENT_MONITOR_RESTARTED);
    a.state(msg::STATE_CLEARED);
    a.t_s(t_s);
    a.reason("monitor_restart");
    a.message("ended by a monitor restart (run " + old_run + " replaced by " + run +
              "); was: " + e.latest.alarm.message());
    closing.push_back(std::move(a));
  }
  decision::FdiEvent e;
  e.t_s = t_s;
  e.type = decision::EventType::kMonitorRestarted;
  e.level = decision::EventLevel::kSystem;
  e.reason = "monitor_restart";
  e.message = "monitor run " + run + " replaced run " + old_run + ": " +
              std::to_string(closing.size()) + " active alarm(s) of the old run closed";
  msg::Alarm restart;
  FillAlarm(e, platoon, &restart);
  restart.alarm_id(AlarmIdOf(static_cast<int>(platoon), e));
  restart.monitor_run(run);
  restart.seq(0);
  closing.insert(closing.begin(), std::move(restart));
  SwitchRun(platoon, run);
  return closing;
}

const BoardEntry* AlarmBoard::Apply(const StoredChange& c, bool* new_run) {
  const std::uint32_t platoon = c.alarm.platoon_id();
  if (new_run) *new_run = false;
  auto run = run_of_platoon_.find(platoon);
  if (run == run_of_platoon_.end()) {
    run_of_platoon_[platoon] = c.alarm.monitor_run();
  } else if (run->second != c.alarm.monitor_run()) {
    if (ended_runs_[platoon].count(c.alarm.monitor_run())) return nullptr;  // late: history only
    SwitchRun(platoon, c.alarm.monitor_run());
    if (new_run) *new_run = true;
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
  return &e;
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
