#include "fdi/pipeline/fdi_pipeline.hpp"

#include <cmath>
#include <string>

#include "fdi/common/error.hpp"
#include "fdi/geometric/monitor_bank.hpp"

namespace fdi::pipeline {
namespace {

using decision::EventLevel;
using decision::EventType;
using decision::FdiEvent;
using Transition = decision::PersistenceCheck::Transition;

constexpr double kMaxSpacing_m = 50.0;
constexpr double kMaxSpeed_m_s = 100.0;
constexpr double kNoiseEstimationStart_s = 2.5;  // the bank's start transient is < 1 % by then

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
  return d;
}

int SensorSlot(sim::Component c) {
  for (size_t i = 0; i < residual::kMonitoredSensors.size(); ++i) {
    if (residual::kMonitoredSensors[i] == c) return static_cast<int>(i);
  }
  return 7;
}

}  // namespace

FdiPipeline::FdiPipeline(const PipelineOptions& options)
    : o_(options),
      n_(options.platoon.vehicles()),
      model_(model::BuildMonitorModel(options.platoon)),
      design_(DesignBank(model_, options)),
      bank_(design_),
      isolator_(n_, {}, {}) {
  if (!(o_.period_s > 0.0)) throw InvalidArgument("period_s must be positive");
  const int channels = static_cast<int>(design_.channels.size());
  for (int j = 0; j < channels; ++j) {
    const bool feasible = design_.channels[j].feasible();
    channel_vehicle_.push_back(
        feasible ? geometric::ChannelVehicle(geometric::ChannelSet::kFollowers, j) : -1);
  }
  if (design_.feasible_channels() == 0) {
    throw InvalidArgument("the residual bank has no feasible channel: " +
                          design_.channels[0].reason);
  }
  const decision::DetectorOptions detector = DetectorFrom(o_);
  evaluators_.resize(channels);
  for (int j = 0; j < channels; ++j) {
    if (channel_vehicle_[j] >= 0) evaluators_[j].emplace(design_.channels[j], detector);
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
  component_thresholds_ = {o_.fdi.ir_threshold_m,          o_.fdi.wheel_gyro_threshold_rad_s,
                           o_.fdi.increment_threshold_m_s, o_.fdi.increment_threshold_m_s,
                           o_.fdi.gps_threshold_m_s,       o_.fdi.ir_threshold_m};
  isolator_ = decision::TwoLevelIsolator(n_, channel_vehicle_,
                                         {o_.fdi.isolation_window_s, /*component_settle_s=*/1.0});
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
  z_refused_at_.assign(n_ - 1, -1e300);
  o_refused_at_.assign(n_, -1e300);
  snapshot_.spacing_m.resize(n_ - 1);
  snapshot_.residual = Eigen::VectorXd::Constant(channels, NAN);
  snapshot_.statistic = snapshot_.residual;
  snapshot_.threshold = snapshot_.residual;
  snapshot_.system_alarm.assign(channels, false);
  snapshot_.component_ratio.resize(n_);
  snapshot_.component_flags.assign(n_, 0);
}

void FdiPipeline::EmitDataEvents(int vehicle, double t_s, std::vector<FdiEvent>* events) {
  for (sim::Component c : residual::kMonitoredSensors) {
    const residual::DataStatus now = components_[vehicle].data_status(c);
    residual::DataStatus& before = reported_status_[vehicle][SensorSlot(c)];
    if (now == before) continue;
    FdiEvent e;
    e.t_s = t_s;
    e.level = EventLevel::kComponent;
    e.vehicle = vehicle;
    e.component = std::string(sim::ComponentName(c));
    if (now == residual::DataStatus::kValid) {
      e.type = EventType::kDataRestored;
      e.message =
          e.component + " of vehicle " + std::to_string(vehicle) + " gives valid readings again";
    } else {
      e.type = EventType::kInvalidData;
      e.reason = std::string(residual::ToString(now));
      e.message =
          e.component + " of vehicle " + std::to_string(vehicle) + " readings refused: " + e.reason;
    }
    before = now;
    events->push_back(std::move(e));
  }
}

void FdiPipeline::Step(const MonitorFrame& frame, std::vector<FdiEvent>* events) {
  if (static_cast<int>(frame.samples.size()) != n_ ||
      static_cast<int>(frame.roadside_gap_m.size()) != n_ - 1) {
    throw InvalidArgument("frame at t = " + std::to_string(frame.t_s) + " s has " +
                          std::to_string(frame.samples.size()) + " samples and " +
                          std::to_string(frame.roadside_gap_m.size()) +
                          " spacings; the platoon has " + std::to_string(n_) + " vehicles");
  }
  const double t = frame.t_s;
  const bool warm = t >= o_.fdi.warmup_s;

  // Roadside spacings: a refused reading is replaced by the last valid one.
  for (int j = 0; j < n_ - 1; ++j) {
    const residual::DataStatus s = roadside_validators_[j].Check(frame.roadside_gap_m[j]);
    if (s == residual::DataStatus::kValid) {
      z_(j) = frame.roadside_gap_m[j];
    } else {
      z_refused_at_[j] = t;
    }
    if (s != reported_roadside_[j]) {
      FdiEvent e;
      e.t_s = t;
      e.level = EventLevel::kSystem;
      e.spacing = j;
      e.component = "roadside";
      e.type =
          s == residual::DataStatus::kValid ? EventType::kDataRestored : EventType::kInvalidData;
      if (s != residual::DataStatus::kValid) e.reason = std::string(residual::ToString(s));
      e.message = "roadside spacing d" + std::to_string(j) +
                  (s == residual::DataStatus::kValid ? " valid again" : " refused: " + e.reason);
      events->push_back(std::move(e));
      reported_roadside_[j] = s;
    }
  }

  // Component residuals of every vehicle, and the accelerations O of the bank.
  for (int i = 0; i < n_; ++i) {
    const bool front_ok = i > 0 && reported_roadside_[i - 1] == residual::DataStatus::kValid;
    const bool rear_ok = i < n_ - 1 && reported_roadside_[i] == residual::DataStatus::kValid;
    components_[i].Step(frame.samples[i], front_ok ? z_(i - 1) : NAN, rear_ok ? z_(i) : NAN);
    EmitDataEvents(i, t, events);
    if (components_[i].data_status(sim::Component::kAccelerometer) ==
        residual::DataStatus::kValid) {
      O_(i) = frame.samples[i].accel_m_s2;
    } else {
      o_refused_at_[i] = t;
    }
  }
  // The broadcast reference speed: the leader's, else any vehicle's, else the last one.
  for (const sim::SensorSample& s : frame.samples) {
    if (std::isfinite(s.v_ref_m_s) && s.v_ref_m_s >= 0.0 && s.v_ref_m_s <= kMaxSpeed_m_s) {
      v_ref_ = s.v_ref_m_s;
      break;
    }
  }
  const double d_star = o_.platoon.DesiredGap(v_ref_);
  model_.Exogenous(v_ref_, d_star, e_);
  bank_.Step(z_, O_, e_, r_);

  // System level.
  double last_z_refusal = -1e300;
  for (double tz : z_refused_at_) last_z_refusal = std::max(last_z_refusal, tz);
  for (size_t j = 0; j < evaluators_.size(); ++j) {
    if (!evaluators_[j]) continue;
    decision::SystemResidualEvaluator& ev = *evaluators_[j];
    bool inputs_ok = t - last_z_refusal > o_.input_hold_s;
    for (int i : ev.inputs()) inputs_ok = inputs_ok && t - o_refused_at_[i] > o_.input_hold_s;
    const bool estimate = t >= kNoiseEstimationStart_s && !warm;
    const auto& out = ev.Step(r_(j), O_, warm && inputs_ok, estimate);
    snapshot_.residual(j) = out.filtered;
    snapshot_.statistic(j) = out.statistic;
    snapshot_.threshold(j) = out.threshold;
    snapshot_.system_alarm[j] = out.alarm;
    if (out.transition == Transition::kNone) continue;
    const int vehicle = channel_vehicle_[j];
    FdiEvent e;
    e.t_s = t;
    e.level = EventLevel::kSystem;
    e.residual = "r" + std::to_string(vehicle);
    e.spacing = vehicle - 1;
    e.value = out.statistic;
    e.threshold = out.threshold;
    if (out.transition == Transition::kRaised) {
      e.type = EventType::kAlarmRaised;
      e.message =
          e.residual + " above its threshold (spacing d" + std::to_string(vehicle - 1) + ")";
      isolator_.OnSystemRaised(static_cast<int>(j), t);
    } else {
      e.type = EventType::kAlarmCleared;
      e.message = e.residual + " back below its threshold";
    }
    events->push_back(std::move(e));
  }

  // Component level.
  for (int i = 0; i < n_; ++i) {
    const auto& residuals = components_[i].residuals();
    for (int r = 0; r < residual::kComponentResidualCount; ++r) {
      const auto& res = residuals[r];
      double& ratio = snapshot_.component_ratio[i][r];
      if (!res.present) {
        ratio = NAN;
        continue;
      }
      ratio = std::abs(res.value) / component_thresholds_[r];
      if (!res.updated) continue;
      if (!warm) {
        flaggers_[i][r].Hold();
        continue;
      }
      const Transition tr = flaggers_[i][r].Update(ratio > 1.0, ratio < 0.8);
      if (tr == Transition::kNone) continue;
      const bool raised = tr == Transition::kRaised;
      isolator_.OnComponentFlag(i, r, raised, t);
      FdiEvent e;
      e.t_s = t;
      e.type = raised ? EventType::kAlarmRaised : EventType::kAlarmCleared;
      e.level = EventLevel::kComponent;
      e.residual = std::string(residual::ComponentResidualName(r));
      e.vehicle = i;
      e.value = res.value;
      e.threshold = component_thresholds_[r];
      e.message = e.residual + " of vehicle " + std::to_string(i) +
                  (raised ? " above its threshold" : " back below its threshold");
      events->push_back(std::move(e));
    }
    decision::ResidualMask mask = 0;
    for (int r = 0; r < residual::kComponentResidualCount; ++r) {
      if (flaggers_[i][r].active()) mask |= decision::Bit(r);
    }
    snapshot_.component_flags[i] = mask;
  }

  isolator_.Step(t, snapshot_.system_alarm, events);
  snapshot_.t_s = t;
  snapshot_.desired_gap_m = d_star;
  snapshot_.spacing_m = z_;
}

}  // namespace fdi::pipeline
