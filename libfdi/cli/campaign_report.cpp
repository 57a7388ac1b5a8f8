// The printed and JSON forms of a campaign's figures (fdi evaluate --campaign).
#include "campaign_report.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "evaluation.hpp"
#include "figure_json.hpp"

namespace fdi::cli {

namespace {

// "adaptive", or "adaptive x2" for a threshold scale other than 1.
std::string DetectorLabel(const std::string& detector, double threshold_scale) {
  if (threshold_scale == 1.0) return detector;
  char buf[32];
  std::snprintf(buf, sizeof buf, " x%g", threshold_scale);
  return detector + buf;
}

}  // namespace

nlohmann::ordered_json SummaryJson(const CampaignClassSummary& c) {
  const auto number = Figure;
  nlohmann::ordered_json j;
  j["detector"] = c.detector;
  j["threshold_scale"] = c.threshold_scale;
  j["fault_class"] = c.fault_class;
  j["runs"] = c.runs;
  j["missed"] = c.missed;
  j["missed_rate"] = number(c.missed_rate());
  j["false_alarms"] = c.false_alarms;
  j["fault_free_hours"] = c.fault_free_hours;
  j["false_alarms_per_hour"] = number(c.false_alarms_per_hour());
  AddDelayPercentiles(&j, "detection_delay", c.detection_delays_s);
  AddDelayPercentiles(&j, "isolation_delay", c.isolation_delays_s);
  j["correct"] = c.correct;
  j["wrong_vehicle"] = c.wrong_vehicle;
  j["wrong_component"] = c.wrong_component;
  j["undiagnosed"] = c.undiagnosed;
  j["undetermined"] = c.undetermined;
  j["false_diagnoses"] = c.false_diagnoses;
  j["confusion"] = nlohmann::ordered_json::object();
  for (const auto& [row, cells] : c.confusion) j["confusion"][row] = cells;
  return j;
}

void PrintCampaignTable(const std::vector<CampaignClassSummary>& all) {
  auto seconds = [](double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, std::isfinite(s) ? "%.2fs" : "-", s);
    return std::string(buf);
  };
  std::printf("%-21s %-26s %5s %7s %8s %9s %9s %9s %9s %7s %7s %7s %6s %5s %8s\n", "detector",
              "fault class", "runs", "missed", "FA/hour", "det. p50", "det. p95", "isol. p50",
              "isol. p95", "correct", "wrong v", "wrong c", "undet.", "none", "false d.");
  for (const CampaignClassSummary& c : all) {
    char missed[16];
    std::snprintf(missed, sizeof missed, std::isfinite(c.missed_rate()) ? "%.0f%%" : "-",
                  100.0 * c.missed_rate());
    std::printf("%-21s %-26s %5d %7s %8.1f %9s %9s %9s %9s %7d %7d %7d %6d %5d %8d\n",
                DetectorLabel(c.detector, c.threshold_scale).c_str(), c.fault_class.c_str(), c.runs,
                missed, c.false_alarms_per_hour(),
                seconds(EvaluationMetrics::DelayPercentile(c.detection_delays_s, 50)).c_str(),
                seconds(EvaluationMetrics::DelayPercentile(c.detection_delays_s, 95)).c_str(),
                seconds(EvaluationMetrics::DelayPercentile(c.isolation_delays_s, 50)).c_str(),
                seconds(EvaluationMetrics::DelayPercentile(c.isolation_delays_s, 95)).c_str(),
                c.correct, c.wrong_vehicle, c.wrong_component, c.undetermined, c.undiagnosed,
                c.false_diagnoses);
  }
  for (const CampaignClassSummary& c : all) {
    if (c.confusion.empty()) continue;
    std::printf("\nconfusion (%s, %s): true → diagnosed [count]\n",
                DetectorLabel(c.detector, c.threshold_scale).c_str(), c.fault_class.c_str());
    for (const auto& [row, cells] : c.confusion) {
      for (const auto& [col, count] : cells) {
        std::printf("  %-26s → %-26s %d\n", row.c_str(), col.c_str(), count);
      }
    }
  }
}

