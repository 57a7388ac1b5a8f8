#pragma once

#include <chrono>
#include <cstdint>
#include <optional>

#include "fault_commands.hpp"
#include "fdi/services/clock_service.hpp"
#include "fdi/services/dds_node.hpp"
#include "fdi/services/listeners.hpp"
#include "fdi/services/platoon_schedule.hpp"
#include "tick_zero.hpp"

namespace fdi::services {

/// A vehicle agent's side of the platoon's start agreement over fdi/platoon_start (tick_zero.hpp
/// says how the agents agree): tick 0 from --epoch, else from another agent's announcement,
/// else decided (vehicle 0) or taken from this agent's own clock (with a warning); then
/// followed by the platoon's schedule and announced under this agent's key with the platoon's
/// fault log, again whenever the log grows. The others' announcements carry their fault logs,
/// merged into this agent's (FaultCommands::Merge).
///
/// Every time here is the platoon clock (PlatoonClock): the agent that decides tick 0 keeps
/// it — vehicle 0, unless it finds the platoon running (it restarted) — and the others follow
/// it through `clocks` before they adopt a tick 0. An agent that finds no platoon clock within
/// the discovery timeout keeps its own (with a warning, as it takes its own tick 0). A host
/// whose realtime clock is more than kMaxHostOffsetS off the platoon clock is refused.
class StartAgreement {
 public:
  using Clock = std::chrono::steady_clock;
  struct Options {
    int platoon = 0;
    int vehicle = 0;
    int vehicles = 1;
    LocalRun run;
    std::optional<std::int64_t> epoch_unix_ms;  ///< --epoch
    double start_lead_s = 1.0;                  ///< vehicle 0's lead, 0..kMaxStartLeadS
    double discovery_timeout_s = 10.0;
  };

  /// Creates the reader of fdi/platoon_start on `node` with `reader_events` (which outlives the
  /// node's entities, like `node`, `waker`, `faults` and `schedule` outlive this object), and
  /// vehicle 0's writer (the others' readers match it before it decides).
  StartAgreement(DdsNode& node, DataWaker& reader_events, Waker& waker, Options options,
                 FaultCommands& faults, PlatoonSchedule& schedule, PlatoonClock& clock,
                 ClockService& clocks);

  /// Agrees on tick 0, from now on followed by the schedule (in the platoon clock). Returns
  /// false at a shutdown request. @throws fdi::InvalidArgument when an announcement cannot be
  /// a common schedule (CheckStart), or this host's clock is too far off the platoon clock.
  bool AgreeOnTickZero();
  /// The other agents' announcements that arrived: their fault logs merged into this one.
  void DrainAnnouncements();
  /// The fault log grew: announced again, once tick 0 was.
  void FaultLogGrew();

 private:
  /// The first announcement of another agent of the platoon that arrives by `deadline`.
  std::optional<StartAnnouncement> AwaitAnnouncement(Clock::time_point deadline);
  /// Announces tick 0 with this agent's fault log.
  void Announce(std::int64_t epoch_unix_ms);
  /// Merges the announcement's fault log (and announces again what was learned).
  void Merge(const msg::PlatoonStart& m);
  bool FromAnotherAgent(const msg::PlatoonStart& m, bool valid) const;
  /// Follows the platoon clock of the agents running by `deadline`, else keeps this agent's
  /// own (saying `why_own` with a warning). @throws fdi::InvalidArgument where this host's
  /// clock is more than kMaxHostOffsetS off it.
  void FollowPlatoonClock(Clock::time_point deadline, const char* why_own);
  /// Follows tick 0 at `epoch_unix_ms` of the platoon clock.
  bool Adopt(std::int64_t epoch_unix_ms);

  DdsNode& node_;
  Waker& waker_;
  Options options_;
  FaultCommands& faults_;
  PlatoonSchedule& schedule_;
  PlatoonClock& clock_;
  ClockService& clocks_;
  eprosima::fastdds::dds::Topic* topic_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  // Vehicle 0's from the start; another agent's once it has adopted a tick 0.
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::optional<std::int64_t> announced_epoch_ms_;
};

}  // namespace fdi::services
