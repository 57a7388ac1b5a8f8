#pragma once

#include <Eigen/Dense>
#include <array>
#include <vector>

#include "fdi/decision/fdi_event.hpp"
#include "fdi/decision/persistence_check.hpp"
#include "fdi/decision/residual_evaluator.hpp"
#include "fdi/decision/two_level_isolator.hpp"
#include "fdi/geometric/residual_generator.hpp"
#include "fdi/model/monitor_model.hpp"
#include "fdi/pipeline/monitor_frame.hpp"
#include "fdi/residual/sensor_validator.hpp"
#include "fdi/residual/vehicle_component_residuals.hpp"
#include "fdi/scenario/fdi_params.hpp"

namespace fdi::pipeline {

/// Everything the pipeline needs besides the frames.
struct PipelineOptions {
  model::PlatoonParams platoon;
  double period_s = 0.01;
  scenario::FdiParams fdi;
  decision::DetectorKind detector = decision::DetectorKind::kAdaptive;
  /// After a refused roadside spacing or accelerometer reading, the system residuals that use
  /// it make no decision for this long [s].
  double input_hold_s = 1.0;
  /// Raise a component flag after |R̄| stays above its threshold this long [s].
  double component_confirm_s = 0.2;
  double gps_rate_hz = 10.0;  ///< Fix rate: R5 counts its confirmation in fixes.
};

/// Half-width of the band drawn around the desired spacing d* in plots (Fig. 6–7) [m].
inline constexpr double kSpacingPlotBand_m = 0.05;

/// The monitor's state after the last frame, for status lines and plots.
struct PipelineSnapshot {
  double t_s = 0.0;
  double desired_gap_m = 0.0;
  Eigen::VectorXd spacing_m;  ///< n−1, the roadside spacings used.
  Eigen::VectorXd residual;   ///< Per channel, r̄_j (NaN for an infeasible channel).
  Eigen::VectorXd statistic;  ///< Per channel, what the detector compares.
  Eigen::VectorXd threshold;  ///< Per channel, TA_j (or θ, h).
  std::vector<bool> system_alarm;
  /// Per vehicle and component residual, |R̄| / threshold (NaN if absent or not yet valid).
  std::vector<std::array<double, residual::kComponentResidualCount>> component_ratio;
  std::vector<decision::ResidualMask> component_flags;
};

/// The whole two-level FDI of one platoon (DESIGN §4–§6), one frame per tick: the geometric
/// spacing bank with its residual evaluation, the component residuals of every vehicle, and
/// the two-level isolation. The same object runs offline (`fdi diagnose`) and in the RSU.
/// It never sees ground truth (MonitorFrame carries none).
class FdiPipeline {
 public:
  /// @throws fdi::InvalidArgument for bad options, or if the bank has no feasible channel.
  explicit FdiPipeline(const PipelineOptions& options);

  /// Consumes one frame; appends what happened to `events`. Apart from the events it emits,
  /// a step allocates nothing.
  /// @throws fdi::InvalidArgument if the frame's vehicle or spacing count is wrong.
  void Step(const MonitorFrame& frame, std::vector<decision::FdiEvent>* events);

  const PipelineSnapshot& snapshot() const { return snapshot_; }
  const geometric::ResidualBankDesign& design() const { return design_; }
  int vehicles() const { return n_; }
  /// The vehicle each channel isolates (r<vehicle>).
  const std::vector<int>& channel_vehicle() const { return channel_vehicle_; }

 private:
  void EmitDataEvents(int vehicle, double t_s, std::vector<decision::FdiEvent>* events);

  PipelineOptions o_;
  int n_;
  model::MonitorModel model_;
  geometric::ResidualBankDesign design_;
  geometric::ResidualBank bank_;
  std::vector<int> channel_vehicle_;
  std::vector<std::optional<decision::SystemResidualEvaluator>> evaluators_;
  std::vector<residual::VehicleComponentResiduals> components_;
  std::vector<std::array<decision::PersistenceCheck, residual::kComponentResidualCount>> flaggers_;
  std::array<double, residual::kComponentResidualCount> component_thresholds_;
  decision::TwoLevelIsolator isolator_;
  std::vector<residual::SensorValidator> roadside_validators_;
  std::vector<std::array<residual::DataStatus, 8>> reported_status_;  // per vehicle, sensor
  std::vector<residual::DataStatus> reported_roadside_;
  // Inputs of the bank, with the last valid value substituted for a refused one.
  Eigen::VectorXd z_, O_, e_, r_;
  double v_ref_ = 0.0;
  std::vector<double> z_refused_at_, o_refused_at_;
  PipelineSnapshot snapshot_;
};

}  // namespace fdi::pipeline
