#pragma once

#include <Eigen/Dense>
#include <limits>

namespace fdi::geometric {

/// How every rank decision of this library is taken (DESIGN §4): a singular value σ of a matrix
/// X counts when σ > tolerance · max(1, σ_1(X)).
///
/// Default: tolerance = 1e-9. In the platoon designs "zero" singular values are ≤ 1e-15 and
/// real ones ≥ 0.34, so any tolerance in [1e-13, 1e-2] gives the same subspaces.
struct RankOptions {
  double tolerance = 1e-9;  ///< Relative threshold, > 0 and < 1.

  /// @throws fdi::InvalidArgument if the tolerance is not in (0, 1).
  void Validate() const;
};

/// The singular values that decided one rank: how clear-cut the decision was.
struct RankDecision {
  int rank = 0;            ///< Number of singular values kept.
  double scale = 1.0;      ///< max(1, σ_1) (or the documented scale of the operation).
  double threshold = 0.0;  ///< tolerance · scale.
  double smallest_kept = std::numeric_limits<double>::infinity();  ///< σ_rank (∞ if none).
  double largest_dropped = 0.0;                                    ///< σ_{rank+1} (0 if none).

  /// smallest_kept / largest_dropped: the singular-value gap (∞ when nothing was dropped or
  /// the dropped values are exactly 0; scale / largest_dropped when nothing was kept). A gap
  /// near 1 means the rank is ill-determined.
  double Gap() const;
};

/// Subspaces are represented by orthonormal bases: an n×k matrix V with VᵀV = I_k (k may be 0).

/// Orthonormal basis of Im X (left singular vectors of the kept singular values).
/// @param X n×m, any m ≥ 0.
/// @return n×r with r = rank(X).
/// @throws fdi::InvalidArgument if X has a non-finite entry or the options are invalid.
Eigen::MatrixXd Orth(const Eigen::MatrixXd& X, const RankOptions& options = {},
                     RankDecision* decision = nullptr);

/// Orthonormal basis of Ker X = {x : X x = 0}, from the right singular vectors beyond the rank.
/// @param X m×n, any m ≥ 0 (m = 0 gives Rⁿ).
/// @return n×(n − rank(X)).
/// @throws fdi::InvalidArgument as Orth.
Eigen::MatrixXd Null(const Eigen::MatrixXd& X, const RankOptions& options = {},
                     RankDecision* decision = nullptr);

/// Orthonormal basis of the orthogonal complement of Im V, V⊥ = null(Vᵀ). No rank decision is
/// needed because V is already an orthonormal basis (computed by a Householder QR of V).
/// @param V n×k with orthonormal columns.
/// @return n×(n − k).
Eigen::MatrixXd Complement(const Eigen::MatrixXd& V);

/// V + Im Y = orth([V, Y]), computed as [V, orth((I − VVᵀ)Y)] so that the rank decision is taken
/// on the part of Y outside V, relative to max(1, σ_1(Y)).
/// @param V n×k orthonormal; @param Y n×m arbitrary.
/// @return n×(k + r), orthonormal, its first k columns equal to V.
/// @throws fdi::InvalidArgument on a row mismatch.
Eigen::MatrixXd Sum(const Eigen::MatrixXd& V, const Eigen::MatrixXd& Y,
                    const RankOptions& options = {}, RankDecision* decision = nullptr);

/// V ∩ W = null([null(Vᵀ) null(Wᵀ)]ᵀ) (DESIGN §4), computed as W·null((I − VVᵀ)W) with the
/// smaller of the two as W: the singular values decided on are then the sines of the principal
/// angles between the subspaces, so a small angle is resolved to full precision.
/// @param V n×k, W n×l, both orthonormal.
/// @return n×d orthonormal, d = dim(V ∩ W).
/// @throws fdi::InvalidArgument on a row mismatch.
Eigen::MatrixXd Intersection(const Eigen::MatrixXd& V, const Eigen::MatrixXd& W,
                             const RankOptions& options = {}, RankDecision* decision = nullptr);

/// Preimage A⁻¹(Z) = {x : A x ∈ Im Z} = null(null(Zᵀ)ᵀ A) (DESIGN §4). A may be singular; it is
/// never inverted.
/// @param A n×n (any rank); @param Z n×k orthonormal.
/// @return n×d orthonormal.
/// @throws fdi::InvalidArgument on a size mismatch.
Eigen::MatrixXd Preimage(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Z,
                         const RankOptions& options = {}, RankDecision* decision = nullptr);

/// Principal angles θ_1 ≤ … ≤ θ_min(k,l) between Im V and Im W (radians, in [0, π/2]), from the
/// singular values of VᵀW (cosines) and of (I − VVᵀ)W (sines), each used where it is accurate.
/// @param V n×k, W n×l orthonormal.
Eigen::VectorXd PrincipalAngles(const Eigen::MatrixXd& V, const Eigen::MatrixXd& W);

/// Distance between two subspaces: sin of the largest principal angle when the dimensions
/// agree, 1 when they differ (the gap metric ‖P_V − P_W‖₂).
double SubspaceDistance(const Eigen::MatrixXd& V, const Eigen::MatrixXd& W);

/// ‖VᵀV − I‖_max ≤ tolerance.
bool IsOrthonormal(const Eigen::MatrixXd& V, double tolerance = 1e-12);

}  // namespace fdi::geometric
