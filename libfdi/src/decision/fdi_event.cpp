#include "fdi/decision/fdi_event.hpp"

#include <array>
#include <cmath>

namespace fdi::decision {
namespace {

constexpr std::array<std::string_view, kEventTypeCount> kEventNames = {"alarm_raised",
                                                                       "alarm_cleared",
                                                                       "diagnosis",
                                                                       "diagnosis_corrected",
                                                                       "invalid_data",
                                                                       "data_restored",
                                                                       "communication_lost",
                                                                       "communication_restored",
                                                                       "duplicate_source",
                                                                       "duplicate_source_cleared",
                                                                       "unknown_vehicle",
                                                                       "monitor_restarted",
                                                                       "clock_fault",
                                                                       "clock_restored",
                                                                       "handover"};
constexpr std::array<std::string_view, kEventLevelCount> kLevelNames = {"system", "component",
                                                                        "communication", "data"};

double RoundedTime(double t_s) { return std::round(t_s * 1e6) / 1e6; }

}  // namespace

std::string_view ToString(EventType t) {
  const auto i = static_cast<std::size_t>(t);
  return i < kEventNames.size() ? kEventNames[i] : "unknown";
}

std::optional<EventType> ParseEventType(std::string_view name) {
  for (std::size_t i = 0; i < kEventNames.size(); ++i) {
    if (kEventNames[i] == name) return static_cast<EventType>(i);
  }
  return std::nullopt;
}

std::string_view ToString(EventLevel l) {
  const auto i = static_cast<std::size_t>(l);
  return i < kLevelNames.size() ? kLevelNames[i] : "unknown";
}

std::optional<EventLevel> ParseEventLevel(std::string_view name) {
  for (std::size_t i = 0; i < kLevelNames.size(); ++i) {
    if (kLevelNames[i] == name) return static_cast<EventLevel>(i);
  }
  return std::nullopt;
}

bool Raises(EventType t) {
  switch (t) {
    case EventType::kAlarmCleared:
    case EventType::kDataRestored:
    case EventType::kCommunicationRestored:
    case EventType::kDuplicateSourceCleared:
    case EventType::kMonitorRestarted:
    case EventType::kClockRestored:
    case EventType::kHandover:
      return false;
    default:
      return true;
  }
}

nlohmann::ordered_json ToJson(const FdiEvent& e) {
  nlohmann::ordered_json j;
  j["t_s"] = RoundedTime(e.t_s);
  j["event"] = ToString(e.type);
  j["level"] = ToString(e.level);
  if (!e.residual.empty()) j["residual"] = e.residual;
  if (e.spacing >= 0) j["spacing"] = e.spacing;
  if (e.vehicle >= 0) j["vehicle"] = e.vehicle;
  if (!e.component.empty()) j["component"] = e.component;
  if (!e.candidates.empty()) j["candidates"] = e.candidates;
  if (std::isfinite(e.value)) j["value"] = e.value;
  if (std::isfinite(e.threshold)) j["threshold"] = e.threshold;
  if (std::isfinite(e.onset_s)) j["onset_s"] = RoundedTime(e.onset_s);
  if (!e.reason.empty()) j["reason"] = e.reason;
  if (e.corrects_vehicle >= 0) j["corrects_vehicle"] = e.corrects_vehicle;
  if (!e.corrects_component.empty()) j["corrects_component"] = e.corrects_component;
  if (!e.message.empty()) j["message"] = e.message;
  return j;
}

std::string ToJsonLine(const FdiEvent& e) {
  // Text from the wire may be any bytes: invalid UTF-8 is replaced, never thrown on.
  return ToJson(e).dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

FdiEvent SystemAlarmChange(double t_s, bool raised, const std::string& residual, int spacing,
                           double statistic, double threshold) {
  FdiEvent e;
  e.t_s = t_s;
  e.type = raised ? EventType::kAlarmRaised : EventType::kAlarmCleared;
  e.level = EventLevel::kSystem;
  e.residual = residual;
  e.spacing = spacing;
  e.value = statistic;
  e.threshold = threshold;
  e.message = raised ? residual + " above its threshold (spacing d" + std::to_string(spacing) + ")"
                     : residual + " back below its threshold";
  return e;
}

FdiEvent ComponentAlarmChange(double t_s, bool raised, int vehicle, std::string_view residual,
                              double value, double threshold) {
  FdiEvent e;
  e.t_s = t_s;
  e.type = raised ? EventType::kAlarmRaised : EventType::kAlarmCleared;
  e.level = EventLevel::kComponent;
  e.residual = std::string(residual);
  e.vehicle = vehicle;
  e.value = value;
  e.threshold = threshold;
  e.message = e.residual + " of vehicle " + std::to_string(vehicle) +
              (raised ? " above its threshold" : " back below its threshold");
  return e;
}

FdiEvent SensorDataChange(double t_s, int vehicle, std::string_view component,
                          std::string_view reason) {
  FdiEvent e;
  e.t_s = t_s;
  e.level = EventLevel::kData;
  e.vehicle = vehicle;
  e.component = std::string(component);
  if (reason.empty()) {
    e.type = EventType::kDataRestored;
    e.message =
        e.component + " of vehicle " + std::to_string(vehicle) + " gives valid readings again";
  } else {
    e.type = EventType::kInvalidData;
    e.reason = std::string(reason);
    e.message =
        e.component + " of vehicle " + std::to_string(vehicle) + " readings refused: " + e.reason;
  }
  return e;
}

FdiEvent RoadsideDataChange(double t_s, int spacing, std::string_view reason) {
  FdiEvent e;
  e.t_s = t_s;
  e.level = EventLevel::kData;
  e.spacing = spacing;
  e.component = "roadside";
  e.type = reason.empty() ? EventType::kDataRestored : EventType::kInvalidData;
  e.reason = std::string(reason);
  e.message = "roadside spacing d" + std::to_string(spacing) +
              (reason.empty() ? " valid again" : " refused: " + e.reason);
  return e;
}

FdiEvent CommunicationChange(double t_s, EventType type, int vehicle, std::string message) {
  FdiEvent e;
  e.t_s = t_s;
  e.type = type;
  e.level = EventLevel::kCommunication;
  e.vehicle = vehicle;
  e.message = std::move(message);
  return e;
}

}  // namespace fdi::decision
