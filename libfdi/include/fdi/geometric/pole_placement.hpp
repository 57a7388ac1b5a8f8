#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "fdi/geometric/subspace.hpp"

namespace fdi::geometric {

/// Options of PlaceStateFeedbackPoles / PlaceObserverPoles.
///
/// Defaults: attempts = 16, seed = 1, tolerance = 1e-8, max_condition = 1e14,
/// rank.tolerance = 1e-9.
struct PolePlacementOptions {
  int attempts = 16;  ///< Seeded random parameter matrices tried; the best conditioned wins.
  unsigned seed = 1;  ///< Seed of those matrices (the result is deterministic).
  /// Accepted |achieved − asked| / max(1, |asked|). For a pole repeated beyond the number of
  /// inputs the closed loop has a Jordan chain of length ℓ and its eigenvalues are only
  /// determined to ≈ ε^{1/ℓ}; the accepted error is then tolerance^{1/ℓ}.
  double tolerance = 1e-8;
  /// An attempt is discarded when a Sylvester unit system has reciprocal condition number
  /// ≤ 1 / max_condition (the open loop shares a pole with Λ) or X has condition ≥ max_condition.
  double max_condition = 1e14;
  RankOptions rank;  ///< Controllability decision.
};

/// Outcome of a pole placement.
enum class PolePlacementStatus {
  kOk,              ///< Placed and verified.
  kUncontrollable,  ///< The pair has uncontrollable (unobservable) modes; nothing was placed.
  kInaccurate,      ///< A gain was found but the verified poles miss the target.
};

/// A pole placement with its verification.
struct PolePlacementResult {
  PolePlacementStatus status = PolePlacementStatus::kUncontrollable;
  std::string message;                         ///< Why it failed, or a one-line summary.
  Eigen::MatrixXd gain;                        ///< K (m×n) for A + B K, or D (n×p) for A + D C.
  std::vector<std::complex<double>> achieved;  ///< Eigenvalues of the closed loop.
  double max_pole_error = 0.0;  ///< max relative distance of an asked pole to its achieved one.
  /// Condition number of the closed loop's (block-)eigenvector basis X, A + BK = X Λ X⁻¹: how
  /// sensitive the placed poles are to perturbations (1 is ideal).
  double eigenvector_condition = 0.0;
  int controllable_dimension = 0;  ///< Dimension of the controllable subspace.

  bool ok() const { return status == PolePlacementStatus::kOk; }
};

/// Multi-input pole placement by the Sylvester-equation method: for a seeded random G (m×n)
/// solve A X − X Λ = −B G with Λ a real block-triangular matrix with the asked spectrum
/// (2×2 blocks [[a, b], [−b, a]] for a ± ib; Jordan chains where a pole repeats more often than
/// there are inputs), then K = G X⁻¹ so that A + BK = X Λ X⁻¹. Of `attempts` tries the one with
/// the best conditioned X is kept, and its eigenvalues are verified.
/// @param A n×n; @param B n×m; @param poles n values, closed under conjugation.
/// @throws fdi::InvalidArgument on a size mismatch, a non-finite entry, a set of poles that is
///         not closed under conjugation or of the wrong size, or bad options.
PolePlacementResult PlaceStateFeedbackPoles(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                            const std::vector<std::complex<double>>& poles,
                                            const PolePlacementOptions& options = {});

/// Observer (output-injection) pole placement by duality: D (n×p) such that eig(A + D C) =
/// poles, from PlaceStateFeedbackPoles(Aᵀ, Cᵀ) and D = Kᵀ.
/// @param A n×n; @param C p×n.
/// @throws as PlaceStateFeedbackPoles.
PolePlacementResult PlaceObserverPoles(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C,
                                       const std::vector<std::complex<double>>& poles,
                                       const PolePlacementOptions& options = {});

}  // namespace fdi::geometric
