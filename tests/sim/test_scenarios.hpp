#pragma once

#include "fdi/sim/platoon_simulator.hpp"

namespace fdi::sim::testing {

/// DESIGN §7 parameters for n vehicles, `duration_s` long.
inline SimulationConfig PaperConfig(int n, double duration_s, std::uint64_t seed = 7) {
  SimulationConfig c;
  c.platoon = model::PlatoonParams::Uniform(n);
  c.duration_s = duration_s;
  c.seed = seed;
  return c;
}

/// Runs the whole simulation, calling visit(frame) for every frame.
template <typename Visitor>
void RunSimulation(const SimulationConfig& config, Visitor&& visit) {
  PlatoonSimulator sim(config);
  while (!sim.done()) visit(sim.Step());
}

}  // namespace fdi::sim::testing
