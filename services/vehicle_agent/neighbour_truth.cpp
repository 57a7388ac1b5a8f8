#include "neighbour_truth.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

#include "fdi/services/runtime.hpp"
#include "fdi/services/topics.hpp"
#include "fdi/sim/sensor_sample.hpp"
#include "fdi/sim/simulation_config.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::services {

NeighbourTruth::NeighbourTruth(const sim::SimulationConfig& config, int platoon, int vehicle,
                               std::int64_t ticks, const DiscoveredWriters& writers,
                               const PlatoonSchedule& schedule)
    : platoon_(platoon), vehicle_(vehicle), ticks_(ticks) {
  const std::vector<sim::LongitudinalState> initial = sim::InitialStates(config);
  const int n = config.platoon.vehicles();
  for (int v : {vehicle - 1, vehicle + 1}) {
    if (v < 0 || v >= n) continue;
    // The state at t_0 is known to everybody: the ring starts with it.
    const TruthEntry t0{0, 0.0, initial[v].position_m, initial[v].speed_m_s};
    Neighbour nb{v,
                 config.platoon.length_m[v],
                 PieceGate(v, "truth", VehiclePartition(platoon, v), writers, schedule),
                 std::vector<TruthEntry>(static_cast<std::size_t>(kRing)),
                 t0,
                 false};
    nb.ring[0] = t0;
    neighbours_.push_back(std::move(nb));
  }
}

std::vector<int> NeighbourTruth::vehicles() const {
  std::vector<int> out;
  for (const Neighbour& nb : neighbours_) out.push_back(nb.vehicle);
  return out;
}

std::vector<std::string> NeighbourTruth::partitions() const {
  std::vector<std::string> out;
  for (const Neighbour& nb : neighbours_) out.push_back(nb.gate.partition());
  return out;
}

const NeighbourTruth::Neighbour* NeighbourTruth::Find(int vehicle) const {
  for (const Neighbour& nb : neighbours_) {
    if (nb.vehicle == vehicle) return &nb;
  }
  return nullptr;
}

void NeighbourTruth::CountLag(std::int64_t tick) {
  for (Neighbour& nb : neighbours_) {
    if (!nb.lagging) continue;
    ++nb.lagged_ticks;
    const std::int64_t lag = tick - nb.lag_from;
    if (lag > 0 && lag % kLagReportTicks == 0) {
      spdlog::warn(
          "vehicle {}'s truth still lags at tick {}: {} ticks extrapolated since tick {} (its "
          "newest: tick {}); this vehicle's range readings of it are estimates",
          nb.vehicle, tick, lag, nb.lag_from, nb.latest.tick);
    }
  }
}

std::int64_t NeighbourTruth::lagged_ticks(int vehicle) const {
  const Neighbour* nb = Find(vehicle);
  return nb == nullptr ? 0 : nb->lagged_ticks;
}

bool NeighbourTruth::lagging(int vehicle) const {
  const Neighbour* nb = Find(vehicle);
  return nb != nullptr && nb->lagging;
}

void NeighbourTruth::WriterLost(const PieceGate::Handle& lost) {
  for (Neighbour& nb : neighbours_) {
    if (nb.gate.ReleaseParticipantOf(lost)) {
      spdlog::info("vehicle {}'s truth writer lost its liveliness: a new writer may take it over",
                   nb.vehicle);
    }
  }
}

