#pragma once

#include <Eigen/Dense>

namespace fdi::sim {

/// Longitudinal state of one vehicle: rear-bumper position P, speed v, acceleration a.
struct LongitudinalState {
  double position_m = 0.0;
  double speed_m_s = 0.0;
  double accel_m_s2 = 0.0;
};

/// Third-order longitudinal model of eq. 14, Ṗ = v, v̇ = a, ȧ = (u − a)/τ, integrated
/// exactly for a command u held constant over a step (zero-order hold). The discrete maps
/// come from one matrix exponential of the augmented matrix [[A_c, B_c], [0, 0]]·h.
class LongitudinalDynamics {
 public:
  /// @param engine_tau_s τ > 0 [s].  @param step_s the integration step h > 0 [s].
  /// @throws fdi::InvalidArgument if τ or h is not positive and finite.
  LongitudinalDynamics(double engine_tau_s, double step_s);

  /// Advances `state` by one step h with command u [m/s²] held over it. Allocation-free.
  void Advance(double u, LongitudinalState* state) const;

  double step_s() const { return step_s_; }
  const Eigen::Matrix3d& Phi() const { return phi_; }      ///< e^{A_c h}.
  const Eigen::Vector3d& Gamma() const { return gamma_; }  ///< ∫₀ʰ e^{A_c s} ds B_c.

 private:
  double step_s_;
  Eigen::Matrix3d phi_;
  Eigen::Vector3d gamma_;
};

/// Closed-form solution of eq. 14 from `initial` after `t` seconds of constant command u:
/// a(t) = u + (a0 − u)e^{−t/τ}, v(t) = v0 + ut + (a0 − u)τ(1 − e^{−t/τ}),
/// P(t) = P0 + v0 t + ut²/2 + (a0 − u)τ(t − τ(1 − e^{−t/τ})). Used to check the integrator.
LongitudinalState AnalyticLongitudinalSolution(const LongitudinalState& initial, double u,
                                               double engine_tau_s, double t);

}  // namespace fdi::sim
