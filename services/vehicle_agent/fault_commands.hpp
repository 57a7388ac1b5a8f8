#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "fault_log.hpp"

// fault_log.hpp declares msg::PlatoonStart, sim::SensorFaultInjector, sim::SimulatedVehicle.
namespace fdi::msg {
class FaultCommand;
}  // namespace fdi::msg

namespace fdi::services {

/// Where a vehicle's run-time faults go: its simulation (SimulatedVehicle::AddFault, so its
/// controller sees them too), or, replaying a recorded run, the injector applied to its recorded
/// readings (scalar components only). Exactly one is set.
struct FaultTarget {
  sim::SimulatedVehicle* simulated = nullptr;
  sim::SensorFaultInjector* replayed = nullptr;
  /// @throws fdi::InvalidArgument from AddFault (a sensor the vehicle lacks).
  void Apply(const FaultAction& a) const;
};

/// The platoon's run-time faults as one vehicle agent handles them (fdi/fault_command, DESIGN §2):
/// the commands for its vehicle, decoded (DecodeFault), applied and logged; the fault logs the
/// other agents announce (fdi/platoon_start), merged into its own; and its vehicle's faults that
/// the agent it replaces applied, applied again at their ticks. Every agent holds the whole log,
/// so that it outlives the agent that applied a command. No DDS entity of its own.
class FaultCommands {
 public:
  /// For vehicle `vehicle` of platoon `platoon`, of `vehicles` vehicles.
  FaultCommands(int platoon, int vehicle, int vehicles);

  /// One command received at `tick` (time `t_s`: the start of a fault that gives none):
  /// ignored unless for this vehicle of this platoon; refused, said why, when the log is full,
  /// DecodeFault refuses it or `target` cannot take it; else applied, said and logged.
  /// @return whether it was logged (the log is then announced again).
  bool Take(const msg::FaultCommand& c, std::int64_t tick, double t_s, const FaultTarget& target);
  /// Another agent's announcement: the entries of its fault log merged into this one (an entry
  /// that conflicts with one known, or cannot be one, is said a few times, not once each).
  /// @return whether an entry was learned (the log is then announced again).
  bool Merge(const msg::PlatoonStart& m);
  /// Applies this vehicle's faults of its past (learned by Merge) due by `tick`, before that
  /// tick's readings; one learned after its tick is applied late, and said so.
  void ApplyOwnPast(std::int64_t tick, const FaultTarget& target);

  const FaultLog& log() const { return log_; }
  /// This vehicle's faults of its past not applied yet.
  std::size_t own_past() const { return own_past_.size(); }

 private:
  int platoon_;
  int vehicle_;
  int vehicles_;
  FaultLog log_;
  std::vector<LoggedFault> own_past_;  // by tick
  int merge_warnings_ = 0;
};

}  // namespace fdi::services
