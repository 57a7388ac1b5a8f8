#include "fdi/services/alarm_id.hpp"

#include <regex>

namespace fdi::services {

std::string AlarmIdOf(int platoon, const decision::FdiEvent& e) {
  using decision::EventType;
  const std::string p = "p" + std::to_string(platoon);
  const std::string vehicle = "v" + std::to_string(e.vehicle);
  switch (e.type) {
    case EventType::kAlarmRaised:
    case EventType::kAlarmCleared:
      if (e.level == decision::EventLevel::kSystem) return p + "/system/" + e.residual;
      return p + "/component/" + vehicle + "/" + e.residual;
    case EventType::kDiagnosis:
    case EventType::kDiagnosisCorrected:
      return p + "/diagnosis/" + vehicle + "/" + (e.component.empty() ? "unknown" : e.component);
    case EventType::kInvalidData:
    case EventType::kDataRestored:
      if (e.vehicle < 0) return p + "/data/d" + std::to_string(e.spacing) + "/" + e.component;
      return p + "/data/" + vehicle + "/" + e.component;
    case EventType::kCommunicationLost:
    case EventType::kCommunicationRestored:
      return p + "/communication/" + vehicle;
    case EventType::kDuplicateSource:
    case EventType::kDuplicateSourceCleared:
      return p + "/communication/" + vehicle + "/duplicate_source";
    case EventType::kUnknownVehicle:
      return p + "/communication/unknown_vehicle";
    case EventType::kMonitorRestarted:
      return p + "/monitor";
    case EventType::kClockFault:
    case EventType::kClockRestored:
      return p + "/clock/" + vehicle;
    case EventType::kHandover:
      return p + "/handover";
  }
  return p + "/other";
}

bool IsWellFormedAlarmId(const std::string& id) {
  static const std::regex kAlarmId("p[0-9]+(/[A-Za-z0-9_]+)+");
  return !id.empty() && id.size() <= 200 && std::regex_match(id, kAlarmId);
}

}  // namespace fdi::services
