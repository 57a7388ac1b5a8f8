// NeighbourTruth: the neighbours' truth an agent uses for its true gaps — taken only through the
// neighbour's gate, kept by tick, waited for with a bound, replayed or extrapolated when missing.
#include "neighbour_truth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "discovery_fakes.hpp"
#include "fdi/scenario/scenario.hpp"
#include "fdi/sim/platoon_simulator.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::services {
namespace {

using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;
using Clock = NeighbourTruth::Clock;

constexpr std::int64_t kEpochUnixMs = 1'700'000'000'000;

sim::SimulationConfig PaperA() {  // 3 vehicles, 0.01 s ticks
  return scenario::LoadScenarioFile(std::string(FDI_SOURCE_DIR) + "/deploy/scenarios/paper_a.yaml")
      .sim;
}

GUID_t Guid(std::uint8_t participant) { return discovery_fakes::WriterGuid(participant); }

msg::VehicleTruth Truth(int vehicle, std::int64_t tick, double position_m, double speed_m_s,
                        int platoon = 0) {
  msg::VehicleTruth t;
  t.platoon_id(static_cast<std::uint32_t>(platoon));
  t.vehicle_id(static_cast<std::uint32_t>(vehicle));
  t.tick(tick);
  t.t_s(static_cast<double>(tick) * 0.01);
  t.position_m(position_m);
  t.speed_m_s(speed_m_s);
  return t;
}

struct NeighbourTruthTest : ::testing::Test {
  sim::SimulationConfig config = PaperA();
  DiscoveredWriters writers;
  PlatoonSchedule schedule{config.period_s};
  // Vehicle 1 of platoon 0: neighbours 0 (ahead) and 2 (behind), a run of 6000 ticks.
  NeighbourTruth truth{config, 0, 1, 6000, writers, schedule};
  // 10 s after tick 0 at time-scale 1: tick 1000 is due.
  std::int64_t now_unix_ms = kEpochUnixMs + 10'000;

