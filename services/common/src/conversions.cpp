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

// The wire enums list libfdi's event kinds and levels in the same order (idl/fdi.idl).
static_assert(static_cast<int>(msg::EVENT_HANDOVER) + 1 == decision::kEventTypeCount);
static_assert(static_cast<int>(msg::EVENT_DIAGNOSIS_CORRECTED) ==
              static_cast<int>(decision::EventType::kDiagnosisCorrected));
static_assert(static_cast<int>(msg::EVENT_COMMUNICATION_LOST) ==
              static_cast<int>(decision::EventType::kCommunicationLost));
static_assert(static_cast<int>(msg::LEVEL_DATA) + 1 == decision::kEventLevelCount);
static_assert(static_cast<int>(msg::LEVEL_COMMUNICATION) ==
              static_cast<int>(decision::EventLevel::kCommunication));

decision::EventType ToEventType(msg::AlarmEvent e) { return static_cast<decision::EventType>(e); }
msg::AlarmEvent ToAlarmEvent(decision::EventType t) { return static_cast<msg::AlarmEvent>(t); }

std::string LevelName(msg::AlarmLevel level) {
  return std::string(decision::ToString(static_cast<decision::EventLevel>(level)));
}

std::string EventName(msg::AlarmEvent event) {
  return std::string(decision::ToString(ToEventType(event)));
}

std::string StateName(msg::AlarmState state) {
  return state == msg::STATE_RAISED ? "raised" : "cleared";
}

std::string VehicleStateName(msg::VehicleState state) {
  switch (state) {
    case msg::VEHICLE_OK:
      return "OK";
    case msg::VEHICLE_WARN:
      return "WARN";
    case msg::VEHICLE_ERROR:
      return "ERROR";
    case msg::VEHICLE_STALE:
      return "STALE";
  }
  return "unknown";
}

void FillAlarm(const decision::FdiEvent& e, std::uint32_t platoon, msg::Alarm* out) {
  out->event(ToAlarmEvent(e.type));
  out->level(static_cast<msg::AlarmLevel>(e.level));
  out->state(decision::Raises(e.type) ? msg::STATE_RAISED : msg::STATE_CLEARED);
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
  out->corrects_vehicle(e.corrects_vehicle);
  out->corrects_component(e.corrects_component);
  out->candidates(e.candidates);
  out->message(e.message);
}

decision::FdiEvent ToFdiEvent(const msg::Alarm& a) {
  decision::FdiEvent e;
  e.t_s = a.t_s();
  e.type = ToEventType(a.event());
  e.level = static_cast<decision::EventLevel>(a.level());
  e.residual = a.residual();
  e.spacing = a.spacing();
  e.vehicle = a.vehicle();
  e.component = a.component_name();
  e.value = a.value();
  e.threshold = a.threshold();
  e.onset_s = a.onset_s();
  e.reason = a.reason();
  e.corrects_vehicle = a.corrects_vehicle();
  e.corrects_component = a.corrects_component();
  e.candidates = a.candidates();
  e.message = a.message();
  return e;
}

}  // namespace fdi::services
