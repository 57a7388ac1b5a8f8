#include "fdi/sim/longitudinal_dynamics.hpp"

#include <cmath>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "fdi/common/error.hpp"

namespace fdi::sim {

LongitudinalDynamics::LongitudinalDynamics(double engine_tau_s, double step_s) : step_s_(step_s) {
  if (!std::isfinite(engine_tau_s) || engine_tau_s <= 0.0) {
    throw InvalidArgument("engine time constant must be positive (got " +
                          std::to_string(engine_tau_s) + ")");
  }
  if (!std::isfinite(step_s) || step_s <= 0.0) {
    throw InvalidArgument("integration step must be positive (got " + std::to_string(step_s) + ")");
  }
  // exp([[A_c, B_c], [0, 0]] h) = [[Φ, Γ], [0, 1]]: the exact zero-order-hold discretisation.
  Eigen::Matrix4d augmented = Eigen::Matrix4d::Zero();
  augmented(0, 1) = 1.0;
  augmented(1, 2) = 1.0;
  augmented(2, 2) = -1.0 / engine_tau_s;
  augmented(2, 3) = 1.0 / engine_tau_s;
  const Eigen::Matrix4d e = (augmented * step_s).exp();
  phi_ = e.topLeftCorner<3, 3>();
  gamma_ = e.topRightCorner<3, 1>();
}

void LongitudinalDynamics::Advance(double u, LongitudinalState* state) const {
  const Eigen::Vector3d x(state->position_m, state->speed_m_s, state->accel_m_s2);
  const Eigen::Vector3d next = phi_ * x + gamma_ * u;
  state->position_m = next(0);
  state->speed_m_s = next(1);
  state->accel_m_s2 = next(2);
}

LongitudinalState AnalyticLongitudinalSolution(const LongitudinalState& initial, double u,
                                               double tau, double t) {
  const double decay = std::exp(-t / tau);
  const double a_excess = initial.accel_m_s2 - u;
  LongitudinalState s;
  s.accel_m_s2 = u + a_excess * decay;
  s.speed_m_s = initial.speed_m_s + u * t + a_excess * tau * (1.0 - decay);
  s.position_m = initial.position_m + initial.speed_m_s * t + 0.5 * u * t * t +
                 a_excess * tau * (t - tau * (1.0 - decay));
  return s;
}

}  // namespace fdi::sim
