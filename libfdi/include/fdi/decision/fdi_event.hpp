#pragma once

#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fdi::decision {

/// What happened. The pipeline emits the first six; the RSU monitor adds the communication
/// ones. The wire enum fdi::msg::AlarmEvent (idl/fdi.idl) lists the same kinds in the same
/// order, and the JSON names below are the "event" field of every event and alarm change.
enum class EventType {
  kAlarmRaised,         ///< A residual crossed its threshold (system or component level).
  kAlarmCleared,        ///< It is back below.
  kDiagnosis,           ///< A conclusion: vehicle and component (latched).
  kDiagnosisCorrected,  ///< A later conclusion that replaces an earlier, provisional one.
  kInvalidData,         ///< A reading was refused (NaN, Inf, out of range, stuck).
  kDataRestored,        ///< The sensor gives valid readings again.
  kCommunicationLost,   ///< A vehicle went silent (RSU monitor).
  kCommunicationRestored,
  kDuplicateSource,  ///< Two writers claim one vehicle (RSU monitor).
  kDuplicateSourceCleared,
  kUnknownVehicle,  ///< Samples of a vehicle outside the roster (RSU monitor).
  /// A new monitor run of the platoon replaced the one that raised this alarm: the console
  /// closes the old run's active alarms with it and records the restart itself.
  kMonitorRestarted,
  /// A vehicle's host clock stepped, or is more than the allowed offset off the platoon clock
  /// (RSU monitor; the platoon's ticks do not depend on it, its timestamps do).
  kClockFault,
  kClockRestored,
  /// A record, never an active alarm: a platoon's monitoring moved from one roadside unit to
  /// the next (RSU monitor, docs/MOTORWAY.md).
  kHandover,
};
inline constexpr int kEventTypeCount = 15;

/// Who raised it: the spacing bank or the roadside sensor (system), a vehicle's component
/// residuals (component), the network (communication), a refused reading (data).
enum class EventLevel { kSystem, kComponent, kCommunication, kData };
inline constexpr int kEventLevelCount = 4;

/// "alarm_raised", "alarm_cleared", "diagnosis", "diagnosis_corrected", "invalid_data",
/// "data_restored", "communication_lost", "communication_restored", "duplicate_source",
/// "duplicate_source_cleared", "unknown_vehicle", "monitor_restarted", "clock_fault",
/// "clock_restored", "handover".
std::string_view ToString(EventType t);
std::optional<EventType> ParseEventType(std::string_view name);
/// "system", "component", "communication", "data".
std::string_view ToString(EventLevel l);
std::optional<EventLevel> ParseEventLevel(std::string_view name);

/// Whether an event of this kind raises (or latches) its alarm; false for the kinds that
/// clear one (alarm_cleared, data_restored, communication_restored, duplicate_source_cleared,
/// monitor_restarted, clock_restored, handover).
bool Raises(EventType t);
/// A diagnosis or a corrected diagnosis: a latched conclusion.
inline bool IsDiagnosis(EventType t) {
  return t == EventType::kDiagnosis || t == EventType::kDiagnosisCorrected;
}

/// The component of a diagnosis that names a vehicle but not which of its components failed:
/// no signature matched and the evidence excludes not every sensor (FdiEvent::candidates).
inline constexpr std::string_view kUndeterminedComponent = "undetermined";

/// One thing the FDI tells its operators. Fields that do not apply are empty / −1 / NaN and
/// are left out of the JSON form.
struct FdiEvent {
  double t_s = 0.0;
  EventType type = EventType::kAlarmRaised;
  EventLevel level = EventLevel::kSystem;
  std::string residual;  ///< "r1" … (system), "R1" … "R6" (component), the channel of a diagnosis.
  int spacing = -1;      ///< d_j of a system alarm, roadside data event or diagnosis.
  int vehicle = -1;
  std::string component;  ///< ir_front, …, actuator, undetermined; the sensor of a data event.
  /// An undetermined diagnosis: the components still open (sensors, then "actuator").
  std::vector<std::string> candidates;
  double value = std::numeric_limits<double>::quiet_NaN();  ///< Residual or statistic.
  double threshold = std::numeric_limits<double>::quiet_NaN();
  double onset_s = std::numeric_limits<double>::quiet_NaN();  ///< Diagnosis: the first alarm.
  std::string reason;  ///< Data events: missing, non_finite, out_of_range, stuck.
  /// A corrected diagnosis: the vehicle and component of the conclusion it replaces.
  int corrects_vehicle = -1;
  std::string corrects_component;
  std::string message;  ///< A readable sentence.
};

/// The JSON object of one event, the one form used by `fdi diagnose --events`, `host_console
/// history --json` and the web API's history (which add their own fields to it):
/// {"t_s":28.71,"event":"diagnosis","level":"system","spacing":0,"vehicle":1,...}. Fields that
/// do not apply are left out; times are rounded to the microsecond.
nlohmann::ordered_json ToJson(const FdiEvent& e);
/// ToJson(e) on one line (no trailing newline).
std::string ToJsonLine(const FdiEvent& e);

// Event factories: the one place each kind of event and its message are written.

/// r_j (`residual`, the channel's name) raised above / cleared below its threshold; it
/// watches spacing d_{spacing}.
FdiEvent SystemAlarmChange(double t_s, bool raised, const std::string& residual, int spacing,
                           double statistic, double threshold);
/// A component residual (`residual`, "R1" … "R6") of `vehicle` raised / cleared.
FdiEvent ComponentAlarmChange(double t_s, bool raised, int vehicle, std::string_view residual,
                              double value, double threshold);
/// A sensor of `vehicle` refused for `reason` (data_restored when `reason` is empty).
FdiEvent SensorDataChange(double t_s, int vehicle, std::string_view component,
                          std::string_view reason);
/// The roadside spacing sensor of d_{spacing} refused for `reason` (restored when empty).
FdiEvent RoadsideDataChange(double t_s, int spacing, std::string_view reason);
/// A communication event of the RSU monitor about `vehicle` (−1: none).
FdiEvent CommunicationChange(double t_s, EventType type, int vehicle, std::string message);

}  // namespace fdi::decision