void NeighbourTruth::Take(const msg::VehicleTruth& t, const PieceGate::Handle& writer,
                          std::int64_t now_unix_ms, Clock::time_point now) {
  if (static_cast<int>(t.platoon_id()) != platoon_) return;
  for (Neighbour& nb : neighbours_) {
    if (static_cast<int>(t.vehicle_id()) != nb.vehicle) continue;
    const PieceGate::Verdict verdict = nb.gate.Admit(writer, t.tick(), now_unix_ms, now);
    // Said once: the writer disqualified (ahead of the schedule), a new owner.
    if (verdict == PieceGate::Verdict::kDisqualified) {
      spdlog::warn("{}", nb.gate.Message(verdict, writer, t.tick(), now_unix_ms));
    } else if (verdict == PieceGate::Verdict::kTakenOver) {
      spdlog::info("{}", nb.gate.Message(verdict, writer, t.tick(), now_unix_ms));
    }
    if (!PieceGate::Usable(verdict)) return;
    if (!std::isfinite(t.position_m()) || !std::isfinite(t.speed_m_s()) || t.tick() < 0 ||
        t.tick() > ticks_) {
      return;
    }
    const TruthEntry e{t.tick(), t.t_s(), t.position_m(), t.speed_m_s()};
    nb.ring[static_cast<std::size_t>(t.tick() % kRing)] = e;
    if (e.tick >= nb.latest.tick) nb.latest = e;
    return;
  }
}

void NeighbourTruth::WaitFor(std::int64_t tick, Clock::time_point deadline, double wait_s,
                             const std::function<void()>& drain,
                             const std::function<void(Clock::time_point)>& sleep_until) {
  for (;;) {
    drain();
    bool waiting = false;
    for (Neighbour& nb : neighbours_) {
      if (nb.latest.tick >= tick) {
        if (nb.lagging) {
          spdlog::info("vehicle {} caught up at tick {} ({} ticks extrapolated since tick {})",
                       nb.vehicle, tick, tick - nb.lag_from, nb.lag_from);
        }
        nb.lagging = false;
      } else if (!nb.lagging) {
        waiting = true;
      }
    }
    if (!waiting) {
      CountLag(tick);
      return;
    }
    if (Clock::now() >= deadline || ShutdownRequested()) {
      for (Neighbour& nb : neighbours_) {
        if (nb.latest.tick < tick && !nb.lagging) {
          nb.lagging = true;
          nb.lag_from = tick;
          spdlog::warn("no truth of vehicle {} for tick {} within {} s: extrapolating it",
                       nb.vehicle, tick, wait_s);
        }
      }
      CountLag(tick);
      return;
    }
    sleep_until(deadline);
  }
}

double NeighbourTruth::Position(int vehicle, std::int64_t tick, double t_s) const {
  const Neighbour* nb = Find(vehicle);
  if (nb == nullptr) return std::nan("");
  const TruthEntry& e = nb->ring[static_cast<std::size_t>(tick % kRing)];
  if (e.tick == tick) return e.position_m;
  // A tick before this agent joined, not received: the local replay of the platoon has it.
  if (replay_ != nullptr) {
    if (const auto p = replay_->Position(vehicle, tick)) return *p;
  }
  // Missing: extrapolate the nearest earlier state at constant speed (the newest one if the
  // neighbour is behind), never backwards from a state far ahead.
  const TruthEntry* from = &nb->latest;
  if (nb->latest.tick > tick) {
    for (std::int64_t back = 1; back < kRing && tick - back >= 0; ++back) {
      const TruthEntry& b = nb->ring[static_cast<std::size_t>((tick - back) % kRing)];
      if (b.tick == tick - back) {
        from = &b;
        break;
      }
    }
  }
  return from->position_m + from->speed_m_s * (t_s - from->t_s);
}

NeighbourTruth::Gaps NeighbourTruth::GapsAt(std::int64_t tick, double t_s, double own_position_m,
                                            double own_length_m) const {
  Gaps g{sim::kNoReading, sim::kNoReading};
  for (const Neighbour& nb : neighbours_) {
    const double p = Position(nb.vehicle, tick, t_s);
    if (nb.vehicle < vehicle_) {
      g.front_m = p - own_position_m - own_length_m;  // d_{i-1} = P_{i-1} − P_i − L_i
    } else {
      g.rear_m = own_position_m - p - nb.length_m;  // d_i = P_i − P_{i+1} − L_{i+1}
    }
  }
  return g;
}

}  // namespace fdi::services
