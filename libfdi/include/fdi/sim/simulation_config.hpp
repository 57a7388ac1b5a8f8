#pragma once

#include <cstdint>
#include <vector>

#include "fdi/model/platoon_params.hpp"
#include "fdi/sim/fault.hpp"
#include "fdi/sim/longitudinal_dynamics.hpp"
#include "fdi/sim/noise_params.hpp"
#include "fdi/sim/reference_profile.hpp"

namespace fdi::sim {

/// Everything a simulation of the platoon needs. Defaults: DESIGN §7 (3 vehicles, T = 0.01 s,
/// 100 s, seed 1, no faults, constant reference speed, straight road, start at equilibrium).
struct SimulationConfig {
  /// The period T is within [kMinPeriodS, kMaxPeriodS]: below 0.1 ms a run of any length is
  /// millions of ticks (and the 1 ms substep no longer divides it), above 1 s the controller
  /// and the residuals are not meaningful.
  static constexpr double kMinPeriodS = 1e-4;
  static constexpr double kMaxPeriodS = 1.0;
  /// A run is at most 10^9 ticks (duration_s / period_s): 10^7 s at T = 0.01 s. It bounds the
  /// run time and memory of a simulation and keeps every tick count, time in ns and index in
  /// 64 bits.
  static constexpr double kMaxTicks = 1e9;

  model::PlatoonParams platoon;
  double period_s = 0.01;  ///< Control and sample period T.
  double duration_s = 100.0;
  std::uint64_t seed = 1;
  NoiseParams noise;
  std::vector<SpeedProfileSegment> leader_profile;  ///< Added to the cruise speed.
  std::vector<RoadArc> road;                        ///< Empty: a straight road.
  std::vector<FaultSpec> faults;
  std::vector<double> initial_gap_error_m;      ///< Empty or n−1 entries: d_j(0) − d*.
  std::vector<double> initial_speed_error_m_s;  ///< Empty or n entries: v_i(0) − v_ref(0).

  /// Integration substep: the largest h ≤ 1 ms that divides T.
  int substeps() const;
  /// Number of frames produced, at t = 0, T, …, (ticks − 1)T: round(duration_s / period_s),
  /// at most kMaxTicks once Validate() passed (an invalid config saturates: 0 for a NaN or
  /// negative ratio, INT64_MAX for one beyond 64 bits, never undefined behaviour).
  std::int64_t ticks() const;
  ReferenceProfile Reference() const { return {platoon.cruise_speed_m_s, leader_profile}; }

  /// @throws fdi::FieldError naming the first bad field (e.g. period_s outside
  ///         [kMinPeriodS, kMaxPeriodS], duration_s beyond kMaxTicks periods).
  void Validate() const;
};

/// The initial longitudinal states: leader at P = 0, each follower d*(v_ref(0)) plus its
/// initial gap error behind the vehicle ahead, all at v_ref(0) plus their speed errors, a = 0.
std::vector<LongitudinalState> InitialStates(const SimulationConfig& config);

}  // namespace fdi::sim
