#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "fault_commands.hpp"
#include "fdi/sim/simulation_config.hpp"
#include "neighbour_replay.hpp"

namespace fdi::services {

/// An agent that starts `late_ticks` > 0 after tick 0 (restarted, or started late), with
/// `wall_period_s` of wall clock per tick: the platoon's run-time faults before the join said
/// in the log, then its neighbours' past (vehicles `neighbours`) from a local run of the
/// scenario with those faults (NeighbourReplay), said too: the ticks already past and those
/// that pass until the neighbours' live truth arrives (5 s of wall clock). nullptr when not late
/// or without neighbours.
std::unique_ptr<NeighbourReplay> ReplayThePast(const sim::SimulationConfig& config,
                                               const std::vector<int>& neighbours,
                                               std::int64_t late_ticks, double wall_period_s,
                                               const FaultCommands& faults);

}  // namespace fdi::services
