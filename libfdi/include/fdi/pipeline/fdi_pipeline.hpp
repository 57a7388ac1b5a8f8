#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "fdi/decision/data_fault_diagnoser.hpp"
#include "fdi/decision/fdi_event.hpp"
#include "fdi/decision/persistence_check.hpp"
#include "fdi/decision/residual_evaluator.hpp"
#include "fdi/decision/two_level_isolator.hpp"
#include "fdi/geometric/residual_generator.hpp"
#include "fdi/model/monitor_model.hpp"
#include "fdi/pipeline/monitor_frame.hpp"
#include "fdi/pipeline/pipeline_options.hpp"
#include "fdi/residual/sensor_validator.hpp"
#include "fdi/residual/vehicle_component_residuals.hpp"

namespace fdi::pipeline {

/// Half-width of the band drawn around the desired spacing d* in plots (Fig. 6–7) [m].
inline constexpr double kSpacingPlotBand_m = 0.05;

/// The monitor's state after the last frame, for status lines and plots.
struct PipelineSnapshot {
  double t_s = 0.0;
  double first_t_s = NAN;  ///< The first frame with sample data: the warm-up counts from it.
  bool warm = false;       ///< Past the warm-up: the pipeline decides.
  double desired_gap_m = 0.0;
  Eigen::VectorXd spacing_m;  ///< n−1, the roadside spacings used.
  Eigen::VectorXd residual;   ///< Per channel, r̄_j (NaN for an infeasible channel).
  Eigen::VectorXd statistic;  ///< Per channel, what the detector compares.
  Eigen::VectorXd threshold;  ///< Per channel, TA_j (or θ, h).
  std::vector<bool> system_alarm;
  /// Per vehicle and component residual, |R̄| / threshold (NaN if absent or not yet valid).
  std::vector<std::array<double, residual::kComponentResidualCount>> component_ratio;
  std::vector<decision::ResidualMask> component_flags;

  /// Every field (pipeline::SavePipelineState keeps the snapshot with the state).
  template <class Archive>
  void SerializeState(Archive& ar) {
    ar(t_s, first_t_s, warm, desired_gap_m, spacing_m, residual, statistic, threshold, system_alarm,
       component_ratio, component_flags);
  }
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
  const geometric::ResidualBankDesign& design() const { return *design_; }
  int vehicles() const { return n_; }
  /// The vehicle each channel isolates (−1: infeasible channel).
  const std::vector<int>& channel_vehicle() const { return channel_vehicle_; }
  /// The name of each channel's residual (r<vehicle>; "" for an infeasible channel).
  const std::vector<std::string>& channel_name() const { return channel_name_; }
  const decision::TwoLevelIsolator& isolator() const { return isolator_; }
  const PipelineOptions& options() const { return o_; }

  /// The whole mutable state after the last frame, every member a later Step reads, for
  /// SavePipelineState / RestorePipelineState (pipeline_state.hpp): the bank's filters, the
  /// evaluators, the component residuals, flags and sequential tests, the isolator, the data
  /// diagnoser, the validators, the bank's inputs, the refusals and withheld decisions, the
  /// first frame's time and the snapshot. The options and what the constructor derives from
  /// them (the model, the design, the channels, the thresholds) are not in it.
  template <class Archive>
  void SerializeState(Archive& ar) {
    ar(bank_, evaluators_, components_, flaggers_, sequential_, system_level_, isolator_,
       data_faults_, roadside_validators_, reported_status_, reported_roadside_, z_, O_, e_, r_,
       v_ref_, z_refused_, o_refused_, withheld_, first_t_s_, snapshot_);
  }

