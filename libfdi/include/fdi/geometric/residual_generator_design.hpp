#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "fdi/geometric/pole_placement.hpp"
#include "fdi/geometric/subspace_iteration.hpp"

namespace fdi::geometric {

/// The plant a residual-generator bank is designed for:
///
///   ẋ = A x + B u + e(t) + L f,    z = C x + c_z,
///
/// with u a measured input, e a known exogenous input (identity input matrix), f the faults
/// (their directions L are passed to DesignResidualBank) and c_z a known output offset.
struct LinearPlant {
  Eigen::MatrixXd A;    ///< n×n, may be singular.
  Eigen::MatrixXd B;    ///< n×m, measured input (may have 0 columns).
  Eigen::MatrixXd C;    ///< p×n.
  Eigen::VectorXd c_z;  ///< p, output offset; empty means 0.
};

/// Options of DesignResidualBank.
///
/// Defaults: period_s = 0.01 (discrete design on the zero-order-hold plant, DESIGN §4); poles =
/// {−2 s⁻¹}; subspace.rank.tolerance = 1e-9; placement as PolePlacementOptions;
/// friend_tolerance = 1e-9; dc_gain_tolerance = 1e-9.
struct ResidualDesignOptions {
  /// T > 0: discrete design on the ZOH plant (Φ, Ψ), the run-time filter steps at T.
  /// T = 0: continuous design (analysis only; ResidualGenerator needs a discrete design).
  double period_s = 0.01;
  /// Continuous-time poles λ (Re λ < 0) of every channel's filter, closed under conjugation.
  /// One value is used for every state of the quotient; otherwise exactly one per quotient state.
  /// A discrete design places z = e^{λT}.
  std::vector<std::complex<double>> poles{-2.0};
  SubspaceIterationOptions subspace;  ///< Alg. 1–2 and every other rank decision.
  PolePlacementOptions placement;     ///< The quotient's pole placement.
  /// Accepted friend residual ‖(I − SSᵀ)(A + D0C)S‖ / max(1, ‖A‖).
  double friend_tolerance = 1e-9;
  /// A DC gain g with ‖g‖ ≤ dc_gain_tolerance · ‖M‖‖(F or I−F)⁻¹‖‖Q L_j‖ counts as zero.
  double dc_gain_tolerance = 1e-9;

  bool discrete() const { return period_s > 0.0; }
  /// @throws fdi::InvalidArgument naming the first bad field.
  void Validate() const;
};

/// How the design of one channel ended.
enum class ChannelStatus {
  kOk,                    ///< Decoupled, observable, placed, r_j ≈ f_j at DC.
  kZeroDcGain,            ///< Designed, but the DC gain f_j → r_j is 0: a constant fault is seen
                          ///< only transiently; r_j is normalised by its first Markov parameter.
  kNotIsolable,           ///< Theorem 1 fails: S*_j ∩ Im L_j ≠ 0 or S*_j = Rⁿ.
  kUnobservableQuotient,  ///< (M, A0) is not observable.
  kPolePlacementFailed,   ///< The quotient's poles could not be placed and verified.
  kFriendCheckFailed,     ///< ‖(I − SSᵀ)(A + D0C)S‖ too large: numerically unreliable.
};

/// "ok", "zero_dc_gain", "not_isolable", "unobservable_quotient", "pole_placement_failed",
/// "friend_check_failed".
const char* ToString(ChannelStatus status);

/// The design of the residual generator of one fault channel j (DESIGN §4). The matrices are
/// those of the design system (Φ, Ψ for a discrete design, A, I for a continuous one). With
/// y = z − c_z the filter is
///
///   discrete:   w_{k+1} = F w_k − Kz y_k + Q_Gamma_O u_k + Q_Psi e_k,   r_k = c (M w_k − H y_k)
///   continuous: ẇ = F w − Kz y + Q_Gamma_O u + Q_Psi e,                  r = c (M w − H y)
///
/// and its error ε = w − Q x obeys ε⁺ = F ε − Q Γ_f f (ε̇ = F ε − Q L f), blind to every other
/// channel. q = dim of the quotient Rⁿ/S*, ρ = rows of H.
struct ChannelDesign {
  int channel = 0;   ///< Column of L this residual isolates.
  std::string name;  ///< e.g. "r1".
  ChannelStatus status = ChannelStatus::kNotIsolable;
  std::string reason;  ///< Human-readable outcome, with the number that decided it.

  SubspaceIterationResult W;  ///< W*_j, Alg. 1 (n×dim W).
  SubspaceIterationResult S;  ///< S*_j, Alg. 2 (n×dim S).
  RankDecision theorem1;      ///< The decision on S*_j ∩ Im L_j (rank 0 ⇔ Theorem 1 holds).

