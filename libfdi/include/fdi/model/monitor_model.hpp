#pragma once

#include <Eigen/Dense>

#include "fdi/model/platoon_params.hpp"

namespace fdi::model {

/// Which last row of A to build (DESIGN §3.2).
enum class ModelVariant {
  kCorrected,  ///< Last row [… m_{n−2}, −m_{n−2}]: the identity of the control law.
  kPaper,  ///< The paper's printed last row [… m_{n−2}, −1 − m_{n−2}]; comparison only.
};

/// The RSU's linear model of the platoon, the identity form of eq. 33–34 (DESIGN §3.2):
///
///   Ṗ = A P + B O + e(t) + L f,    z = C P + c_z
///
/// with P ∈ Rⁿ the rear-bumper positions, O ∈ Rⁿ the measured accelerations, z ∈ Rⁿ⁻¹ the
/// roadside spacings d_j = P_j − P_{j+1} − L_{j+1} and f ∈ Rⁿ the vehicle faults (violations
/// of each vehicle's control law, in m/s).
struct MonitorModel {
  Eigen::MatrixXd A;      ///< n×n, A = G C (corrected variant).
  Eigen::MatrixXd B;      ///< n×n, −diag(1/k_i).
  Eigen::MatrixXd C;      ///< (n−1)×n, row j = e_jᵀ − e_{j+1}ᵀ.
  Eigen::VectorXd c_z;    ///< n−1, −[L_1 … L_{n−1}]ᵀ.
  Eigen::MatrixXd G;      ///< n×(n−1), column j g_j = −e_j + m_j e_{j+1}, m_j = k_j/k_{j+1}.
  Eigen::MatrixXd L;      ///< n×n identity: fault direction of vehicle i is e_i.
  Eigen::VectorXd gains;  ///< n, k_i.
  ModelVariant variant = ModelVariant::kCorrected;

  int vehicles() const { return static_cast<int>(A.rows()); }

  /// e(t) = −G(L_{1..n−1} + d*·1) + v_ref·1 (DESIGN §3.2), written into `out` (size n)
  /// without allocating.
  void Exogenous(double v_ref_m_s, double desired_gap_m, Eigen::Ref<Eigen::VectorXd> out) const;

  /// Convenience overload that allocates its result.
  Eigen::VectorXd Exogenous(double v_ref_m_s, double desired_gap_m) const;
};

/// Builds the monitor model of DESIGN §3.2 for `params` (any n ≥ 2, any positive gains).
/// @throws fdi::InvalidArgument if `params` fails PlatoonParams::Validate().
MonitorModel BuildMonitorModel(const PlatoonParams& params,
                               ModelVariant variant = ModelVariant::kCorrected);

/// Where a platoon settles under constant vehicle faults f (m/s, one per vehicle).
struct SteadyState {
  double speed_offset_m_s = 0.0;  ///< Common speed minus v_ref.
  Eigen::VectorXd gap_offset_m;   ///< n−1, d_j − d* for each spacing.
};

/// Steady state of the closed loop under constant faults f (DESIGN §3.2 with Ṗ = v_s·1,
/// O = 0): G δ = Δv·1 − f, and kᵀG = 0 gives Δv = kᵀf / Σk. The system in δ is consistent and
/// G has full column rank, so δ is unique.
/// @pre f.size() == model.vehicles(); the model is the corrected variant.
/// @throws fdi::InvalidArgument on a size mismatch or the paper variant.
SteadyState SteadyStateUnderFaults(const MonitorModel& model, const Eigen::VectorXd& f);

}  // namespace fdi::model
