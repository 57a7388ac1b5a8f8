#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fdi/sim/fault.hpp"

namespace fdi::cli {

/// One run of a fault campaign (`fdi evaluate --campaign`): a base scenario (its
/// platoon, gains, leader manoeuvres, noise and FDI parameters), a platoon size, a detector, at
/// most one fault (none: a fault-free run, for false alarms) and a noise seed.
struct CampaignRun {
  std::string scenario;       ///< The base scenario file.
  std::string scenario_name;  ///< Its file name without .yaml (rows and keys name it so).
  int vehicles = 0;
  std::string detector;          ///< A decision::DetectorNames() one.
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

}  // namespace fdi::cli
