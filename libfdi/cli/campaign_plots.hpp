#pragma once

#include <string>
#include <vector>

#include "campaign_analysis.hpp"

namespace fdi::cli {

/// Draws a campaign's figures with gnuplot into `dir` and returns the PNG paths:
/// - roc.png: per detector, its operating points (threshold scales) as detection delay p50 and
///   missed detections against false alarms per hour (log scale; 0 drawn at 0.1 /h), so that
///   the detectors can be compared at equal false-alarm rates;
/// - sensitivity_<component>_<kind>.png for each fault class with magnitudes: detection delay
///   p50 and the detected share against the fault size (FaultSize), a line per detector at
///   threshold scale 1.
/// The data go beside them (roc.dat, sensitivity_*.dat, campaign_plots.gp).
/// @throws std::runtime_error if the folder cannot be made or gnuplot fails.
std::vector<std::string> WriteCampaignPlots(const std::string& dir,
                                            const std::vector<CampaignRocPoint>& roc,
                                            const std::vector<CampaignSensitivityPoint>& points);

}  // namespace fdi::cli
