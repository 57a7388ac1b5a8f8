#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fdi::cli {

/// How a run's diagnosis compares with its fault (the CSV's `outcome` column).
enum class CampaignOutcome {
  kCorrect,         ///< "correct": the fault's vehicle and component.
  kWrongVehicle,    ///< "wrong_vehicle"
  kWrongComponent,  ///< "wrong_component": the right vehicle, another component.
  kUndiagnosed,     ///< "none": no diagnosis within the horizon.
  /// "undetermined": the right vehicle, its component undetermined (no definite diagnosis).
  kUndetermined,
  kFaultFree,  ///< "fault_free": a run without a fault.
};
std::string_view ToString(CampaignOutcome outcome);
/// The outcome of that name; std::nullopt if none has it.
std::optional<CampaignOutcome> ParseCampaignOutcome(std::string_view name);

/// The result of one run: one row of the campaign's CSV.
struct CampaignRow {
  std::string key;
  std::string scenario;
  int vehicles = 0;
  std::string detector;
  double threshold_scale = 1.0;
  double gain_spread = 0.0;        ///< Unequal gains of the run (CampaignRun::gain_spread).
  std::string component = "none";  ///< The fault's; "none" for a fault-free run.
  std::string kind;
  double magnitude = std::numeric_limits<double>::quiet_NaN();
  int fault_vehicle = -1;
  double onset_s = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t seed = 0;
  double duration_s = 0.0;
  double fault_free_s = 0.0;
  int false_alarms = 0;  ///< Alarms raised in fault-free time.
  bool detected = false;
  double detection_delay_s = std::numeric_limits<double>::quiet_NaN();
  // The same of the system level alone (the spacing bank's detector; what an ROC compares):
  int system_false_alarms = 0;
  bool system_detected = false;
  double system_detection_delay_s = std::numeric_limits<double>::quiet_NaN();
  int diagnosed_vehicle = -1;
  std::string diagnosed_component;
  double isolation_delay_s = std::numeric_limits<double>::quiet_NaN();
  CampaignOutcome outcome = CampaignOutcome::kFaultFree;
  double wall_s = 0.0;  ///< How long the run took (not part of the results).

  /// A run with a fault (component is not "none").
  bool faulty() const { return component != "none"; }
  /// The fault class: "component/kind", or "none".
  std::string FaultClass() const { return faulty() ? component + "/" + kind : "none"; }
};

/// The CSV header line and one row (no newline); numbers that are NaN are empty.
std::string CampaignCsvHeader();
std::string CampaignCsvLine(const CampaignRow& row);
/// The rows of a campaign CSV. A last line without its newline (a run interrupted while
/// writing) is left out, as if that run had not been done.
/// @throws fdi::InvalidArgument for a file that is not a campaign CSV (its header) or a
///         malformed row (naming the line).
std::vector<CampaignRow> ReadCampaignRows(const std::string& path);

}  // namespace fdi::cli
