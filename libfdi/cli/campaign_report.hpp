#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "campaign_analysis.hpp"

namespace fdi::cli {

/// A campaign's figures as `fdi evaluate --campaign` prints them: JSON entries, and tables.
nlohmann::ordered_json SummaryJson(const CampaignClassSummary& c);
nlohmann::ordered_json SensitivityJson(const CampaignSensitivityPoint& p);
nlohmann::ordered_json RocJson(const CampaignRocPoint& p);

/// Per detector and fault class: runs, missed, false alarms, delays, the diagnoses, and the
/// confusion of each.
void PrintCampaignTable(const std::vector<CampaignClassSummary>& all);
/// Per detector and fault class: each magnitude's detected and correctly isolated share and
/// detection delay, and the smallest size detected in >= 95 % of the runs.
void PrintSensitivity(const std::vector<CampaignClassSummary>& classes,
                      const std::vector<CampaignSensitivityPoint>& points);
/// One line per detector and threshold scale: false alarms per hour against missed
/// detections and detection delay (the detectors compared at equal false-alarm rates).
void PrintRoc(const std::vector<CampaignRocPoint>& roc);

}  // namespace fdi::cli
