// FaultLog: the platoon's run-time faults, held by every agent and carried by its
// fdi/platoon_start announcements, so that an agent restarted later replays them.
#include "fault_log.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fdiPubSubTypes.h"

namespace fdi::services {
namespace {

LoggedFault Bias(int vehicle, int index, std::int64_t tick, double value) {
  LoggedFault e;
  e.vehicle = vehicle;
  e.index = index;
  e.tick = tick;
  e.action.fault = {vehicle, sim::Component::kIrFront, sim::FaultKind::kBias, value,
                    static_cast<double>(tick) / 100.0};
  return e;
}

LoggedFault Clear(int vehicle, int index, std::int64_t tick,
                  std::optional<sim::Component> component) {
  LoggedFault e;
  e.vehicle = vehicle;
  e.index = index;
  e.tick = tick;
  e.action.clear = true;
  e.action.component = component;
  return e;
}

// The log in an announcement, serialized as a writer sends it and decoded as a reader does.
bool ThroughTheWire(const FaultLog& log, msg::PlatoonStart* back) {
  msg::PlatoonStart m;
  ToMessage(log, &m);
  msg::PlatoonStartPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  return type.serialize(&m, &payload) && type.deserialize(&payload, back);
}

TEST(FaultLog, KeepsTheEntriesInTheOrderAppliedAndNumbersEachVehicle) {
  FaultLog log;
  EXPECT_EQ(log.NextIndex(1), 0);
  EXPECT_EQ(log.Add(Bias(2, 0, 900, 0.1)), FaultLog::Merge::kAdded);
  EXPECT_EQ(log.Add(Bias(1, 0, 300, -0.08)), FaultLog::Merge::kAdded);
  EXPECT_EQ(log.Add(Clear(1, 1, 600, std::nullopt)), FaultLog::Merge::kAdded);
  ASSERT_EQ(log.entries().size(), 3u);
  EXPECT_EQ(log.entries()[0].tick, 300);
  EXPECT_EQ(log.entries()[1].tick, 600);
  EXPECT_EQ(log.entries()[2].tick, 900);
  EXPECT_EQ(log.NextIndex(1), 2);
  EXPECT_EQ(log.NextIndex(2), 1);
  EXPECT_EQ(log.NextIndex(0), 0);
  EXPECT_TRUE(log.entries()[1].action.clear);
  EXPECT_EQ(Describe(log.entries()[1]), "clear vehicle 1 every component");
}

TEST(FaultLog, TheSameEntryFromSeveralAnnouncersIsOneAndAnotherUnderItsKeyIsRefused) {
  FaultLog log;
  ASSERT_EQ(log.Add(Bias(1, 0, 300, -0.08)), FaultLog::Merge::kAdded);
  EXPECT_EQ(log.Add(Bias(1, 0, 300, -0.08)), FaultLog::Merge::kKnown);
  EXPECT_EQ(log.Add(Bias(1, 0, 300, -0.05)), FaultLog::Merge::kConflict);
  EXPECT_EQ(log.Add(Bias(1, 0, 301, -0.08)), FaultLog::Merge::kConflict);
  ASSERT_EQ(log.entries().size(), 1u);
  EXPECT_EQ(*log.entries()[0].action.fault.value, -0.08);  // the first kept
}

TEST(FaultLog, HoldsAsManyEntriesAsAnAnnouncementCarries) {
  FaultLog log;
  for (int i = 0; i < static_cast<int>(FaultLog::kCapacity); ++i) {
    ASSERT_EQ(log.Add(Bias(1, i, 100 + i, 0.01 * (i + 1))), FaultLog::Merge::kAdded);
  }
  EXPECT_TRUE(log.full());
  EXPECT_EQ(log.Add(Bias(2, 0, 5000, 0.1)), FaultLog::Merge::kFull);
  // A full log still goes over the wire whole: the IDL's bound is the capacity.
  msg::PlatoonStart back;
  ASSERT_TRUE(ThroughTheWire(log, &back));
  std::vector<std::string> problems;
  EXPECT_EQ(FromMessage(back, 3, &problems).size(), FaultLog::kCapacity);
  EXPECT_TRUE(problems.empty());
}

TEST(FaultLog, CrossesTheWireUnchanged) {
  FaultLog log;
  LoggedFault stuck;
  stuck.vehicle = 2;
  stuck.tick = 4000;
  stuck.action.fault = {
      2, sim::Component::kEncoderLeft, sim::FaultKind::kStuck, std::nullopt, 40.0, 45.5};
  log.Add(Bias(1, 0, 2800, -0.08));
  log.Add(stuck);
  log.Add(Clear(1, 1, 5000, sim::Component::kIrFront));
  log.Add(Clear(2, 1, 6000, std::nullopt));
  msg::PlatoonStart back;
  ASSERT_TRUE(ThroughTheWire(log, &back));
  std::vector<std::string> problems;
  const std::vector<LoggedFault> entries = FromMessage(back, 3, &problems);
  EXPECT_TRUE(problems.empty());
  ASSERT_EQ(entries.size(), log.entries().size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LoggedFault &a = entries[i], &b = log.entries()[i];
    EXPECT_EQ(a.vehicle, b.vehicle);
    EXPECT_EQ(a.index, b.index);
    EXPECT_EQ(a.tick, b.tick);
    EXPECT_TRUE(SameAction(a.action, b.action)) << Describe(a) << " vs " << Describe(b);
  }
  EXPECT_EQ(entries[0].action.fault.end_s, sim::kForever);
  EXPECT_FALSE(entries[1].action.fault.value.has_value());
}

TEST(FaultLog, AnEntryThatCannotBeAFaultIsLeftOutAndNamed) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto entry = [&](std::uint32_t vehicle, const char* component, const char* kind,
                         double value, double start_s, long long tick) {
    msg::LoggedFault w;
    w.vehicle_id(vehicle);
    w.tick(tick);
    w.component_name(component);
    w.kind(kind);
    w.value(value);
    w.start_s(start_s);
    w.end_s(nan);
    return w;
  };
  msg::PlatoonStart m;
  m.faults().push_back(entry(1, "ir_front", "bias", -0.08, 28.0, 2800));  // the good one
  m.faults().push_back(entry(5, "ir_front", "bias", -0.08, 28.0, 2800));
  m.faults().push_back(entry(1, "radar", "bias", -0.08, 28.0, 2800));
  m.faults().push_back(entry(1, "ir_front", "wobble", -0.08, 28.0, 2800));
  m.faults().push_back(entry(1, "ir_front", "bias", nan, 28.0, 2800));
  m.faults().push_back(entry(1, "ir_front", "bias", -0.08, nan, 2800));
  m.faults().push_back(entry(1, "ir_front", "bias", -0.08, 28.0, -1));
  std::vector<std::string> problems;
  const std::vector<LoggedFault> entries = FromMessage(m, 3, &problems);
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(Describe(entries[0]), "vehicle 1 ir_front bias -0.08 from 28 s");
  ASSERT_EQ(problems.size(), 6u);
  EXPECT_NE(problems[0].find("no such vehicle in a platoon of 3"), std::string::npos);
  EXPECT_NE(problems[1].find("unknown component 'radar'"), std::string::npos);
  EXPECT_NE(problems[2].find("'wobble'"), std::string::npos);
  EXPECT_NE(problems[3].find("a bias fault needs a value"), std::string::npos);
  EXPECT_NE(problems[4].find("no start time"), std::string::npos);
  EXPECT_NE(problems[5].find("tick out of range"), std::string::npos);
}

}  // namespace
}  // namespace fdi::services
