#pragma once

#include <limits>
#include <map>
#include <string>
#include <vector>

#include "campaign_row.hpp"

namespace fdi::cli {

/// The figures of one fault class under one detector, from rows (so a long campaign can be
/// re-analysed without running it again).
struct CampaignClassSummary {
  std::string detector;
  double threshold_scale = 1.0;
  std::string fault_class;
  int runs = 0;
  int missed = 0;  ///< Faulty runs with no alarm within the horizon.
  int correct = 0, wrong_vehicle = 0, wrong_component = 0, undiagnosed = 0, undetermined = 0;
  int false_diagnoses = 0;  ///< Fault-free runs with a diagnosis.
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

/// Detection and isolation of one fault class under one detector at one magnitude (its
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

/// One operating point of an ROC: a detector at one threshold scale, its false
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
