// services/common/conversions: samples keep every reading (NaN too) over the wire form, and an
// alarm change stands for exactly the event it was made from (nothing lost, every kind).
#include "fdi/services/conversions.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fdi::services {
namespace {

using decision::EventType;

TEST(Conversions, ASampleSurvivesTheWireFormBitForBit) {
  sim::SensorSample s;
  s.vehicle = 2;
  s.tick = 1234;
  s.t_s = 12.34;
  s.ir_front_m = 0.4987654321;
  s.ir_rear_m = sim::kNoReading;
  s.wheel_left_rad_s = 6.1;
  s.wheel_right_rad_s = -6.2;
  s.gyro_rad_s = 1e-300;
  s.accel_m_s2 = -0.0;
  s.gps_lat_deg = 45.75000001;
  s.gps_lon_deg = 21.23;
  s.gps_fresh = true;
  s.v_ref_m_s = 0.2;
  msg::SensorSample m;
  ToMessage(s, 5, 99, 777, &m);
  EXPECT_EQ(m.platoon_id(), 5u);
  EXPECT_EQ(m.vehicle_id(), 2u);
  EXPECT_EQ(m.seq(), 99u);
  EXPECT_EQ(m.stamp_ns(), 777);
  const sim::SensorSample back = FromMessage(m);
  EXPECT_EQ(back.vehicle, 2);
  EXPECT_EQ(back.tick, 1234);
  EXPECT_EQ(back.t_s, s.t_s);
  EXPECT_EQ(back.ir_front_m, s.ir_front_m);
  EXPECT_TRUE(std::isnan(back.ir_rear_m));
  EXPECT_EQ(back.wheel_left_rad_s, s.wheel_left_rad_s);
  EXPECT_EQ(back.wheel_right_rad_s, s.wheel_right_rad_s);
  EXPECT_EQ(back.gyro_rad_s, s.gyro_rad_s);
  EXPECT_TRUE(std::signbit(back.accel_m_s2));
  EXPECT_EQ(back.gps_lat_deg, s.gps_lat_deg);
  EXPECT_EQ(back.gps_lon_deg, s.gps_lon_deg);
  EXPECT_TRUE(back.gps_fresh);
  EXPECT_EQ(back.v_ref_m_s, s.v_ref_m_s);
}

TEST(Conversions, EveryEventKindRoundTripsThroughAnAlarm) {
  for (int k = 0; k < decision::kEventTypeCount; ++k) {
    decision::FdiEvent e;
    e.t_s = 28.71;
    e.type = static_cast<EventType>(k);
    e.level = static_cast<decision::EventLevel>(k % decision::kEventLevelCount);
    e.residual = "r1";
    e.spacing = 0;
    e.vehicle = 1;
    e.component = "ir_front";
    e.value = 0.5;
    e.threshold = 0.25;
    e.onset_s = 28.0;
    e.reason = "stuck";
    e.corrects_vehicle = 1;
    e.corrects_component = "actuator";
    e.candidates = {"ir_front", "actuator"};
    e.message = "a message";
    msg::Alarm a;
    FillAlarm(e, 3, &a);
    EXPECT_EQ(a.platoon_id(), 3u);
    EXPECT_EQ(a.state(), decision::Raises(e.type) ? msg::STATE_RAISED : msg::STATE_CLEARED);
    EXPECT_EQ(EventName(a.event()), decision::ToString(e.type));
    EXPECT_EQ(LevelName(a.level()), decision::ToString(e.level));
    // The same JSON: the event is all there after the trip.
    EXPECT_EQ(decision::ToJsonLine(ToFdiEvent(a)), decision::ToJsonLine(e))
        << decision::ToString(e.type);
  }
}

TEST(Conversions, ClearingKindsClear) {
  for (EventType t : {EventType::kAlarmCleared, EventType::kDataRestored,
                      EventType::kCommunicationRestored, EventType::kDuplicateSourceCleared}) {
    decision::FdiEvent e;
    e.type = t;
    msg::Alarm a;
    FillAlarm(e, 0, &a);
    EXPECT_EQ(a.state(), msg::STATE_CLEARED) << decision::ToString(t);
  }
}

// The names the web console's JSON and the terminal show (the browser expects these strings).
TEST(Conversions, AVehicleStateHasTheNameTheConsoleShows) {
  EXPECT_EQ(VehicleStateName(msg::VEHICLE_OK), "OK");
  EXPECT_EQ(VehicleStateName(msg::VEHICLE_WARN), "WARN");
  EXPECT_EQ(VehicleStateName(msg::VEHICLE_ERROR), "ERROR");
  EXPECT_EQ(VehicleStateName(msg::VEHICLE_STALE), "STALE");
  // CDR does not check an enum's range: a foreign writer's value is named, not trusted.
  EXPECT_EQ(VehicleStateName(static_cast<msg::VehicleState>(17)), "unknown");
}

}  // namespace
}  // namespace fdi::services
