#pragma once

#include <string>
#include <vector>

#include "fdi/pipeline/fdi_pipeline.hpp"

namespace fdi::cli {

/// Collects the pipeline's state (decimated to 10 Hz) and draws the paper's figures 6–13 with
/// gnuplot: spacings with their desired band, each r_j with ±TA_j, and each vehicle's
/// component residual ratios |R̄|/threshold.
class PlotWriter {
 public:
  /// @throws std::runtime_error if the folder cannot be created.
  explicit PlotWriter(std::string dir, double sample_period_s = 0.1);

  void Record(const pipeline::MonitorFrame& frame, const pipeline::FdiPipeline& fdi);
  /// Writes the data and the PNGs; returns the PNG paths.
  /// @throws std::runtime_error if gnuplot is missing or fails.
  std::vector<std::string> Write() const;

 private:
  std::string dir_;
  double sample_period_s_;
  double next_t_ = 0.0;
  int vehicles_ = 0, channels_ = 0;
  std::vector<std::string> channel_names_;
  std::vector<std::vector<double>> rows_;  // t, d*, spacings…, r̄…, TA…, ratios…
};

}  // namespace fdi::cli
