#pragma once

#include <limits>
#include <string>
#include <string_view>

namespace fdi::decision {

enum class EventType {
  kAlarmRaised,
  kAlarmCleared,
  kDiagnosis,
  kInvalidData,   ///< A reading was refused (NaN, Inf, out of range, stuck).
  kDataRestored,  ///< The sensor gives valid readings again.
};
enum class EventLevel { kSystem, kComponent };

/// "alarm_raised", "alarm_cleared", "diagnosis", "invalid_data", "data_restored".
std::string_view ToString(EventType t);
/// "system", "component".
std::string_view ToString(EventLevel l);

/// One thing the FDI pipeline tells its operators. Fields that do not apply are empty / −1 /
/// NaN and are left out of the JSON form.
struct FdiEvent {
  double t_s = 0.0;
  EventType type = EventType::kAlarmRaised;
  EventLevel level = EventLevel::kSystem;
  std::string residual;  ///< "r1" … (system), "R1" … "R6" (component), "" for a diagnosis.
  int spacing = -1;      ///< d_j of a system alarm or diagnosis.
  int vehicle = -1;
  std::string component;  ///< ir_front, …, actuator; the sensor of a data event.
  double value = std::numeric_limits<double>::quiet_NaN();  ///< Residual or statistic.
  double threshold = std::numeric_limits<double>::quiet_NaN();
  double onset_s = std::numeric_limits<double>::quiet_NaN();  ///< Diagnosis: the first alarm.
  std::string reason;   ///< Data events: missing, non_finite, out_of_range, stuck.
  std::string message;  ///< A readable sentence.
};

/// One JSON object on one line (no trailing newline), e.g.
/// {"t_s":28.71,"event":"diagnosis","level":"system","spacing":0,"vehicle":1,...}.
std::string ToJsonLine(const FdiEvent& e);

}  // namespace fdi::decision
