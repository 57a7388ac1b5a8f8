#include "fdi/services/conversions.hpp"

#include <cmath>

namespace fdi::services {

void ToMessage(const sim::SensorSample& s, std::uint32_t platoon, std::uint64_t seq,
               std::int64_t stamp_ns, msg::SensorSample* out) {
  out->platoon_id(platoon);
  out->vehicle_id(static_cast<std::uint32_t>(s.vehicle));
  out->position(static_cast<std::uint32_t>(s.vehicle));
  out->seq(seq);
  out->tick(s.tick);
  out->t_s(s.t_s);
  out->stamp_ns(stamp_ns);
  out->ir_front_m(s.ir_front_m);
  out->ir_rear_m(s.ir_rear_m);
  out->wheel_left_rad_s(s.wheel_left_rad_s);
  out->wheel_right_rad_s(s.wheel_right_rad_s);
  out->gyro_rad_s(s.gyro_rad_s);
  out->accel_m_s2(s.accel_m_s2);
  out->gps_lat_deg(s.gps_lat_deg);
  out->gps_lon_deg(s.gps_lon_deg);
  out->gps_fresh(s.gps_fresh);
  out->v_ref_m_s(s.v_ref_m_s);
}

void FillTruthState(const sim::VehicleTruth& x, msg::VehicleTruth* out) {
  out->position_m(x.position_m);
  out->speed_m_s(x.speed_m_s);
  out->accel_m_s2(x.accel_m_s2);
  out->x_m(x.x_m);
  out->y_m(x.y_m);
  out->heading_rad(x.heading_rad);
  out->u_applied_m_s2(x.u_applied_m_s2);
}

sim::SensorSample FromMessage(const msg::SensorSample& m) {
  sim::SensorSample s;
  s.vehicle = static_cast<int>(m.vehicle_id());
  s.tick = m.tick();
  s.t_s = m.t_s();
  s.ir_front_m = m.ir_front_m();
  s.ir_rear_m = m.ir_rear_m();
  s.wheel_left_rad_s = m.wheel_left_rad_s();
  s.wheel_right_rad_s = m.wheel_right_rad_s();
  s.gyro_rad_s = m.gyro_rad_s();
  s.accel_m_s2 = m.accel_m_s2();
  s.gps_lat_deg = m.gps_lat_deg();
  s.gps_lon_deg = m.gps_lon_deg();
  s.gps_fresh = m.gps_fresh();
  s.v_ref_m_s = m.v_ref_m_s();
  return s;
}

std::string LevelName(msg::AlarmLevel level) {
  switch (level) {
    case msg::LEVEL_SYSTEM:
      return "system";
    case msg::LEVEL_COMPONENT:
      return "component";
    case msg::LEVEL_COMMUNICATION:
      return "communication";
    case msg::LEVEL_DATA:
      return "data";
  }
  return "unknown";
}

std::string StateName(msg::AlarmState state) {
  return state == msg::STATE_RAISED ? "raised" : "cleared";
}

void FillAlarm(const decision::FdiEvent& e, std::uint32_t platoon, msg::Alarm* out) {
  using decision::EventType;
  out->event(std::string(decision::ToString(e.type)));
  const bool data = e.type == EventType::kInvalidData || e.type == EventType::kDataRestored;
  out->level(data                                       ? msg::LEVEL_DATA
             : e.level == decision::EventLevel::kSystem ? msg::LEVEL_SYSTEM
                                                        : msg::LEVEL_COMPONENT);
  out->state(e.type == EventType::kAlarmCleared || e.type == EventType::kDataRestored
                 ? msg::STATE_CLEARED
                 : msg::STATE_RAISED);
  out->platoon_id(platoon);
  out->spacing(e.spacing);
  out->vehicle(e.vehicle);
  out->component_name(e.component);
  out->residual(e.residual);
  out->value(e.value);
  out->threshold(e.threshold);
  out->onset_s(e.onset_s);
  out->t_s(e.t_s);
  out->reason(e.reason);
  out->message(e.message);
}

decision::FdiEvent ToFdiEvent(const msg::Alarm& a) {
  using decision::EventType;
  decision::FdiEvent e;
  e.t_s = a.t_s();
  const std::string& ev = a.event();
  if (ev == "alarm_cleared" || ev == "communication_restored") {
    e.type = EventType::kAlarmCleared;
  } else if (ev == "diagnosis") {
    e.type = EventType::kDiagnosis;
  } else if (ev == "invalid_data") {
    e.type = EventType::kInvalidData;
  } else if (ev == "data_restored") {
    e.type = EventType::kDataRestored;
  } else {
    e.type = EventType::kAlarmRaised;
  }
  e.level = a.level() == msg::LEVEL_SYSTEM ? decision::EventLevel::kSystem
                                           : decision::EventLevel::kComponent;
  e.residual = a.residual();
  e.spacing = a.spacing();
  e.vehicle = a.vehicle();
  e.component = a.component_name();
  e.value = a.value();
  e.threshold = a.threshold();
  e.onset_s = a.onset_s();
  e.reason = a.reason();
  e.message = a.message();
  return e;
}

}  // namespace fdi::services