 private:
  // The sub-steps of Step(), in their order.
  void CheckFrame(const MonitorFrame& frame) const;
  /// The roadside spacings z: a refused reading is replaced by the last valid one.
  void StepRoadside(const MonitorFrame& frame, std::vector<decision::FdiEvent>* events);
  /// Every vehicle's component residuals and the accelerations O of the bank.
  void StepComponentResiduals(const MonitorFrame& frame, std::vector<decision::FdiEvent>* events);
  /// The spacing bank with the broadcast reference speed; returns d*.
  double StepBank(const MonitorFrame& frame);
  /// The residual evaluation of every channel (system-level alarms).
  void StepSystemLevel(double t_s, bool warm, std::vector<decision::FdiEvent>* events);
  /// The component flags of every vehicle (component-level alarms) and their sequential tests.
  void StepComponentFlags(double t_s, bool warm, std::vector<decision::FdiEvent>* events);
  /// The sequential test of residual r of vehicle i on this frame.
  void StepSequential(int i, int r, double t_s, bool warm);
  /// The data events of a vehicle's sensors and their diagnosis (`arrived`: its sample carries
  /// a reading).
  void EmitDataEvents(int vehicle, double t_s, bool arrived,
                      std::vector<decision::FdiEvent>* events);

  PipelineOptions o_;
  int n_;
  model::MonitorModel model_;
  // Immutable once designed: copies of the pipeline share it (a restore works on a copy).
  std::shared_ptr<const geometric::ResidualBankDesign> design_;
  geometric::ResidualBank bank_;
  std::vector<int> channel_vehicle_;
  std::vector<std::string> channel_name_;
  std::vector<std::optional<decision::SystemResidualEvaluator>> evaluators_;
  std::vector<residual::VehicleComponentResiduals> components_;
  std::vector<std::array<decision::PersistenceCheck, residual::kComponentResidualCount>> flaggers_;
  std::array<double, residual::kComponentResidualCount> component_thresholds_;
  /// The sequential test of every residual of every vehicle (DESIGN §6, "Sequential component
  /// evidence"); a residual a vehicle does not have is never fed.
  std::vector<std::array<decision::BlockCusum, residual::kComponentResidualCount>> sequential_;
  std::vector<double> system_level_;  ///< r̄_j of each channel this frame (NaN: no decision).
  decision::TwoLevelIsolator isolator_;
  decision::DataFaultDiagnoser data_faults_;  ///< Sensors that give no valid reading.
  std::vector<residual::SensorValidator> roadside_validators_;
  // Per vehicle and monitored sensor (kMonitoredSensorTable), the status last reported.
  std::vector<std::array<residual::DataStatus, residual::kMonitoredSensorCount>> reported_status_;
  std::vector<residual::DataStatus> reported_roadside_;
  // Inputs of the bank, with the last valid value substituted for a refused one.
  Eigen::VectorXd z_, O_, e_, r_;
  double v_ref_ = 0.0;
  /// The refusals of one input of the bank: its last run of refused (or missing) readings.
  /// The bank ran on the last valid value through the run, so its residual carries an error
  /// that grows with the run's length: no decision on it until input_hold_s plus that length
  /// after the run's end (an outage of g seconds holds the decisions g + input_hold_s).
  struct InputRefusals {
    double from_s = -1e300, at_s = -1e300;
    void Refuse(double t_s, double period_s) {
      if (t_s - at_s > 1.5 * period_s) from_s = t_s;
      at_s = t_s;
    }
    double HeldUntil(double hold_s) const { return at_s + hold_s + (at_s - from_s); }
    template <class Archive>
    void SerializeState(Archive& ar) {
      ar(from_s, at_s);
    }
  };
  std::vector<InputRefusals> z_refused_, o_refused_;
  /// Per channel, its last run of withheld decisions: the evidence clock when it began
  /// (TwoLevelIsolator::OnSystemRaised's withheld_from) and the frame time it last held.
  struct WithheldDecisions {
    double from_evidence = NAN, at_s = -1e300;
    template <class Archive>
    void SerializeState(Archive& ar) {
      ar(from_evidence, at_s);
    }
  };
  std::vector<WithheldDecisions> withheld_;
  /// The time of the first frame with sample data (HasSampleData) [s]: the warm-up and the
  /// noise estimation count from it, so a pipeline started mid-run (a restarted monitor, a log
  /// cut anywhere) warms up as at t = 0, and frames of missing samples before (a restarted
  /// monitor that hears the truth first) do not shorten it. NaN before.
  double first_t_s_ = NAN;
  PipelineSnapshot snapshot_;
};

}  // namespace fdi::pipeline
