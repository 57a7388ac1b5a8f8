#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fdi/services/fault_decoder.hpp"
#include "fdi/sim/fault.hpp"

namespace fdi::msg {
class PlatoonStart;
}  // namespace fdi::msg

namespace fdi::sim {
class SensorFaultInjector;
class SimulatedVehicle;
}  // namespace fdi::sim

namespace fdi::services {

/// A fault command as the agent of its vehicle applied it, at `tick` before that tick's
/// readings: what a restarted agent needs to re-simulate the platoon's past.
struct LoggedFault {
  int vehicle = 0;
  int index = 0;  ///< the vehicle's applied commands, in order, from 0
  std::int64_t tick = 0;
  FaultAction action;
};

bool SameAction(const FaultAction& a, const FaultAction& b);
/// "vehicle 1 ir_front bias -0.08 from 28 s" or "clear vehicle 1 ir_front".
std::string Describe(const LoggedFault& e);

/// The run-time faults applied in one platoon, as one agent knows them: its own, and those the
/// other agents announce (fdi/platoon_start carries the log). Every agent holds the whole
/// log, so that the log outlives the agent that applied a command: the agent restarted in its
/// place learns its own vehicle's past from its neighbours. Entries are keyed by (vehicle,
/// index); the same entry from several announcers is one.
class FaultLog {
 public:
  /// Most entries (the IDL's bound of PlatoonStart::faults).
  static constexpr std::size_t kCapacity = 64;
  enum class Merge { kAdded, kKnown, kConflict, kFull };

  Merge Add(const LoggedFault& e);
  /// The index the next command applied to `vehicle` takes.
  int NextIndex(int vehicle) const;
  bool full() const { return entries_.size() >= kCapacity; }
  /// In the order applied: by tick, then vehicle, then index.
  const std::vector<LoggedFault>& entries() const { return entries_; }

 private:
  std::vector<LoggedFault> entries_;
};

/// Applies an action as the agent did: SimulatedVehicle::AddFault / ClearFaults.
/// @throws fdi::InvalidArgument from AddFault (a sensor the vehicle lacks).
void Apply(const FaultAction& a, sim::SimulatedVehicle* vehicle);
/// The same on a replayed vehicle's recorded readings (scalar components only).
void Apply(const FaultAction& a, sim::SensorFaultInjector* injector);

/// Writes the log into an announcement.
void ToMessage(const FaultLog& log, msg::PlatoonStart* m);
/// The entries of an announcement of a platoon of `vehicles`; an entry that cannot be one (a
/// vehicle outside the platoon, an index or tick out of range, what DecodeFault refuses, a fault
/// without its start) is left out and named in `problems`.
std::vector<LoggedFault> FromMessage(const msg::PlatoonStart& m, int vehicles,
                                     std::vector<std::string>* problems);

}  // namespace fdi::services