  NeighbourTruthTest() {
    for (const auto& [id, partition] :
         {std::pair{1, "p0_veh_0"}, {2, "p0_veh_2"}, {3, "p0_veh_0"}, {4, "p0_veh_1"}}) {
      discovery_fakes::Announce(&writers, Guid(static_cast<std::uint8_t>(id)), {partition});
    }
    schedule.Follow(kEpochUnixMs, 1.0);
  }
  void Take(const msg::VehicleTruth& t, std::uint8_t writer) {
    truth.Take(t, Guid(writer), now_unix_ms, Clock::now());
  }
};

TEST_F(NeighbourTruthTest, TheNeighboursAreTheVehiclesAheadAndBehindInTheirPartitions) {
  EXPECT_EQ(truth.vehicles(), (std::vector<int>{0, 2}));
  EXPECT_EQ(truth.partitions(), (std::vector<std::string>{"p0_veh_0", "p0_veh_2"}));
  const NeighbourTruth leader(config, 0, 0, 6000, writers, schedule);
  EXPECT_EQ(leader.vehicles(), std::vector<int>{1});
  const NeighbourTruth last(config, 3, 2, 6000, writers, schedule);
  EXPECT_EQ(last.partitions(), std::vector<std::string>{"p3_veh_1"});
}

TEST_F(NeighbourTruthTest, TheStateAtTickZeroIsKnownToEverybody) {
  const std::vector<sim::LongitudinalState> initial = sim::InitialStates(config);
  EXPECT_EQ(truth.Position(0, 0, 0.0), initial[0].position_m);
  EXPECT_EQ(truth.Position(2, 0, 0.0), initial[2].position_m);
  // Nothing else arrived: extrapolated at constant speed.
  EXPECT_DOUBLE_EQ(truth.Position(0, 100, 1.0), initial[0].position_m + initial[0].speed_m_s * 1.0);
}

TEST_F(NeighbourTruthTest, TheTruthOfATickGivesTheTrueGaps) {
  Take(Truth(0, 1000, 30.0, 0.2), 1);
  Take(Truth(2, 1000, 29.0, 0.2), 2);
  EXPECT_EQ(truth.Position(0, 1000, 10.0), 30.0);
  const double own = 29.5, length = config.platoon.length_m[1];
  const NeighbourTruth::Gaps gaps = truth.GapsAt(1000, 10.0, own, length);
  EXPECT_DOUBLE_EQ(gaps.front_m, 30.0 - own - length);                     // P0 − P1 − L1
  EXPECT_DOUBLE_EQ(gaps.rear_m, own - 29.0 - config.platoon.length_m[2]);  // P1 − P2 − L2
  const NeighbourTruth leader(config, 0, 0, 6000, writers, schedule);
  EXPECT_TRUE(std::isnan(leader.GapsAt(0, 0.0, 1.0, 0.25).front_m));  // no vehicle ahead
}

TEST_F(NeighbourTruthTest, OnlyTheNeighboursOwnWriterOfThisPlatoonSpeaksForIt) {
  const double before = truth.Position(0, 1000, 10.0);
  Take(Truth(0, 1000, 99.0, 0.2), 2);     // vehicle 2's writer claiming vehicle 0
  Take(Truth(0, 1000, 99.0, 0.2), 4);     // this vehicle's partition
  Take(Truth(0, 1000, 99.0, 0.2), 9);     // never discovered
  Take(Truth(0, 1000, 99.0, 0.2, 1), 1);  // platoon 1's vehicle 0
  EXPECT_EQ(truth.Position(0, 1000, 10.0), before);
  Take(Truth(0, 1000, 30.0, 0.2), 1);  // the first writer in its partition: the owner
  Take(Truth(0, 1001, 99.0, 0.2), 3);  // a second one while it talks: ignored
  EXPECT_EQ(truth.Position(0, 1000, 10.0), 30.0);
  EXPECT_NE(truth.Position(0, 1001, 10.01), 99.0);
}

TEST_F(NeighbourTruthTest, AWriterAheadOfTheScheduleNeverOwnsTheNeighbour) {
  Take(Truth(0, 5000, 99.0, 0.2), 1);  // tick 1000 is due, 1100 at most: disqualified
  Take(Truth(0, 1000, 99.0, 0.2), 1);  // on the schedule now: still not taken
  EXPECT_NE(truth.Position(0, 1000, 10.0), 99.0);
  Take(Truth(0, 1000, 30.0, 0.2), 3);  // another writer in the partition owns it at once
  EXPECT_EQ(truth.Position(0, 1000, 10.0), 30.0);
}

TEST_F(NeighbourTruthTest, ATruthThatCannotBeAStateOfTheRunIsNotKept) {
  const double inf = std::numeric_limits<double>::infinity();
  Take(Truth(0, 1000, std::nan(""), 0.2), 1);
  Take(Truth(0, 1001, 30.0, inf), 1);
  Take(Truth(0, -1, 30.0, 0.2), 1);
  schedule.Follow(kEpochUnixMs - 100'000, 1.0);  // tick 11000 due: beyond the run is possible
  Take(Truth(0, 6001, 30.0, 0.2), 1);
  for (std::int64_t tick : {1000, 1001, 6001}) {
    const double p = truth.Position(0, tick, 0.01 * static_cast<double>(tick));
    EXPECT_TRUE(std::isfinite(p));
    EXPECT_NE(p, 30.0) << tick;
  }
}

TEST_F(NeighbourTruthTest, AMissingTickIsExtrapolatedFromTheNearestEarlierState) {
  Take(Truth(0, 1000, 30.0, 0.5), 1);
  Take(Truth(0, 1010, 40.0, 0.1), 1);  // the newest, ahead of tick 1005
  // Tick 1005 from tick 1000's state (not backwards from 1010's): 30 + 0.5 · 0.05.
  EXPECT_DOUBLE_EQ(truth.Position(0, 1005, 10.05), 30.0 + 0.5 * 0.05);
  // Tick 1020 (the neighbour is behind) from the newest: 40 + 0.1 · 0.1.
  EXPECT_DOUBLE_EQ(truth.Position(0, 1020, 10.2), 40.0 + 0.1 * 0.1);
}

TEST_F(NeighbourTruthTest, AJoinLateAgentTakesTheMissedTicksFromTheReplay) {
  truth.UseReplay(std::make_unique<NeighbourReplay>(config, std::vector<int>{0, 2}, 500));
  sim::PlatoonSimulator simulator(config);
  sim::Frame frame;
  for (int k = 0; k <= 300; ++k) frame = simulator.Step();
  EXPECT_EQ(truth.Position(0, 300, 3.0), frame.truth[0].position_m);
  Take(Truth(0, 300, 12.5, 0.2), 1);  // the live truth comes first
  EXPECT_EQ(truth.Position(0, 300, 3.0), 12.5);
}

TEST_F(NeighbourTruthTest, TheWaitEndsWithTheTruthOrAtTheDeadlineAndSaysWhoLags) {
  int drains = 0, sleeps = 0;
  const auto sleep = [&](Clock::time_point) { ++sleeps; };
  // Both neighbours' truth of tick 1000 arrives at the second drain.
  truth.WaitFor(
      1000, Clock::now() + std::chrono::seconds(10), 0.1,
      [&] {
        if (++drains == 2) {
          Take(Truth(0, 1000, 30.0, 0.2), 1);
          Take(Truth(2, 1000, 29.0, 0.2), 2);
        }
      },
      sleep);
  EXPECT_EQ(drains, 2);
  EXPECT_EQ(sleeps, 1);
  EXPECT_FALSE(truth.lagging(0));
  // Tick 1001: only vehicle 0's comes; the deadline has passed, vehicle 2 is lagging.
  Take(Truth(0, 1001, 30.002, 0.2), 1);
  truth.WaitFor(
      1001, Clock::now() - std::chrono::seconds(1), 0.1, [] {}, sleep);
  EXPECT_FALSE(truth.lagging(0));
  EXPECT_TRUE(truth.lagging(2));
  // A lagging neighbour is not waited for: no sleep at tick 1002 for vehicle 2.
  Take(Truth(0, 1002, 30.004, 0.2), 1);
  sleeps = 0;
  truth.WaitFor(
      1002, Clock::now() + std::chrono::seconds(10), 0.1, [] {}, sleep);
  EXPECT_EQ(sleeps, 0);
  // It catches up.
  Take(Truth(2, 1003, 29.006, 0.2), 2);
  Take(Truth(0, 1003, 30.006, 0.2), 1);
  truth.WaitFor(
      1003, Clock::now() + std::chrono::seconds(10), 0.1, [] {}, sleep);
  EXPECT_FALSE(truth.lagging(2));
  // Ticks 1001 and 1002 of vehicle 2 were extrapolated, none of vehicle 0.
  EXPECT_EQ(truth.lagged_ticks(2), 2);
  EXPECT_EQ(truth.lagged_ticks(0), 0);
}

TEST_F(NeighbourTruthTest, ALagThatLastsIsCountedEveryTick) {
  // Vehicle 2 never sends: every tick from 1000 on is extrapolated, and counted.
  const auto sleep = [](Clock::time_point) {};
  for (std::int64_t k = 1000; k < 1000 + 2 * NeighbourTruth::kLagReportTicks + 3; ++k) {
    now_unix_ms = kEpochUnixMs + 10 * k;  // tick k is due (time-scale 1)
    Take(Truth(0, k, 30.0 + 0.002 * static_cast<double>(k - 1000), 0.2), 1);
    truth.WaitFor(
        k, Clock::now() - std::chrono::seconds(1), 0.1, [] {}, sleep);
    EXPECT_TRUE(truth.lagging(2)) << k;
  }
  EXPECT_EQ(truth.lagged_ticks(2), 2 * NeighbourTruth::kLagReportTicks + 3);
  EXPECT_EQ(truth.lagged_ticks(0), 0);
}

}  // namespace
}  // namespace fdi::services
