#pragma once

#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "diagnosis_run.hpp"

namespace fdi::cli {

/// Metrics of one detector over many seeds of one scenario (`fdi evaluate`).
struct EvaluationMetrics {
  std::string detector;
  int seeds = 0;
  int faults = 0;        ///< Injected faults over all seeds.
  int false_alarms = 0;  ///< alarm_raised (system or component) in fault-free time.
  double fault_free_hours = 0.0;
  int missed = 0;                          ///< Faults with no alarm within the detection horizon.
  std::vector<double> detection_delays_s;  ///< First alarm after onset, per detected fault.
  int correctly_isolated = 0;  ///< First diagnosis after onset names vehicle and component.
  std::vector<double> isolation_delays_s;  ///< Onset to that correct diagnosis.
  /// The first alarm that led to a correct diagnosis (its onset_s) to the diagnosis: how long
  /// the isolation itself took once the fault was seen.
  std::vector<double> after_alarm_delays_s;
  int corrections = 0;  ///< diagnosis_corrected events (a provisional conclusion replaced).
  /// Confusion counts: true "vehicle/component" (or "none") → diagnosed (or "none").
  std::map<std::string, std::map<std::string, int>> confusion;

  double false_alarms_per_hour() const {
    return fault_free_hours > 0 ? false_alarms / fault_free_hours : 0.0;
  }
  double isolation_accuracy() const {
    return faults > 0 ? double(correctly_isolated) / faults : 1.0;
  }
  /// Nearest-rank percentile p of `delays`; NaN when empty.
  static double DelayPercentile(const std::vector<double>& delays, double p);
};

/// The fault-free time of a run: before the first onset, and from `settle_s` after the last
/// fault ended (none if a fault is permanent).
struct FaultFreeTime {
  FaultFreeTime(const std::vector<sim::FaultSpec>& faults, double duration_s, double settle_s);
  bool Contains(double t_s) const;
  double seconds = 0.0;  ///< Its length within the run.

 private:
  double first_onset_ = 0.0, all_clear_ = -1.0;
  bool permanent_ = false;
};

/// What a run's events say of one fault within [its onset, window_end): the first alarm
/// (detection) and the first diagnosis (isolation), whoever it names.
struct FaultScore {
  bool detected = false;
  double detection_delay_s = std::numeric_limits<double>::quiet_NaN();
  bool diagnosed = false;
  int diagnosed_vehicle = -1;
  std::string diagnosed_component;
  double isolation_delay_s = std::numeric_limits<double>::quiet_NaN();  ///< Onset → diagnosis.
  /// The diagnosis's first alarm (its onset_s) → the diagnosis; NaN if it has none.
  double after_alarm_s = std::numeric_limits<double>::quiet_NaN();
  /// Whether the diagnosis names the fault's vehicle and component.
  bool correct(const sim::FaultSpec& f) const;
  /// The diagnosis names a vehicle, its component undetermined (no definite one came).
  bool undetermined() const {
    return diagnosed && diagnosed_component == decision::kUndeterminedComponent;
  }
};
/// What tells an operator that something is wrong, for detection and false alarms: a raised
/// alarm, or the diagnosis of a sensor that gives no valid reading (decision::DataFaultDiagnoser,
/// level data: no alarm comes before it).
bool IsAlarm(const decision::FdiEvent& e);

/// `alarm_level`: count only the alarms of that level as the detection (the system level's own,
/// for an ROC); none: either level.
FaultScore ScoreFault(const std::vector<decision::FdiEvent>& events, const sim::FaultSpec& f,
                      double window_end,
                      std::optional<decision::EventLevel> alarm_level = std::nullopt);

/// Scores one diagnosis run against the faults it injected. A fault's window runs from its
/// onset to the next fault's onset (or `horizon_s` after its own, whichever is first);
/// fault-free time is the time before the first onset and after every fault has ended plus
/// `settle_s`.
void ScoreRun(const DiagnosisResult& run, double horizon_s, double settle_s, EvaluationMetrics* m);

}  // namespace fdi::cli
