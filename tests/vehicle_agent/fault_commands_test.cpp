// FaultCommands: the fault commands an agent takes (decoded, applied to its vehicle, logged),
// the fault logs it merges from the others' announcements, and its vehicle's past applied again.
#include "fault_commands.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "fdi/scenario/scenario.hpp"
#include "fdi/sim/sensor_fault_injector.hpp"
#include "fdi/sim/simulated_vehicle.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::services {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

sim::SimulationConfig PaperA() {  // 3 vehicles
  return scenario::LoadScenarioFile(std::string(FDI_SOURCE_DIR) + "/deploy/scenarios/paper_a.yaml")
      .sim;
}

msg::FaultCommand Command(int vehicle, const char* component, const char* kind, double value,
                          int platoon = 0) {
  msg::FaultCommand c;
  c.platoon_id(static_cast<std::uint32_t>(platoon));
  c.vehicle_id(static_cast<std::uint32_t>(vehicle));
  c.component_name(component);
  c.kind(kind);
  c.value(value);
  c.start_s(kNan);
  c.end_s(kNan);
  return c;
}

struct FaultCommandsTest : ::testing::Test {
  sim::SimulationConfig config = PaperA();
  sim::SimulatedVehicle vehicle{config, 1, sim::InitialStates(config)[1]};
  sim::SensorFaultInjector injector{config.seed, 1};
  FaultCommands commands{0, 1, 3};
  FaultTarget simulated{&vehicle, nullptr};
  FaultTarget replayed{nullptr, &injector};
};

TEST_F(FaultCommandsTest, ACommandForThisVehicleIsAppliedNowAndLogged) {
  ASSERT_TRUE(commands.Take(Command(1, "ir_front", "bias", -0.08), 1500, 15.0, simulated));
  ASSERT_EQ(commands.log().entries().size(), 1u);
  const LoggedFault& e = commands.log().entries()[0];
  EXPECT_EQ(e.vehicle, 1);
  EXPECT_EQ(e.index, 0);
  EXPECT_EQ(e.tick, 1500);
  EXPECT_EQ(Describe(e), "vehicle 1 ir_front bias -0.08 from 15 s");
  EXPECT_EQ(e.action.fault.end_s, sim::kForever);
  // The next one takes the next index.
  msg::FaultCommand clear = Command(1, "", "", kNan);
  clear.clear(true);
  ASSERT_TRUE(commands.Take(clear, 1600, 16.0, simulated));
  EXPECT_EQ(commands.log().entries()[1].index, 1);
  EXPECT_TRUE(commands.log().entries()[1].action.clear);
}

TEST_F(FaultCommandsTest, ACommandForAnotherVehicleOrPlatoonIsNotTaken) {
  EXPECT_FALSE(commands.Take(Command(2, "ir_front", "bias", -0.08), 10, 0.1, simulated));
  EXPECT_FALSE(commands.Take(Command(1, "ir_front", "bias", -0.08, 1), 10, 0.1, simulated));
  EXPECT_TRUE(commands.log().entries().empty());
}

TEST_F(FaultCommandsTest, ARefusedCommandIsNotLogged) {
  EXPECT_FALSE(commands.Take(Command(1, "ir_front", "bias", kNan), 10, 0.1, simulated));
  EXPECT_FALSE(commands.Take(Command(1, "radar", "bias", 1.0), 10, 0.1, simulated));
  msg::FaultCommand ended = Command(1, "gyro", "bias", 1.0);
  ended.end_s(5.0);  // starts now, at 20 s: after its end
  EXPECT_FALSE(commands.Take(ended, 2000, 20.0, simulated));
  // Vehicle 0 has no front IR: SimulatedVehicle::AddFault refuses it.
  sim::SimulatedVehicle leader(config, 0, sim::InitialStates(config)[0]);
  FaultCommands leaders(0, 0, 3);
  EXPECT_FALSE(leaders.Take(Command(0, "ir_front", "bias", 1.0), 10, 0.1, {&leader, nullptr}));
  EXPECT_TRUE(commands.log().entries().empty());
  EXPECT_TRUE(leaders.log().entries().empty());
}

TEST_F(FaultCommandsTest, AReplayedVehicleTakesScalarFaultsOnItsRecordedReadings) {
  EXPECT_FALSE(commands.Take(Command(1, "gps", "bias", 1.0), 10, 0.1, replayed));
  EXPECT_FALSE(commands.Take(Command(1, "actuator", "dropout", kNan), 10, 0.1, replayed));
  ASSERT_TRUE(commands.Take(Command(1, "ir_front", "bias", -0.08), 10, 0.1, replayed));
  sim::SensorSample s;
  s.vehicle = 1;
  s.ir_front_m = 1.0;
  injector.ApplyTo(&s, 0.2);
  EXPECT_DOUBLE_EQ(s.ir_front_m, 0.92);
  EXPECT_EQ(commands.log().entries().size(), 1u);
}

TEST_F(FaultCommandsTest, TheLogIsBounded) {
  for (std::size_t i = 0; i < FaultLog::kCapacity; ++i) {
    ASSERT_TRUE(commands.Take(Command(1, "gyro", "bias", 0.01), 10, 0.1, replayed)) << i;
  }
  EXPECT_FALSE(commands.Take(Command(1, "gyro", "bias", 0.01), 10, 0.1, replayed));
  EXPECT_EQ(commands.log().entries().size(), FaultLog::kCapacity);
}

TEST_F(FaultCommandsTest, AnAnnouncedLogIsMergedAndThisVehiclesPastAppliedAtItsTick) {
  // What vehicle 2's agent announces: vehicle 1's fault (applied by the agent this one
  // replaces) at tick 300, vehicle 0's at tick 100.
  FaultCommands before(0, 1, 3);
  ASSERT_TRUE(before.Take(Command(1, "ir_front", "bias", -0.08), 300, 3.0, replayed));
  FaultCommands other(0, 0, 3);
  ASSERT_TRUE(other.Take(Command(0, "gyro", "bias", 0.01), 100, 1.0, {nullptr, &injector}));
  FaultLog announced;
  announced.Add(before.log().entries()[0]);
  announced.Add(other.log().entries()[0]);
  msg::PlatoonStart m;
  m.vehicle_id(2);
  ToMessage(announced, &m);

  sim::SensorFaultInjector fresh(config.seed, 1);
  const FaultTarget target{nullptr, &fresh};
  EXPECT_TRUE(commands.Merge(m));
  EXPECT_FALSE(commands.Merge(m));  // known already
  EXPECT_EQ(commands.log().entries().size(), 2u);
  EXPECT_EQ(commands.own_past(), 1u);
  commands.ApplyOwnPast(299, target);
  EXPECT_EQ(commands.own_past(), 1u);  // not due yet
  commands.ApplyOwnPast(300, target);
  EXPECT_EQ(commands.own_past(), 0u);
  sim::SensorSample s;
  s.vehicle = 1;
  s.ir_front_m = 1.0;
  fresh.ApplyTo(&s, 3.5);
  EXPECT_DOUBLE_EQ(s.ir_front_m, 0.92);
  // A command taken here now takes the index after the merged one.
  ASSERT_TRUE(commands.Take(Command(1, "gyro", "noise", 0.01), 400, 4.0, target));
  EXPECT_EQ(commands.log().entries().back().index, 1);
}

}  // namespace
}  // namespace fdi::services
