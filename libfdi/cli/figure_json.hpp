#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "evaluation.hpp"

namespace fdi::cli {

/// A figure of a JSON report, or null where it is NaN or infinite (an empty percentile).
inline nlohmann::json Figure(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

/// `name`_p50_s and `name`_p95_s of `delays` (nearest rank; null when empty).
inline void AddDelayPercentiles(nlohmann::ordered_json* j, const std::string& name,
                                const std::vector<double>& delays) {
  (*j)[name + "_p50_s"] = Figure(EvaluationMetrics::DelayPercentile(delays, 50));
  (*j)[name + "_p95_s"] = Figure(EvaluationMetrics::DelayPercentile(delays, 95));
}

}  // namespace fdi::cli
