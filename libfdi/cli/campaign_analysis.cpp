// A campaign's figures from its rows: per fault class, per magnitude (sensitivity) and per
// operating point (ROC), so that a long campaign can be re-analysed without running it again.
#include "campaign_analysis.hpp"

#include <cmath>
#include <tuple>
#include <utility>

namespace fdi::cli {

double CampaignClassSummary::missed_rate() const {
  const int faulty = fault_class == "none" ? 0 : runs;
  return faulty > 0 ? static_cast<double>(missed) / faulty
                    : std::numeric_limits<double>::quiet_NaN();
}

double CampaignClassSummary::false_alarms_per_hour() const {
  return fault_free_hours > 0 ? false_alarms / fault_free_hours
                              : std::numeric_limits<double>::quiet_NaN();
}

std::vector<CampaignClassSummary> SummarizeCampaign(const std::vector<CampaignRow>& rows) {
  std::map<std::tuple<std::string, double, std::string>, CampaignClassSummary> by;
  for (const CampaignRow& r : rows) {
    CampaignClassSummary& s = by[{r.detector, r.threshold_scale, r.FaultClass()}];
    s.detector = r.detector;
    s.threshold_scale = r.threshold_scale;
    s.fault_class = r.FaultClass();
    ++s.runs;
    s.false_alarms += r.false_alarms;
    s.fault_free_hours += r.fault_free_s / 3600.0;
    if (!r.faulty()) {
      s.false_diagnoses += r.diagnosed_vehicle >= 0;
      continue;
    }
    if (r.detected) {
      s.detection_delays_s.push_back(r.detection_delay_s);
    } else {
      ++s.missed;
    }
    const std::string truth = "vehicle " + std::to_string(r.fault_vehicle) + " " + r.component;
    if (r.outcome == CampaignOutcome::kUndiagnosed) {
      ++s.undiagnosed;
      ++s.confusion[truth]["none"];
      continue;
    }
    ++s.confusion[truth]
                 ["vehicle " + std::to_string(r.diagnosed_vehicle) + " " + r.diagnosed_component];
    if (r.outcome == CampaignOutcome::kCorrect) {
      ++s.correct;
      s.isolation_delays_s.push_back(r.isolation_delay_s);
    } else if (r.outcome == CampaignOutcome::kWrongVehicle) {
      ++s.wrong_vehicle;
    } else if (r.outcome == CampaignOutcome::kUndetermined) {
      ++s.undetermined;
    } else {
      ++s.wrong_component;
    }
  }
  std::vector<CampaignClassSummary> out;
  for (auto& [key, s] : by) out.push_back(std::move(s));
  return out;
}

double FaultSize(const std::string& kind, double magnitude) {
  if (std::isnan(magnitude)) return std::numeric_limits<double>::quiet_NaN();
  return kind == "gain" ? std::abs(magnitude - 1.0) : std::abs(magnitude);
}

std::vector<CampaignSensitivityPoint> CampaignSensitivity(const std::vector<CampaignRow>& rows) {
  // Keyed by |magnitude| so that the points of a class come in order of size; a kind without a
  // magnitude (stuck, dropout) has one point, NaN.
  std::map<std::tuple<std::string, double, std::string, double, double>, CampaignSensitivityPoint>
      by;
  for (const CampaignRow& r : rows) {
    if (!r.faulty()) continue;
    const double size = std::isnan(r.magnitude) ? -1.0 : FaultSize(r.kind, r.magnitude);
    const double signed_m = std::isnan(r.magnitude) ? 0.0 : r.magnitude;
    CampaignSensitivityPoint& p =
        by[{r.detector, r.threshold_scale, r.FaultClass(), size, signed_m}];
    p.detector = r.detector;
    p.threshold_scale = r.threshold_scale;
    p.fault_class = r.FaultClass();
    p.magnitude = r.magnitude;
    p.kind = r.kind;
    ++p.runs;
    if (r.detected) {
      ++p.detected;
      p.detection_delays_s.push_back(r.detection_delay_s);
    }
    if (r.outcome == CampaignOutcome::kCorrect) {
      ++p.correct;
      p.isolation_delays_s.push_back(r.isolation_delay_s);
    }
  }
  std::vector<CampaignSensitivityPoint> out;
  for (auto& [key, p] : by) out.push_back(std::move(p));
  return out;
}

double SmallestReliablyDetected(const std::vector<CampaignSensitivityPoint>& points,
                                const std::string& detector, double threshold_scale,
                                const std::string& fault_class, double rate) {
  // From the largest magnitude down, while every one so far is detected often enough.
  double smallest = std::numeric_limits<double>::quiet_NaN();
  for (auto it = points.rbegin(); it != points.rend(); ++it) {
    if (it->detector != detector || it->threshold_scale != threshold_scale ||
        it->fault_class != fault_class) {
      continue;
    }
    if (std::isnan(it->magnitude)) continue;
    if (it->detected_rate() < rate) break;
    smallest = it->size();
  }
  return smallest;
}

double CampaignRocPoint::false_alarms_per_hour() const {
  return fault_free_hours > 0 ? false_alarms / fault_free_hours
                              : std::numeric_limits<double>::quiet_NaN();
}

double CampaignRocPoint::missed_rate() const {
  return faulty_runs > 0 ? static_cast<double>(missed) / faulty_runs
                         : std::numeric_limits<double>::quiet_NaN();
}

std::vector<CampaignRocPoint> CampaignRoc(const std::vector<CampaignRow>& rows) {
  std::map<std::pair<std::string, double>, CampaignRocPoint> by;
  for (const CampaignRow& r : rows) {
    CampaignRocPoint& p = by[{r.detector, r.threshold_scale}];
    p.detector = r.detector;
    p.threshold_scale = r.threshold_scale;
    // Every run's fault-free time counts (before a fault's onset too), as in SummarizeCampaign;
    // the system level's alarms only.
    p.false_alarms += r.system_false_alarms;
    p.fault_free_hours += r.fault_free_s / 3600.0;
    if (!r.faulty()) continue;
    ++p.faulty_runs;
    if (r.system_detected) {
      p.detection_delays_s.push_back(r.system_detection_delay_s);
    } else {
      ++p.missed;
    }
  }
  std::vector<CampaignRocPoint> out;
  for (auto& [key, p] : by) out.push_back(std::move(p));
  return out;
}

}  // namespace fdi::cli
