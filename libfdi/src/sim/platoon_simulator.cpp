#include "fdi/sim/platoon_simulator.hpp"

namespace fdi::sim {
PlatoonSimulator::PlatoonSimulator(SimulationConfig config)
    : config_((config.Validate(), std::move(config))),
      reference_(config_.Reference()),
      road_(config_.road),
      roadside_(config_.seed, config_.platoon.vehicles() - 1, config_.noise.roadside_m) {
  const int n = config_.platoon.vehicles();
  const std::vector<LongitudinalState> initial = InitialStates(config_);
  vehicles_.reserve(n);
  for (int i = 0; i < n; ++i) vehicles_.emplace_back(config_, i, initial[i]);
  frame_.truth.resize(n);
  frame_.samples.resize(n);
  frame_.true_gap_m.resize(n - 1);
  frame_.roadside_gap_m.resize(n - 1);
}

const Frame& PlatoonSimulator::Step() {
  const int n = static_cast<int>(vehicles_.size());
  const double t = static_cast<double>(tick_) * config_.period_s;
  frame_.tick = tick_;
  frame_.t_s = t;
  frame_.v_ref_m_s = reference_.SpeedAt(t);
  frame_.desired_gap_m = config_.platoon.DesiredGap(frame_.v_ref_m_s);
  for (int j = 0; j < n - 1; ++j) {
    frame_.true_gap_m[j] = vehicles_[j].truth().position_m - vehicles_[j + 1].truth().position_m -
                           config_.platoon.length_m[j + 1];
  }
  roadside_.Measure(frame_.true_gap_m, &frame_.roadside_gap_m);
  for (int i = 0; i < n; ++i) {
    const double front = i > 0 ? frame_.true_gap_m[i - 1] : kNoReading;
    const double rear = i < n - 1 ? frame_.true_gap_m[i] : kNoReading;
    frame_.samples[i] = vehicles_[i].Sense(tick_, t, frame_.v_ref_m_s, front, rear);
    vehicles_[i].Control(frame_.desired_gap_m);
    frame_.truth[i] = vehicles_[i].truth();
  }
  for (SimulatedVehicle& v : vehicles_) v.Advance(road_);
  ++tick_;
  return frame_;
}

}  // namespace fdi::sim
