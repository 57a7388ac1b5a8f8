// NeighbourReplay: an agent that joins after tick 0 re-simulates its vehicle from tick 0; the
// neighbours' positions of the ticks it missed come from a local run of the platoon. With a
// speed profile the constant-speed extrapolation it used before is off; the replay is exact.
#include "neighbour_replay.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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

// Paper C's two faults, as `host_console fault` commands their agents applied: vehicle 1's
// front IR reads 8 cm short from 28 s, vehicle 2's right encoder half its speed from 53 s; the
// IR fault is cleared at 60 s.
std::vector<LoggedFault> CommandedAtRunTime() {
  LoggedFault ir;
  ir.vehicle = 1;
  ir.tick = 2800;
  ir.action.fault = {1, sim::Component::kIrFront, sim::FaultKind::kBias, -0.08, 28.0};
  LoggedFault encoder;
  encoder.vehicle = 2;
  encoder.tick = 5300;
  encoder.action.fault = {2, sim::Component::kEncoderRight, sim::FaultKind::kGain, 0.5, 53.0};
  LoggedFault clear;
  clear.vehicle = 1;
  clear.index = 1;
  clear.tick = 6000;
  clear.action.clear = true;
  clear.action.component = sim::Component::kIrFront;
  return {encoder, clear, ir};  // the replay takes them in any order
}

TEST(NeighbourReplay, AppliesTheRunTimeFaultsAtTheTicksTheirAgentsDid) {
  const sim::SimulationConfig config = PaperA();
  // The uninterrupted run: the same faults in the scenario (the IR fault ends at the clear).
  sim::SimulationConfig scripted = config;
  scripted.faults = {{1, sim::Component::kIrFront, sim::FaultKind::kBias, -0.08, 28.0, 60.0},
                     {2, sim::Component::kEncoderRight, sim::FaultKind::kGain, 0.5, 53.0}};
  const NeighbourReplay replay(config, {0, 1, 2}, 7000, CommandedAtRunTime());
  EXPECT_EQ(replay.faults_replayed(), 3);
  EXPECT_TRUE(replay.problems().empty());
  sim::PlatoonSimulator with_faults(scripted), fault_free(config);
  double off_without = 0.0;
  for (std::int64_t k = 0; k < 7000; ++k) {
    const sim::Frame& f = with_faults.Step();
    const sim::Frame& g = fault_free.Step();
    for (int v : {0, 1, 2}) {
      ASSERT_EQ(replay.Position(v, k), f.truth[static_cast<std::size_t>(v)].position_m)
          << "vehicle " << v << " tick " << k;
    }
    off_without = std::max(off_without, std::fabs(f.truth[1].position_m - g.truth[1].position_m));
  }
  EXPECT_GT(off_without, 0.05) << "the faults should move vehicle 1 visibly";
}

TEST(NeighbourReplay, AFaultOfASensorTheVehicleLacksIsNamedNotReplayed) {
  LoggedFault rear;
  rear.vehicle = 2;  // the last vehicle has no rear IR
  rear.tick = 100;
  rear.action.fault = {2, sim::Component::kIrRear, sim::FaultKind::kBias, 0.1, 1.0};
  const NeighbourReplay replay(PaperA(), {1}, 200, {rear});
  EXPECT_EQ(replay.faults_replayed(), 0);
  ASSERT_EQ(replay.problems().size(), 1u);
  EXPECT_NE(replay.problems()[0].find("no such sensor"), std::string::npos) << replay.problems()[0];
}

}  // namespace
}  // namespace fdi::services
