// FdiEvent: names of every kind and level round-trip, raising vs clearing kinds, the JSON
// form (fields that do not apply are left out), and the factories' messages.
#include "fdi/decision/fdi_event.hpp"

#include <gtest/gtest.h>

#include <set>

namespace fdi::decision {
namespace {

TEST(FdiEvent, EveryKindAndLevelHasADistinctNameThatParsesBack) {
  std::set<std::string_view> names;
  for (int k = 0; k < kEventTypeCount; ++k) {
    const auto t = static_cast<EventType>(k);
    names.insert(ToString(t));
    EXPECT_EQ(ParseEventType(ToString(t)), t);
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(kEventTypeCount));
  for (int k = 0; k < kEventLevelCount; ++k) {
    const auto l = static_cast<EventLevel>(k);
    EXPECT_EQ(ParseEventLevel(ToString(l)), l);
  }
  EXPECT_FALSE(ParseEventType("alarm").has_value());
  EXPECT_FALSE(ParseEventLevel("network").has_value());
}

TEST(FdiEvent, OnlyTheClearingKindsClear) {
  int clearing = 0;
  for (int k = 0; k < kEventTypeCount; ++k) clearing += Raises(static_cast<EventType>(k)) ? 0 : 1;
  EXPECT_EQ(clearing, 7);
  EXPECT_FALSE(Raises(EventType::kMonitorRestarted));
  EXPECT_FALSE(Raises(EventType::kHandover));
  EXPECT_FALSE(Raises(EventType::kClockRestored));
  EXPECT_TRUE(Raises(EventType::kClockFault));
  EXPECT_FALSE(Raises(EventType::kAlarmCleared));
  EXPECT_TRUE(Raises(EventType::kDiagnosisCorrected));
  EXPECT_TRUE(IsDiagnosis(EventType::kDiagnosisCorrected));
  EXPECT_FALSE(IsDiagnosis(EventType::kAlarmRaised));
}

TEST(FdiEvent, JsonLeavesOutWhatDoesNotApply) {
  const FdiEvent e = SystemAlarmChange(28.7100004, true, "r1", 0, 0.05, 0.02);
  const nlohmann::ordered_json j = ToJson(e);
  EXPECT_EQ(j["t_s"], 28.71);
  EXPECT_EQ(j["event"], "alarm_raised");
  EXPECT_EQ(j["level"], "system");
  EXPECT_EQ(j["residual"], "r1");
  EXPECT_EQ(j["spacing"], 0);
  EXPECT_EQ(j["message"], "r1 above its threshold (spacing d0)");
  for (const char* absent :
       {"vehicle", "component", "candidates", "onset_s", "reason", "corrects_vehicle"}) {
    EXPECT_FALSE(j.contains(absent)) << absent;
  }
  EXPECT_EQ(ToJsonLine(e), j.dump());
}

TEST(FdiEvent, AnUndeterminedDiagnosisCarriesItsCandidatesAsAnArray) {
  FdiEvent e;
  e.type = EventType::kDiagnosis;
  e.vehicle = 2;
  e.component = std::string(kUndeterminedComponent);
  e.candidates = {"ir_front", "actuator"};
  const nlohmann::ordered_json j = ToJson(e);
  EXPECT_EQ(j["component"], "undetermined");
  EXPECT_EQ(j["candidates"], nlohmann::ordered_json::array({"ir_front", "actuator"}));
}

TEST(FdiEvent, FactoriesSayWhatHappened) {
  const FdiEvent c = ComponentAlarmChange(1, false, 2, "R3", 0.01, 0.02);
  EXPECT_EQ(c.type, EventType::kAlarmCleared);
  EXPECT_EQ(c.level, EventLevel::kComponent);
  EXPECT_EQ(c.message, "R3 of vehicle 2 back below its threshold");
  const FdiEvent d = SensorDataChange(1, 1, "gyro", "stuck");
  EXPECT_EQ(d.type, EventType::kInvalidData);
  EXPECT_EQ(d.level, EventLevel::kData);
  EXPECT_EQ(d.message, "gyro of vehicle 1 readings refused: stuck");
  EXPECT_EQ(SensorDataChange(1, 1, "gyro", "").type, EventType::kDataRestored);
  const FdiEvent r = RoadsideDataChange(1, 1, "missing");
  EXPECT_EQ(r.component, "roadside");
  EXPECT_EQ(r.spacing, 1);
  EXPECT_EQ(r.vehicle, -1);
  EXPECT_EQ(RoadsideDataChange(1, 1, "").message, "roadside spacing d1 valid again");
}

}  // namespace
}  // namespace fdi::decision
