// NeighbourReplay: an agent that joins after tick 0 re-simulates its vehicle from tick 0; the
// neighbours' positions of the ticks it missed come from a local run of the platoon. With a
// speed profile the constant-speed extrapolation it used before is off; the replay is exact.
#include "neighbour_replay.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "fdi/common/error.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/sim/platoon_simulator.hpp"
#include "fdi/sim/reference_profile.hpp"
#include "fdi/sim/simulated_vehicle.hpp"

namespace fdi::services {
namespace {

sim::SimulationConfig PaperA() {
  // Paper A: the leader's speed dips by 0.1 m/s between 67 s and 71 s.
  return scenario::LoadScenarioFile(std::string(FDI_SOURCE_DIR) + "/deploy/scenarios/paper_a.yaml")
      .sim;
}

TEST(NeighbourReplay, GivesTheNeighboursPositionsOfTheWholePlatoonRun) {
  const sim::SimulationConfig config = PaperA();
  const NeighbourReplay replay(config, {0, 2}, 7500);
  EXPECT_EQ(replay.ticks(), 7500);
  sim::PlatoonSimulator simulator(config);
  for (std::int64_t k = 0; k < 7500; ++k) {
    const sim::Frame& f = simulator.Step();
    ASSERT_EQ(replay.Position(0, k), f.truth[0].position_m) << k;
    ASSERT_EQ(replay.Position(2, k), f.truth[2].position_m) << k;
  }
  EXPECT_FALSE(replay.Position(1, 10));  // not a neighbour asked for
  EXPECT_FALSE(replay.Position(0, 7500));
  EXPECT_FALSE(replay.Position(0, -1));
}

TEST(NeighbourReplay, IsBoundedByTheRunAndRefusesAVehicleOutsideThePlatoon) {
  const sim::SimulationConfig config = PaperA();
  EXPECT_EQ(NeighbourReplay(config, {0}, 1'000'000).ticks(), config.ticks());
  EXPECT_EQ(NeighbourReplay(config, {0}, -5).ticks(), 0);
  EXPECT_THROW(NeighbourReplay(config, {3}, 10), InvalidArgument);
  EXPECT_THROW(NeighbourReplay(config, {-1}, 10), InvalidArgument);
}

// What the agent does when it joins at tick `join`: it simulates its vehicle (1) from tick 0
// against `position(v, k)`, its neighbours' positions (the controller reads both gaps), and
// ends at the state of tick `join`.
double PositionAtJoin(const sim::SimulationConfig& config, std::int64_t join,
                      const std::function<double(int, std::int64_t)>& position) {
  sim::SimulatedVehicle vehicle(config, 1, sim::InitialStates(config)[1]);
  const sim::ReferenceProfile reference = config.Reference();
  const sim::RoadProfile road(config.road);
  const double length = config.platoon.length_m[1], rear_length = config.platoon.length_m[2];
  for (std::int64_t k = 0; k < join; ++k) {
    const double t = static_cast<double>(k) * config.period_s;
    const double v_ref = reference.SpeedAt(t);
    const double own = vehicle.truth().position_m;
    vehicle.Sense(k, t, v_ref, position(0, k) - own - length, own - position(2, k) - rear_length);
    vehicle.Control(config.platoon.DesiredGap(v_ref));
    vehicle.Advance(road);
  }
  return vehicle.truth().position_m;
}

TEST(NeighbourReplay, ARestartAfterASpeedDipRejoinsInTheStateOfTheUninterruptedRun) {
  const sim::SimulationConfig config = PaperA();
  const std::int64_t join = 7200;  // 72 s: just after the dip
  sim::PlatoonSimulator simulator(config);
  double expected = 0.0;
  sim::VehicleTruth at_join[3];
  for (std::int64_t k = 0; k <= join; ++k) {
    const sim::Frame& f = simulator.Step();
    expected = f.truth[1].position_m;
    for (int v : {0, 2}) at_join[v] = f.truth[static_cast<std::size_t>(v)];
  }
  const NeighbourReplay replay(config, {0, 2}, join);
  const double replayed =
      PositionAtJoin(config, join, [&](int v, std::int64_t k) { return *replay.Position(v, k); });
  EXPECT_NEAR(replayed, expected, 1e-12);
  // Before: each neighbour extrapolated backwards at constant speed from its first truth heard.
  const double extrapolated = PositionAtJoin(config, join, [&](int v, std::int64_t k) {
    return at_join[v].position_m +
           at_join[v].speed_m_s * static_cast<double>(k - join) * config.period_s;
  });
  EXPECT_GT(std::fabs(extrapolated - expected), 1e-3)
      << "the dip should leave the extrapolated re-simulation visibly off";
}

}  // namespace
}  // namespace fdi::services
