#include "fdi/pipeline/fdi_pipeline.hpp"

#include <cmath>
#include <string>

#include "fdi/common/error.hpp"
#include "fdi/geometric/monitor_bank.hpp"

namespace fdi::pipeline {
namespace {

using decision::FdiEvent;
using Transition = decision::PersistenceCheck::Transition;

// Physical ranges of the monitor's own inputs: a reading outside is refused.
constexpr double kMaxSpacing_m = 50.0;
constexpr double kMaxSpeed_m_s = 100.0;

geometric::ResidualBankDesign DesignBank(const model::MonitorModel& m, const PipelineOptions& o) {
  geometric::ResidualDesignOptions d;
  d.period_s = o.period_s;
  d.poles = {o.fdi.pole_s};
  return geometric::DesignMonitorBank(m, geometric::ChannelSet::kFollowers, d);
}

residual::ComponentResidualOptions ComponentOptions(const PipelineOptions& o) {
  residual::ComponentResidualOptions c;
  c.period_s = o.period_s;
  c.wheel_radius_m = o.platoon.wheel_radius_m;
  c.wheelbase_m = o.platoon.wheelbase_m;
  c.origin_lat_deg = o.platoon.origin.lat_deg;
  c.origin_lon_deg = o.platoon.origin.lon_deg;
  c.filter_s = o.fdi.component_filter_s;
  c.gps_filter_s = o.fdi.gps_filter_s;
  c.increment_window_s = o.fdi.increment_window_s;
  return c;
}

decision::DetectorOptions DetectorFrom(const PipelineOptions& o) {
  decision::DetectorOptions d;
  d.kind = o.detector;
  d.period_s = o.period_s;
  d.filter_s = o.fdi.residual_filter_s;
  d.theta = o.fdi.theta_m_s;
  d.epsilon = o.fdi.epsilon;
  d.window_s = o.fdi.window_s;
  d.confirm_samples = o.fdi.confirm_samples;
  d.engine_tau_s = o.platoon.engine_tau_s;
  // An ROC's operating point (PipelineOptions::threshold_scale).
  d.theta *= o.threshold_scale;
  d.epsilon *= o.threshold_scale;
  d.cusum_threshold *= o.threshold_scale;
  d.glr_threshold *= o.threshold_scale;
  d.lag_uncertainty *= o.threshold_scale;
  return d;
}

decision::IsolatorOptions IsolatorFrom(const PipelineOptions& o) {
  decision::IsolatorOptions i;
  i.window_s = o.fdi.isolation_window_s;
  i.decision_wait_s = ComponentResponseBound(o);
  i.component_settle_s = o.component_settle_s;
  return i;
}

/// The threshold of each component residual (DESIGN §7), indexed like ComponentResidual.
std::array<double, residual::kComponentResidualCount> ComponentThresholds(
    const scenario::FdiParams& p) {
  std::array<double, residual::kComponentResidualCount> t{};
  t[residual::kR1IrFront] = p.ir_threshold_m;
  t[residual::kR2WheelGyro] = p.wheel_gyro_threshold_rad_s;
  t[residual::kR3RightIncrement] = p.increment_threshold_m_s;
  t[residual::kR4LeftIncrement] = p.increment_threshold_m_s;
  t[residual::kR5Gps] = p.gps_threshold_m_s;
  t[residual::kR6IrRear] = p.ir_threshold_m;
  return t;
}

/// What the isolator's sensor exclusion knows of each vehicle's loop (DESIGN §3.1).
std::vector<decision::VehicleLoop> VehicleLoops(const model::PlatoonParams& p) {
  std::vector<decision::VehicleLoop> loops(p.vehicles());
  for (int i = 0; i < p.vehicles(); ++i) {
    decision::VehicleLoop& l = loops[i];
    l.gain = p.gains[i];
    l.front_gain_ratio = i > 0 ? p.gains[i - 1] / p.gains[i] : 1.0;
    l.wheel_radius_m = p.wheel_radius_m;
    l.has_front = i > 0;
    l.has_rear = i < p.vehicles() - 1;
  }
  return loops;
}

std::string_view ReasonOf(residual::DataStatus s) {
  return s == residual::DataStatus::kValid ? std::string_view() : residual::ToString(s);
}

}  // namespace

FdiPipeline::FdiPipeline(const PipelineOptions& options)
    : o_(options),
      n_(options.platoon.vehicles()),
      model_(model::BuildMonitorModel(options.platoon)),
      design_(std::make_shared<const geometric::ResidualBankDesign>(DesignBank(model_, options))),
      bank_(*design_),
      isolator_(n_, {}, {}, {}) {
  if (!(o_.period_s > 0.0)) throw InvalidArgument("period_s must be positive");
  const int channels = static_cast<int>(design_->channels.size());
  for (int j = 0; j < channels; ++j) {
    const bool feasible = design_->channels[j].feasible();
    channel_vehicle_.push_back(
        feasible ? geometric::ChannelVehicle(geometric::ChannelSet::kFollowers, j) : -1);
    channel_name_.push_back(feasible ? design_->channels[j].name : std::string());
  }
  if (design_->feasible_channels() == 0) {
    throw InvalidArgument("the residual bank has no feasible channel: " +
                          design_->channels[0].reason);
  }
  const decision::DetectorOptions detector = DetectorFrom(o_);
  evaluators_.resize(channels);
  for (int j = 0; j < channels; ++j) {
    if (channel_vehicle_[j] >= 0) evaluators_[j].emplace(design_->channels[j], detector);
  }
  const residual::ComponentResidualOptions component = ComponentOptions(o_);
  const int confirm =
      std::max(1, static_cast<int>(std::lround(o_.component_confirm_s / o_.period_s)));
  const int confirm_fixes =
      std::max(1, static_cast<int>(std::lround(o_.component_confirm_s * o_.gps_rate_hz)));
  for (int i = 0; i < n_; ++i) {
    components_.emplace_back(component, i > 0, i < n_ - 1);
    flaggers_.emplace_back();
    for (int r = 0; r < residual::kComponentResidualCount; ++r) {
      const int samples = r == residual::kR5Gps ? confirm_fixes : confirm;
      flaggers_.back()[r] = decision::PersistenceCheck(samples, samples);
    }
  }
  component_thresholds_ = ComponentThresholds(o_.fdi);
  isolator_ = decision::TwoLevelIsolator(n_, channel_vehicle_, channel_name_, IsolatorFrom(o_));
  sequential_.resize(n_);
  for (auto& tests : sequential_) {
    for (int r = 0; r < residual::kComponentResidualCount; ++r) {
      tests[r] = decision::BlockCusum(o_.sequential_sigma[r], o_.sequential[r]);
    }
  }
  isolator_.SetExclusion(decision::SensorExclusion(VehicleLoops(o_.platoon), o_.sequential_sigma,
                                                   o_.sequential, o_.fdi.increment_window_s,
                                                   o_.exclusion_margin));
  isolator_.SetLikelihood(
      decision::CandidateLikelihood(n_, o_.platoon.wheel_radius_m, o_.evidence_noise));
  system_level_.assign(channels, NAN);
  data_faults_ = decision::DataFaultDiagnoser(n_, o_.data_fault_s);
  roadside_validators_.assign(
      n_ - 1, residual::SensorValidator(0.0, kMaxSpacing_m,
                                        residual::ComponentResidualOptions{}.stuck_samples));
  reported_status_.assign(n_, {});
  for (auto& a : reported_status_) a.fill(residual::DataStatus::kValid);
  reported_roadside_.assign(n_ - 1, residual::DataStatus::kValid);
  const double d_star = o_.platoon.DesiredGap(o_.platoon.cruise_speed_m_s);
  z_ = Eigen::VectorXd::Constant(n_ - 1, d_star);
  O_ = Eigen::VectorXd::Zero(n_);
  e_ = Eigen::VectorXd::Zero(n_);
  r_ = Eigen::VectorXd::Zero(channels);
  v_ref_ = o_.platoon.cruise_speed_m_s;
  z_refused_.assign(n_ - 1, {});
  withheld_.assign(channels, {});
  o_refused_.assign(n_, {});
  snapshot_.spacing_m.resize(n_ - 1);
  snapshot_.residual = Eigen::VectorXd::Constant(channels, NAN);
  snapshot_.statistic = snapshot_.residual;
  snapshot_.threshold = snapshot_.residual;
  snapshot_.system_alarm.assign(channels, false);
  snapshot_.component_ratio.resize(n_);
  snapshot_.component_flags.assign(n_, 0);
}

void FdiPipeline::EmitDataEvents(int vehicle, double t_s, bool arrived,
                                 std::vector<FdiEvent>* events) {
  decision::SensorStatuses status;
  for (int k = 0; k < residual::kMonitoredSensorCount; ++k) {
    const sim::Component c = residual::kMonitoredSensorTable[k].component;
    const residual::DataStatus now = components_[vehicle].data_status(c);
    status[k] = now;
    residual::DataStatus& before = reported_status_[vehicle][k];
    if (now == before) continue;
    events->push_back(
        decision::SensorDataChange(t_s, vehicle, sim::ComponentName(c), ReasonOf(now)));
    before = now;
  }
  data_faults_.Step(vehicle, t_s, arrived, status, events);
}

void FdiPipeline::CheckFrame(const MonitorFrame& frame) const {
  if (static_cast<int>(frame.samples.size()) != n_ ||
      static_cast<int>(frame.roadside_gap_m.size()) != n_ - 1) {
    throw InvalidArgument("frame at t = " + std::to_string(frame.t_s) + " s has " +
                          std::to_string(frame.samples.size()) + " samples and " +
                          std::to_string(frame.roadside_gap_m.size()) +
                          " spacings; the platoon has " + std::to_string(n_) + " vehicles");
  }
}

void FdiPipeline::StepRoadside(const MonitorFrame& frame, std::vector<FdiEvent>* events) {
  for (int j = 0; j < n_ - 1; ++j) {
    const residual::DataStatus s = roadside_validators_[j].Check(frame.roadside_gap_m[j]);
    if (s == residual::DataStatus::kValid) {
      z_(j) = frame.roadside_gap_m[j];
    } else {
      z_refused_[j].Refuse(frame.t_s, o_.period_s);
    }
    if (s != reported_roadside_[j]) {
      events->push_back(decision::RoadsideDataChange(frame.t_s, j, ReasonOf(s)));
      reported_roadside_[j] = s;
    }
  }
}

void FdiPipeline::StepComponentResiduals(const MonitorFrame& frame, std::vector<FdiEvent>* events) {
  for (int i = 0; i < n_; ++i) {
    // R1/R6 compare with the roadside spacing only while it is valid (DESIGN §5).
    const bool front_ok = i > 0 && reported_roadside_[i - 1] == residual::DataStatus::kValid;
    const bool rear_ok = i < n_ - 1 && reported_roadside_[i] == residual::DataStatus::kValid;
    components_[i].Step(frame.samples[i], front_ok ? z_(i - 1) : NAN, rear_ok ? z_(i) : NAN);
    EmitDataEvents(i, frame.t_s, HasReading(frame.samples[i]), events);
    if (components_[i].data_status(sim::Component::kAccelerometer) ==
        residual::DataStatus::kValid) {
      O_(i) = frame.samples[i].accel_m_s2;
    } else {
      o_refused_[i].Refuse(frame.t_s, o_.period_s);
    }
  }
}

double FdiPipeline::StepBank(const MonitorFrame& frame) {
  // The broadcast reference speed: the leader's, else any vehicle's, else the last one.
  for (const sim::SensorSample& s : frame.samples) {
    if (std::isfinite(s.v_ref_m_s) && s.v_ref_m_s >= 0.0 && s.v_ref_m_s <= kMaxSpeed_m_s) {
      v_ref_ = s.v_ref_m_s;
      break;
    }
  }
  const double d_star = o_.platoon.DesiredGap(v_ref_);  // eq. 13
  model_.Exogenous(v_ref_, d_star, e_);
  bank_.Step(z_, O_, e_, r_);
  return d_star;
}

void FdiPipeline::StepSystemLevel(double t_s, bool warm, std::vector<FdiEvent>* events) {
  double last_z_refusal = -1e300;  // the latest HeldUntil of the spacings
  for (const InputRefusals& z : z_refused_) {
    last_z_refusal = std::max(last_z_refusal, z.HeldUntil(o_.input_hold_s));
  }
  const bool estimate = t_s - first_t_s_ >= o_.noise_estimation_start_s && !warm;
  for (size_t j = 0; j < evaluators_.size(); ++j) {
    if (!evaluators_[j]) continue;
    decision::SystemResidualEvaluator& ev = *evaluators_[j];
    // No decision while an input of this residual was refused recently.
    bool inputs_ok = t_s > last_z_refusal;
    for (int i : ev.inputs())
      inputs_ok = inputs_ok && t_s > o_refused_[i].HeldUntil(o_.input_hold_s);
    WithheldDecisions& held = withheld_[j];
    if (warm && !inputs_ok) {
      if (held.at_s < t_s - 1.5 * o_.period_s) held.from_evidence = isolator_.evidence_clock();
      held.at_s = t_s;
      isolator_.OnSystemWithheld(static_cast<int>(j), t_s);
    }
    const auto& out = ev.Step(r_(j), O_, warm && inputs_ok, estimate);
    snapshot_.residual(j) = out.filtered;
    snapshot_.statistic(j) = out.statistic;
    snapshot_.threshold(j) = out.threshold;
    snapshot_.system_alarm[j] = out.alarm;
    system_level_[j] = out.filtered;
    if (out.transition == Transition::kNone) continue;
    const bool raised = out.transition == Transition::kRaised;
    // r_j, the residual of follower j, watches spacing d_{j−1}.
    events->push_back(decision::SystemAlarmChange(
        t_s, raised, channel_name_[j], channel_vehicle_[j] - 1, out.statistic, out.threshold));
    // Raised at its first decisions after they were withheld: it may have crossed at any time
    // of the hold.
    const bool after_hold = t_s - held.at_s <= o_.input_hold_s;
    if (raised)
      isolator_.OnSystemRaised(static_cast<int>(j), t_s, after_hold ? held.from_evidence : NAN);
  }
}

void FdiPipeline::StepComponentFlags(double t_s, bool warm, std::vector<FdiEvent>* events) {
  for (int i = 0; i < n_; ++i) {
    const auto& residuals = components_[i].residuals();
    decision::ResidualMask mask = 0;
    for (int r = 0; r < residual::kComponentResidualCount; ++r) {
      const auto& res = residuals[r];
      double& ratio = snapshot_.component_ratio[i][r];
      decision::PersistenceCheck& flag = flaggers_[i][r];
      ratio = res.present ? std::abs(res.value) / component_thresholds_[r] : NAN;
      if (res.present && res.updated && !warm) flag.Hold();
      // Not updated: it could not respond now (R5 between fixes, R3/R4 for W after a gap).
      if (res.present && !res.updated && warm) isolator_.OnComponentBlind(i, r, t_s);
      if (res.present && res.updated && warm) {
        const Transition tr = flag.Update(ratio > 1.0, ratio < o_.component_clear_fraction);
        if (tr != Transition::kNone) {
          const bool raised = tr == Transition::kRaised;
          isolator_.OnComponentFlag(i, r, raised, t_s, res.value);
          events->push_back(decision::ComponentAlarmChange(t_s, raised, i,
                                                           residual::ComponentResidualName(r),
                                                           res.value, component_thresholds_[r]));
        }
      }
      if (flag.active()) mask |= decision::Bit(r);
      if (res.present) StepSequential(i, r, t_s, warm);
    }
    snapshot_.component_flags[i] = mask;
  }
}

void FdiPipeline::StepSequential(int i, int r, double t_s, bool warm) {
  const auto& res = components_[i].residuals()[r];
  decision::BlockCusum& test = sequential_[i][r];
  const auto out = test.Update(t_s, warm && res.updated, res.raw);
  if (warm && res.updated) isolator_.OnResidualSample(i, r, t_s, res.raw);
  if (!warm || !out.block_ended) return;
  if (out.block_empty) isolator_.OnSequentialGap(i, r, t_s);
  if (out.change != decision::BlockCusum::Change::kNone) {
    isolator_.OnSequentialFlag(i, r, out.change == decision::BlockCusum::Change::kRaised, t_s,
                               test.sign());
  }
}

void FdiPipeline::Step(const MonitorFrame& frame, std::vector<FdiEvent>* events) {
  CheckFrame(frame);
  const double t = frame.t_s;
  if (std::isnan(first_t_s_) && HasSampleData(frame)) first_t_s_ = t;
  // No decision before warmup_s of frames with data: the bank's and the filters' start
  // transients (before the first such frame first_t_s_ is NaN and nothing is warm).
  const bool warm = t - first_t_s_ >= o_.fdi.warmup_s;
  bool observed = true;
  for (const sim::SensorSample& s : frame.samples) observed = observed && HasReading(s);
  isolator_.Advance(t, observed);
  StepRoadside(frame, events);
  StepComponentResiduals(frame, events);
  const double d_star = StepBank(frame);
  StepSystemLevel(t, warm, events);
  StepComponentFlags(t, warm, events);
  isolator_.Step(t, snapshot_.system_alarm, system_level_, events);
  snapshot_.t_s = t;
  snapshot_.first_t_s = first_t_s_;
  snapshot_.warm = warm;
  snapshot_.desired_gap_m = d_star;
  snapshot_.spacing_m = z_;
}

}  // namespace fdi::pipeline