  Eigen::MatrixXd D0;                    ///< n×p friend of S*: (A + D0 C) S* ⊆ S*.
  double friend_residual = 0.0;          ///< ‖(I − SSᵀ)(A + D0C)S‖ / max(1, ‖A‖).
  Eigen::MatrixXd H;                     ///< ρ×p, H C S* = 0, orthonormal rows.
  Eigen::MatrixXd Q;                     ///< q×n, quotient map: Q S* = 0, orthonormal rows.
  Eigen::MatrixXd M;                     ///< ρ×q, M = H C Qᵀ.
  Eigen::MatrixXd A0;                    ///< q×q, A0 = Q (A + D0 C) Qᵀ.
  SubspaceIterationResult unobservable;  ///< Unobservable subspace of (M, A0) (dim 0 needed).
  PolePlacementResult placement;         ///< D1 and its verification.
  Eigen::MatrixXd D1;                    ///< q×ρ, eig(A0 + D1 M) = asked poles.
  Eigen::MatrixXd F;                     ///< q×q, F = A0 + D1 M.
  Eigen::MatrixXd Kz;                    ///< q×p, Kz = Q D0 + D1 H.
  Eigen::MatrixXd Q_Gamma_O;             ///< q×m, Q Γ_O = Q Ψ B (discrete) or Q B (continuous).
  Eigen::MatrixXd Q_Psi;                 ///< q×n, Q Ψ (discrete) or Q (continuous): how e enters.
  Eigen::MatrixXd Q_Gamma_f;             ///< q×1, Q Ψ L_j (discrete) or Q L_j (continuous).
  Eigen::RowVectorXd c;                  ///< 1×ρ, DC normalisation c = gᵀ/(gᵀg).
  Eigen::MatrixXd start;                 ///< q×p, pinv(M) H: consistent start w_0 = start · y_0.
  double raw_dc_gain = 0.0;              ///< ‖g‖ before normalisation.

  bool feasible() const {
    return status == ChannelStatus::kOk || status == ChannelStatus::kZeroDcGain;
  }
  int quotient_dimension() const { return static_cast<int>(Q.rows()); }
};

/// A bank of residual generators, one per column of L, each blind to the other columns.
struct ResidualBankDesign {
  LinearPlant plant;                    ///< The continuous plant it was designed for.
  Eigen::MatrixXd L;                    ///< n×f fault channels, as given (not normalised).
  double period_s = 0.0;                ///< T; 0 for a continuous design.
  Eigen::MatrixXd state_matrix;         ///< Φ = e^{AT} (discrete) or A.
  Eigen::MatrixXd input_matrix;         ///< Γ_O = Ψ B (discrete) or B.
  Eigen::MatrixXd exogenous_matrix;     ///< Ψ (discrete) or I.
  Eigen::MatrixXd fault_matrix;         ///< Γ_f = Ψ L (discrete) or L.
  Eigen::MatrixXd K0;                   ///< n×k, orthonormal basis of Ker C.
  Eigen::VectorXd c_z;                  ///< p, the plant's output offset (zeros when it had none).
  std::vector<ChannelDesign> channels;  ///< One per column of L, in order.

  bool discrete() const { return period_s > 0.0; }
  int states() const { return static_cast<int>(plant.A.rows()); }
  int outputs() const { return static_cast<int>(plant.C.rows()); }
  int feasible_channels() const;
};

/// Synthesises one residual generator per column of L (Algorithms 1–2, Theorem 1, DESIGN §4):
/// for channel j, Γ = the other columns of L (normalised), W* = ConditionedInvariant, S* =
/// UnobservabilitySubspace, Theorem 1 (S* ∩ Im L_j = 0, dim S* < n), the friend D0 =
/// −(I − SSᵀ) A V2 pinv(C V2), H, Q, M, A0, the observability of (M, A0), the pole placement of
/// F = A0 + D1 M and the DC normalisation. A discrete design (options.period_s > 0) does all of
/// this on the ZOH plant (Φ, Ψ L). Channels that cannot be designed are returned with their
/// status and reason; this function throws only for bad input.
/// @param plant A n×n, B n×m, C p×n, c_z p or empty.
/// @param L n×f, f ≥ 1, no zero column.
/// @throws fdi::InvalidArgument on a size mismatch, a non-finite entry, a zero column of L or
///         bad options.
ResidualBankDesign DesignResidualBank(const LinearPlant& plant, const Eigen::MatrixXd& L,
                                      const ResidualDesignOptions& options = {});

}  // namespace fdi::geometric
