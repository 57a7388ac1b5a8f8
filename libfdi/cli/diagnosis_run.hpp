#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fdi/decision/fdi_event.hpp"
#include "fdi/pipeline/fdi_pipeline.hpp"
#include "fdi/scenario/scenario.hpp"

namespace fdi::cli {

/// Where the frames of a diagnosis run come from.
struct DiagnosisSource {
  std::optional<std::string> scenario;  ///< Simulate this scenario (or: its parameters for a log).
  std::optional<std::string> log;       ///< Replay this recorded CSV instead of simulating.
  std::optional<std::uint64_t> seed;
  decision::DetectorKind detector = decision::DetectorKind::kAdaptive;
  // Replacing the scenario's own (a campaign run, `fdi evaluate --campaign`):
  std::optional<int> vehicles;
  std::optional<double> duration_s;
  std::optional<std::vector<sim::FaultSpec>> faults;
  double threshold_scale = 1.0;  ///< PipelineOptions::threshold_scale.
  /// Unequal gains: the scenario's k_i spread by model::SpreadGains with the run's seed (0: as
  /// the scenario gives them). The FDI knows the gains it runs with, as the RSU would.
  double gain_spread = 0.0;
};

/// Called after every frame with the pipeline's state (for plots and progress).
using FrameObserver =
    std::function<void(const pipeline::MonitorFrame&, const pipeline::FdiPipeline&)>;

struct DiagnosisResult {
  std::string name;  ///< Scenario name or log path.
  double duration_s = 0.0;
  int vehicles = 0;
  std::vector<decision::FdiEvent> events;
  std::vector<sim::FaultSpec> faults;  ///< Ground truth, when simulating a scenario.
};

/// Runs the FDI pipeline over a simulated scenario or a replayed log.
/// @throws fdi::InvalidArgument for bad input: scenario::ScenarioError, fdi::InputError for an
///         unreadable or malformed log.
DiagnosisResult RunDiagnosis(const DiagnosisSource& source, const FrameObserver& observer = {});

}  // namespace fdi::cli
