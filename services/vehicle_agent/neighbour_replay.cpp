#include "neighbour_replay.hpp"

#include <algorithm>
#include <string>

#include "fdi/common/error.hpp"
#include "fdi/sim/platoon_simulator.hpp"

namespace fdi::services {

NeighbourReplay::NeighbourReplay(const sim::SimulationConfig& config,
                                 const std::vector<int>& neighbours, std::int64_t ticks,
                                 const std::vector<LoggedFault>& faults)
    : vehicles_(neighbours) {
  const int n = config.platoon.vehicles();
  for (int v : vehicles_) {
    if (v < 0 || v >= n) {
      throw InvalidArgument("vehicle " + std::to_string(v) + " is not in the platoon of " +
                            std::to_string(n));
    }
  }
  sim::PlatoonSimulator simulator(config);
  ticks_ = std::max<std::int64_t>(0, std::min({ticks, kMaxTicks, config.ticks()}));
  position_m_.assign(vehicles_.size(), std::vector<double>(static_cast<std::size_t>(ticks_)));
  std::vector<LoggedFault> pending = faults;
  std::stable_sort(pending.begin(), pending.end(),
                   [](const LoggedFault& a, const LoggedFault& b) { return a.tick < b.tick; });
  auto next = pending.begin();
  for (std::int64_t k = 0; k < ticks_; ++k) {
    for (; next != pending.end() && next->tick <= k; ++next) {
      if (next->vehicle < 0 || next->vehicle >= n) {
        problems_.push_back(Describe(*next) + ": no such vehicle");
        continue;
      }
      try {
        Apply(next->action, &simulator.vehicle(next->vehicle));
        ++faults_replayed_;
      } catch (const InvalidArgument& e) {
        problems_.push_back(e.what());
      }
    }
    const sim::Frame& f = simulator.Step();
    for (std::size_t i = 0; i < vehicles_.size(); ++i) {
      position_m_[i][static_cast<std::size_t>(k)] =
          f.truth[static_cast<std::size_t>(vehicles_[i])].position_m;
    }
  }
}

std::optional<double> NeighbourReplay::Position(int vehicle, std::int64_t tick) const {
  if (tick < 0 || tick >= ticks_) return std::nullopt;
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    if (vehicles_[i] == vehicle) return position_m_[i][static_cast<std::size_t>(tick)];
  }
  return std::nullopt;
}

}  // namespace fdi::services
