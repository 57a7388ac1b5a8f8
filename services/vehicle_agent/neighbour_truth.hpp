#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "fdi/services/piece_gate.hpp"
#include "fdi/sim/simulation_config.hpp"
#include "neighbour_replay.hpp"

namespace fdi::msg {
class VehicleTruth;
}  // namespace fdi::msg

namespace fdi::services {

/// A vehicle agent's view of its neighbours' true positions (DESIGN §1: the true gaps its IR
/// sensors measure): the truth each neighbour's agent publishes at every tick, taken through the
/// neighbour's PieceGate (its partition, the platoon's schedule, one owner writer), kept by tick
/// in a ring, waited for at each tick for a bounded time, and extrapolated at constant speed when
/// missing. No DDS entity of its own: the agent drains its truth reader into Take.
class NeighbourTruth {
 public:
  using Clock = std::chrono::steady_clock;
  /// The ticks of truth kept per neighbour (by tick % kRing): an agent that fell behind
  /// (stopped, overloaded) replays its ticks against the neighbour's real past.
  static constexpr std::int64_t kRing = 2048;
  /// The true gaps of one tick [m]: d_{i−1} = P_{i−1} − P_i − L_i to the vehicle ahead, d_i =
  /// P_i − P_{i+1} − L_{i+1} to the one behind; sim::kNoReading where there is none.
  struct Gaps {
    double front_m;
    double rear_m;
  };

  /// The neighbours of vehicle `vehicle` of platoon `platoon` in `config` (front first, then
  /// rear): their state at t_0, known to everybody, seeds the ring. A truth of a tick beyond
  /// `ticks` (the run's length) is not kept. `writers` and `schedule` outlive this object.
  NeighbourTruth(const sim::SimulationConfig& config, int platoon, int vehicle, std::int64_t ticks,
                 const DiscoveredWriters& writers, const PlatoonSchedule& schedule);

  bool empty() const { return neighbours_.empty(); }
  std::size_t size() const { return neighbours_.size(); }
  /// The neighbours' vehicle numbers, front first.
  std::vector<int> vehicles() const;
  /// Their partitions: what the agent's truth reader subscribes to.
  std::vector<std::string> partitions() const;
  /// Whether neighbour `vehicle` is extrapolated (its truth of the tick waited for did not come).
  bool lagging(int vehicle) const;
  /// Ticks of neighbour `vehicle` extrapolated so far (its truth late for them).
  std::int64_t lagged_ticks(int vehicle) const;
  /// While a neighbour lags, said again every this many ticks (5 s of paper C's 100 Hz), with
  /// how long and from which tick: a lag is never extrapolated for a whole run without a word.
  static constexpr std::int64_t kLagReportTicks = 500;

  /// A truth writer lost its liveliness (its agent died): the neighbour it spoke for is taken
  /// over by the writer of its restarted agent at once, not after kOwnerTakeover.
  void WriterLost(const PieceGate::Handle& lost);
  /// One truth sample from `writer`, received at `now` (`now_unix_ms` on this host's clock):
  /// kept if it is a neighbour's of this platoon, passes the neighbour's gate and is a finite
  /// state of a tick of the run.
  void Take(const msg::VehicleTruth& t, const PieceGate::Handle& writer, std::int64_t now_unix_ms,
            Clock::time_point now);

  /// Waits until every neighbour has its truth of `tick`, or until `deadline` or a shutdown
  /// request: `drain` takes what arrived (into Take), `sleep_until` waits for more (returns
  /// early when something arrives). A neighbour whose truth has not come by then is lagging:
  /// said (with `wait_s`, the wait granted past the tick's start), extrapolated and not waited
  /// for until it catches up (said too, with the ticks extrapolated), said again every
  /// kLagReportTicks while it lags.
  void WaitFor(std::int64_t tick, Clock::time_point deadline, double wait_s,
               const std::function<void()>& drain,
               const std::function<void(Clock::time_point)>& sleep_until);

  /// The neighbours' past from a local run of the platoon (an agent that joined late): the
  /// position of a tick before the join that never arrived.
  void UseReplay(std::unique_ptr<NeighbourReplay> replay) { replay_ = std::move(replay); }
  /// Neighbour `vehicle`'s position at `tick` ≥ 0 (time `t_s`): its truth of that tick, else the
  /// replay's, else extrapolated at constant speed from its nearest earlier state (the newest
  /// one if the neighbour is behind), never backwards from a state far ahead.
  double Position(int vehicle, std::int64_t tick, double t_s) const;
  /// The true gaps at `tick` ≥ 0 (time `t_s`) of this vehicle at `own_position_m`, `own_length_m`
  /// long.
  Gaps GapsAt(std::int64_t tick, double t_s, double own_position_m, double own_length_m) const;

 private:
  struct TruthEntry {
    std::int64_t tick = -1;
    double t_s = 0.0;
    double position_m = 0.0;
    double speed_m_s = 0.0;
  };
  struct Neighbour {
    int vehicle;
    double length_m;
    PieceGate gate;
    std::vector<TruthEntry> ring;
    TruthEntry latest;
    bool lagging = false;
    std::int64_t lag_from = -1;     // the first tick of the current lag
    std::int64_t lagged_ticks = 0;  // ticks extrapolated over the run
  };
  const Neighbour* Find(int vehicle) const;
  // Counts the tick for each lagging neighbour; says so every kLagReportTicks of a lag.
  void CountLag(std::int64_t tick);

  int platoon_;
  int vehicle_;
  std::int64_t ticks_;
  std::vector<Neighbour> neighbours_;
  std::unique_ptr<NeighbourReplay> replay_;
};

}  // namespace fdi::services
