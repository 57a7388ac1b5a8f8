#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fault_log.hpp"
#include "fdi/sim/simulation_config.hpp"

namespace fdi::services {

/// The past of a platoon that an agent joins late (restarted, or started after tick 0): its
/// neighbours' positions for the ticks before their truth reaches it, from a local run of the
/// whole platoon (sim::PlatoonSimulator of the same scenario and seed). Every agent simulates
/// its vehicle as that simulator does, so an agent that joins late re-simulates its vehicle
/// into the state it has in the uninterrupted run, speed profile and scenario faults included
/// (extrapolating the neighbours at constant speed, as before, was exact only at constant
/// speed). The faults commanded at run time before the join (fdi/fault_command) are applied at
/// the ticks their agents applied them (FaultLog, from the platoon's announcements). Not
/// reproduced: what the neighbours did differently while this agent was away (the controller
/// reads both gaps, and they extrapolated this vehicle meanwhile): from the join on, their live
/// truth is used, and the controller closes that difference.
class NeighbourReplay {
 public:
  /// Most ticks replayed (16 MB of positions per neighbour; 5.5 h at 100 Hz): a later join
  /// extrapolates the earlier ticks as before.
  static constexpr std::int64_t kMaxTicks = 2'000'000;

  /// Simulates ticks [0, min(ticks, kMaxTicks, the run's)) of `config` with the run-time
  /// faults `faults` (any vehicle's, each before the step of its tick) and keeps the positions
  /// of the vehicles `neighbours`. @throws fdi::InvalidArgument for a vehicle outside the
  /// platoon.
  NeighbourReplay(const sim::SimulationConfig& config, const std::vector<int>& neighbours,
                  std::int64_t ticks, const std::vector<LoggedFault>& faults = {});

  /// Vehicle `vehicle`'s position at `tick` [m], if replayed.
  std::optional<double> Position(int vehicle, std::int64_t tick) const;
  /// The ticks replayed.
  std::int64_t ticks() const { return ticks_; }
  /// The run-time faults replayed, and those that could not be (a sensor the vehicle lacks).
  int faults_replayed() const { return faults_replayed_; }
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<int> vehicles_;
  std::vector<std::vector<double>> position_m_;  // by index in vehicles_, then tick
  std::int64_t ticks_ = 0;
  int faults_replayed_ = 0;
  std::vector<std::string> problems_;
};

}  // namespace fdi::services
