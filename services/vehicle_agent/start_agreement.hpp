#pragma once

#include <chrono>
#include <cstdint>
#include <optional>

#include "fault_commands.hpp"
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
                 FaultCommands& faults, PlatoonSchedule& schedule);

  /// The steady-clock time of tick 0, from now on followed by the schedule. Returns now at a
  /// shutdown request. @throws fdi::InvalidArgument when an announcement cannot be a common
  /// schedule (CheckStart).
  Clock::time_point AgreeOnTickZero();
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

  DdsNode& node_;
  Waker& waker_;
  Options options_;
  FaultCommands& faults_;
  PlatoonSchedule& schedule_;
  eprosima::fastdds::dds::Topic* topic_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  // Vehicle 0's from the start; another agent's once it has adopted a tick 0.
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::optional<std::int64_t> announced_epoch_ms_;
};

}  // namespace fdi::services
