// AlarmIdOf: the one place alarm ids are made; every id it makes is well-formed, and events of
// one alarm (raise and clear) share their id while different alarms do not.
#include "fdi/services/alarm_id.hpp"

#include <gtest/gtest.h>

#include <set>

namespace fdi::services {
namespace {

using decision::EventType;
using decision::FdiEvent;

TEST(AlarmId, EachKindOfEventHasItsDocumentedId) {
  EXPECT_EQ(AlarmIdOf(0, decision::SystemAlarmChange(1, true, "r1", 0, 0.1, 0.05)), "p0/system/r1");
  EXPECT_EQ(AlarmIdOf(3, decision::ComponentAlarmChange(1, true, 2, "R5", 0.1, 0.03)),
            "p3/component/v2/R5");
  EXPECT_EQ(AlarmIdOf(0, decision::SensorDataChange(1, 1, "gps", "stuck")), "p0/data/v1/gps");
  EXPECT_EQ(AlarmIdOf(0, decision::RoadsideDataChange(1, 2, "missing")), "p0/data/d2/roadside");
  FdiEvent d;
  d.type = EventType::kDiagnosis;
  d.vehicle = 1;
  d.component = "ir_front";
  EXPECT_EQ(AlarmIdOf(0, d), "p0/diagnosis/v1/ir_front");
  d.type = EventType::kDiagnosisCorrected;
  EXPECT_EQ(AlarmIdOf(0, d), "p0/diagnosis/v1/ir_front");
  EXPECT_EQ(AlarmIdOf(0, decision::CommunicationChange(0, EventType::kCommunicationLost, 4, "")),
            "p0/communication/v4");
  EXPECT_EQ(AlarmIdOf(0, decision::CommunicationChange(0, EventType::kDuplicateSource, 4, "")),
            "p0/communication/v4/duplicate_source");
  EXPECT_EQ(AlarmIdOf(0, decision::CommunicationChange(0, EventType::kUnknownVehicle, -1, "")),
            "p0/communication/unknown_vehicle");
}

TEST(AlarmId, RaiseAndClearOfOneAlarmShareTheId) {
  EXPECT_EQ(AlarmIdOf(0, decision::SystemAlarmChange(1, true, "r2", 1, 0, 0)),
            AlarmIdOf(0, decision::SystemAlarmChange(9, false, "r2", 1, 0, 0)));
  EXPECT_EQ(AlarmIdOf(0, decision::SensorDataChange(1, 1, "gyro", "non_finite")),
            AlarmIdOf(0, decision::SensorDataChange(2, 1, "gyro", "")));
  EXPECT_EQ(
      AlarmIdOf(0, decision::CommunicationChange(0, EventType::kCommunicationLost, 2, "")),
      AlarmIdOf(0, decision::CommunicationChange(0, EventType::kCommunicationRestored, 2, "")));
  EXPECT_EQ(
      AlarmIdOf(0, decision::CommunicationChange(0, EventType::kDuplicateSource, 2, "")),
      AlarmIdOf(0, decision::CommunicationChange(0, EventType::kDuplicateSourceCleared, 2, "")));
}

TEST(AlarmId, EveryIdIsWellFormedAndDistinctAlarmsDiffer) {
  std::set<std::string> ids;
  for (int v = 0; v < 3; ++v) {
    ids.insert(AlarmIdOf(7, decision::ComponentAlarmChange(0, true, v, "R1", 0, 0)));
    ids.insert(AlarmIdOf(7, decision::SensorDataChange(0, v, "ir_front", "missing")));
    ids.insert(
        AlarmIdOf(7, decision::CommunicationChange(0, EventType::kCommunicationLost, v, "")));
    ids.insert(AlarmIdOf(7, decision::CommunicationChange(0, EventType::kDuplicateSource, v, "")));
  }
  EXPECT_EQ(ids.size(), 12u);
  for (const std::string& id : ids) EXPECT_TRUE(IsWellFormedAlarmId(id)) << id;
}

TEST(AlarmId, MalformedIdsAreRecognised) {
  for (const char* bad : {"", "p0", "x0/system/r1", "p0/system/", "p0//r1", "p0/system/r 1",
                          "p0/../etc", "p/system/r1"}) {
    EXPECT_FALSE(IsWellFormedAlarmId(bad)) << bad;
  }
  EXPECT_FALSE(IsWellFormedAlarmId("p0/" + std::string(200, 'a')));
}

}  // namespace
}  // namespace fdi::services