nlohmann::ordered_json SensitivityJson(const CampaignSensitivityPoint& p) {
  const auto number = Figure;
  nlohmann::ordered_json j;
  j["detector"] = p.detector;
  j["threshold_scale"] = p.threshold_scale;
  j["fault_class"] = p.fault_class;
  j["magnitude"] = number(p.magnitude);
  j["size"] = number(p.size());
  j["runs"] = p.runs;
  j["detected"] = p.detected;
  j["correct"] = p.correct;
  AddDelayPercentiles(&j, "detection_delay", p.detection_delays_s);
  AddDelayPercentiles(&j, "isolation_delay", p.isolation_delays_s);
  return j;
}

void PrintSensitivity(const std::vector<CampaignClassSummary>& classes,
                      const std::vector<CampaignSensitivityPoint>& points) {
  std::printf(
      "\nsensitivity: magnitude: detected %% / correctly isolated %% / detection delay p50\n");
  for (const CampaignClassSummary& c : classes) {
    if (c.fault_class == "none") continue;
    const double smallest =
        SmallestReliablyDetected(points, c.detector, c.threshold_scale, c.fault_class);
    // A stuck reading or a dropout has no size: "none" would read as "never detected".
    bool sized = false;
    for (const CampaignSensitivityPoint& p : points) {
      sized = sized || (p.detector == c.detector && p.threshold_scale == c.threshold_scale &&
                        p.fault_class == c.fault_class && !std::isnan(p.magnitude));
    }
    char head[160];
    std::snprintf(head, sizeof head,
                  !sized                    ? "- (a fault without a size)"
                  : std::isfinite(smallest) ? "%.4g"
                                            : "none",
                  smallest);
    std::printf("%-21s %-26s smallest size detected in >= 95 %% of runs: %s\n",
                DetectorLabel(c.detector, c.threshold_scale).c_str(), c.fault_class.c_str(), head);
    for (const CampaignSensitivityPoint& p : points) {
      if (p.detector != c.detector || p.threshold_scale != c.threshold_scale ||
          p.fault_class != c.fault_class) {
        continue;
      }
      const double d = EvaluationMetrics::DelayPercentile(p.detection_delays_s, 50);
      char m[32], delay[32];
      std::snprintf(m, sizeof m, std::isnan(p.magnitude) ? "-" : "%.4g", p.magnitude);
      std::snprintf(delay, sizeof delay, std::isfinite(d) ? "%.2fs" : "-", d);
      std::printf("    %8s: %3.0f%% / %3.0f%% / %s (%d runs)\n", m, 100 * p.detected_rate(),
                  100 * p.correct_rate(), delay, p.runs);
    }
  }
}

nlohmann::ordered_json RocJson(const CampaignRocPoint& p) {
  const auto number = Figure;
  nlohmann::ordered_json j;
  j["detector"] = p.detector;
  j["threshold_scale"] = p.threshold_scale;
  j["false_alarms"] = p.false_alarms;
  j["fault_free_hours"] = p.fault_free_hours;
  j["false_alarms_per_hour"] = number(p.false_alarms_per_hour());
  j["faulty_runs"] = p.faulty_runs;
  j["missed"] = p.missed;
  j["missed_rate"] = number(p.missed_rate());
  AddDelayPercentiles(&j, "detection_delay", p.detection_delays_s);
  return j;
}

void PrintRoc(const std::vector<CampaignRocPoint>& roc) {
  std::printf("\nROC: operating points (threshold scale) over every run\n");
  std::printf("%-15s %6s %9s %7s %9s %9s %6s\n", "detector", "scale", "FA/hour", "missed",
              "det. p50", "det. p95", "runs");
  for (const CampaignRocPoint& p : roc) {
    char missed[16], d50[16], d95[16];
    std::snprintf(missed, sizeof missed, std::isfinite(p.missed_rate()) ? "%.1f%%" : "-",
                  100.0 * p.missed_rate());
    const double a = EvaluationMetrics::DelayPercentile(p.detection_delays_s, 50);
    const double b = EvaluationMetrics::DelayPercentile(p.detection_delays_s, 95);
    std::snprintf(d50, sizeof d50, std::isfinite(a) ? "%.2fs" : "-", a);
    std::snprintf(d95, sizeof d95, std::isfinite(b) ? "%.2fs" : "-", b);
    std::printf("%-15s %6g %9.1f %7s %9s %9s %6d\n", p.detector.c_str(), p.threshold_scale,
                p.false_alarms_per_hour(), missed, d50, d95, p.faulty_runs);
  }
}

}  // namespace fdi::cli
