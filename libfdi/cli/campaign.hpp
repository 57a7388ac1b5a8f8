#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fdi/decision/residual_evaluator.hpp"
#include "fdi/sim/fault.hpp"

namespace fdi::cli {

/// One run of a fault campaign (`fdi evaluate --campaign`, issue #15): a base scenario (its
/// platoon, gains, leader manoeuvres, noise and FDI parameters), a platoon size, a detector, at
/// most one fault (none: a fault-free run, for false alarms) and a noise seed.
struct CampaignRun {
  std::string scenario;       ///< The base scenario file.
  std::string scenario_name;  ///< Its file name without .yaml (rows and keys name it so).
  int vehicles = 0;
  std::string detector;          ///< adaptive, fixed, cusum, glr
  double threshold_scale = 1.0;  ///< The detector's threshold × this (an ROC's operating point).
  std::optional<sim::FaultSpec> fault;
  std::uint64_t seed = 1;
  double gain_spread = 0.0;  ///< Unequal gains (model::SpreadGains); 0: the scenario's.

  /// What identifies the run among the rows (a resumed campaign skips the runs it has):
  /// "paper_a|n=5|adaptive|ir_front/bias/-0.08/v1/20-inf|seed=3" (with "|x=2" after the
  /// detector for a threshold scale other than 1, "|g=0.3" after the size for a gain spread).
  std::string Key() const;
};

/// A campaign file, expanded into its runs. Every list of the file is an axis of a grid (the
/// runs are every combination); `sample: K` keeps K of them drawn at random (`sample_seed`).
struct Campaign {
  std::string name;
  std::string file;
  std::optional<double> duration_s;  ///< Replaces each scenario's duration.
  double horizon_s = 10.0;  ///< A fault must be detected and isolated within this after onset.
  std::vector<CampaignRun> runs;
  /// Combinations left out because the fault's vehicle is not in the platoon size.
  int skipped_combinations = 0;
};

/// Reads and expands a campaign file (YAML, docs/EVALUATION.md "Campaigns"). Scenario paths are
/// relative to the file.
/// @throws fdi::InvalidArgument naming the file, the line and the key of every mistake.
Campaign LoadCampaign(const std::string& path);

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
  /// correct, wrong_vehicle, wrong_component, none (no diagnosis within the horizon), or
  /// fault_free.
  std::string outcome;
  double wall_s = 0.0;  ///< How long the run took (not part of the results).

  /// The fault class: "component/kind", or "none".
  std::string FaultClass() const { return component == "none" ? "none" : component + "/" + kind; }
};

/// Simulates and diagnoses one run and scores it.
/// @throws fdi::InvalidArgument for a scenario the run cannot be made of.
CampaignRow RunCampaignRun(const Campaign& campaign, const CampaignRun& run);

/// The CSV header line and one row (no newline); numbers that are NaN are empty.
std::string CampaignCsvHeader();
std::string CampaignCsvLine(const CampaignRow& row);
/// The rows of a campaign CSV. A last line without its newline (a run interrupted while
/// writing) is left out, as if that run had not been done.
/// @throws fdi::InvalidArgument for a file that is not a campaign CSV (its header) or a
///         malformed row (naming the line).
std::vector<CampaignRow> ReadCampaignRows(const std::string& path);

/// The figures of one fault class under one detector, from rows (so a long campaign can be
/// re-analysed without running it again).
struct CampaignClassSummary {
  std::string detector;
  double threshold_scale = 1.0;
  std::string fault_class;
  int runs = 0;
  int missed = 0;  ///< Faulty runs with no alarm within the horizon.
  int correct = 0, wrong_vehicle = 0, wrong_component = 0, undiagnosed = 0;
  int false_alarms = 0;
  double fault_free_hours = 0.0;
  std::vector<double> detection_delays_s, isolation_delays_s;  ///< Isolation: correct ones.
  /// True "vehicle V component" → diagnosed ("none" if none) → count.
  std::map<std::string, std::map<std::string, int>> confusion;

  double missed_rate() const;
  double false_alarms_per_hour() const;
};
std::vector<CampaignClassSummary> SummarizeCampaign(const std::vector<CampaignRow>& rows);

/// How far a fault of `kind` with `magnitude` is from no fault: |magnitude|, for a gain
/// |magnitude − 1|; NaN without a magnitude.
double FaultSize(const std::string& kind, double magnitude);

/// Detection and isolation of one fault class under one detector at one magnitude (issue #15,
/// sensitivity): how often, and how fast.
struct CampaignSensitivityPoint {
  std::string detector;
  double threshold_scale = 1.0;
  std::string fault_class;
  double magnitude = std::numeric_limits<double>::quiet_NaN();  ///< NaN: a kind without one.
  std::string kind;
  int runs = 0, detected = 0, correct = 0;
  std::vector<double> detection_delays_s, isolation_delays_s;
  double detected_rate() const { return runs ? static_cast<double>(detected) / runs : 0.0; }
  double correct_rate() const { return runs ? static_cast<double>(correct) / runs : 0.0; }
  /// How far from no fault: |magnitude|, for a gain |magnitude − 1| (FaultSize).
  double size() const { return FaultSize(kind, magnitude); }
};
/// One point per (detector, fault class, magnitude) of the faulty rows, sorted by |magnitude|.
std::vector<CampaignSensitivityPoint> CampaignSensitivity(const std::vector<CampaignRow>& rows);
/// The smallest size (FaultSize) of `points` (one detector and class) detected in ≥ `rate` of
/// its runs, every larger one too (NaN if none is).
double SmallestReliablyDetected(const std::vector<CampaignSensitivityPoint>& points,
                                const std::string& detector, double threshold_scale,
                                const std::string& fault_class, double rate = 0.95);

/// One operating point of an ROC (issue #15): a detector at one threshold scale, its false
/// alarms per hour over the fault-free time of every run, and over the faulty runs the missed
/// share and the detection delay — of the system level alone: the component residuals, whose
/// fixed thresholds are the same whatever the detector, would blur the comparison.
struct CampaignRocPoint {
  std::string detector;
  double threshold_scale = 1.0;
  int false_alarms = 0;
  double fault_free_hours = 0.0;
  int faulty_runs = 0, missed = 0;
  std::vector<double> detection_delays_s;
  double false_alarms_per_hour() const;
  double missed_rate() const;
};
/// One point per (detector, threshold scale), sorted so.
std::vector<CampaignRocPoint> CampaignRoc(const std::vector<CampaignRow>& rows);

}  // namespace fdi::cli
