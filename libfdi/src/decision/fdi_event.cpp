#include "fdi/decision/fdi_event.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

namespace fdi::decision {

std::string_view ToString(EventType t) {
  switch (t) {
    case EventType::kAlarmRaised:
      return "alarm_raised";
    case EventType::kAlarmCleared:
      return "alarm_cleared";
    case EventType::kDiagnosis:
      return "diagnosis";
    case EventType::kInvalidData:
      return "invalid_data";
    case EventType::kDataRestored:
      return "data_restored";
  }
  return "unknown";
}

std::string_view ToString(EventLevel l) {
  return l == EventLevel::kSystem ? "system" : "component";
}

std::string ToJsonLine(const FdiEvent& e) {
  nlohmann::ordered_json j;
  j["t_s"] = std::round(e.t_s * 1e6) / 1e6;
  j["event"] = ToString(e.type);
  j["level"] = ToString(e.level);
  if (!e.residual.empty()) j["residual"] = e.residual;
  if (e.spacing >= 0) j["spacing"] = e.spacing;
  if (e.vehicle >= 0) j["vehicle"] = e.vehicle;
  if (!e.component.empty()) j["component"] = e.component;
  if (std::isfinite(e.value)) j["value"] = e.value;
  if (std::isfinite(e.threshold)) j["threshold"] = e.threshold;
  if (std::isfinite(e.onset_s)) j["onset_s"] = std::round(e.onset_s * 1e6) / 1e6;
  if (!e.reason.empty()) j["reason"] = e.reason;
  if (!e.message.empty()) j["message"] = e.message;
  return j.dump();
}

}  // namespace fdi::decision
