#pragma once

#include <cstdint>
#include <string>

#include "fdi/decision/fdi_event.hpp"
#include "fdi/sim/sensor_sample.hpp"
#include "fdiPubSubTypes.h"

namespace fdi::services {

/// The wire form of one vehicle's readings (NaN stays NaN).
void ToMessage(const sim::SensorSample& s, std::uint32_t platoon, std::uint64_t seq,
               std::int64_t stamp_ns, msg::SensorSample* out);
/// The in-process form; the vehicle index comes from the key.
sim::SensorSample FromMessage(const msg::SensorSample& m);

/// The simulated state of one vehicle into its wire truth: position, speed, acceleration,
/// x, y, heading and applied input (not the ids, tick, time or length).
void FillTruthState(const sim::VehicleTruth& x, msg::VehicleTruth* out);

/// The wire event kind of a libfdi event type and back (the same kinds in the same order).
msg::AlarmEvent ToAlarmEvent(decision::EventType t);
decision::EventType ToEventType(msg::AlarmEvent e);

/// "system", "component", "communication", "data".
std::string LevelName(msg::AlarmLevel level);
/// "alarm_raised", ... (decision::ToString of the same kind).
std::string EventName(msg::AlarmEvent event);
/// "raised", "cleared".
std::string StateName(msg::AlarmState state);
/// "OK", "WARN", "ERROR", "STALE"; "unknown" for a value outside the enum (a foreign writer's).
std::string VehicleStateName(msg::VehicleState state);

/// Fills the alarm's descriptive fields from an event (not its id, run or seq); the state is
/// raised for the kinds that raise (decision::Raises).
void FillAlarm(const decision::FdiEvent& e, std::uint32_t platoon, msg::Alarm* out);
/// The event an alarm change stands for: FillAlarm's inverse (nothing is lost).
decision::FdiEvent ToFdiEvent(const msg::Alarm& a);

}  // namespace fdi::services
