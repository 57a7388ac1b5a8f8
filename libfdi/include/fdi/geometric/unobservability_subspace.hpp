#pragma once

#include <Eigen/Dense>

#include "fdi/geometric/subspace_iteration.hpp"

namespace fdi::geometric {

/// The smallest unobservability subspace containing the conditioned invariant W*,
/// S* = inf 𝒮(A, Ker C, W*) — Algorithm 2, eq. (56)–(57):
///
///   S_0 = Rⁿ,   S_{k+1} = W* + (A⁻¹(S_k) ∩ Ker C),   until dim S_k is constant,
///
/// with A⁻¹ the preimage (A may be singular). S* is the unobservable subspace of (C, A + DC)
/// for a friend D of W*; a residual generator that is blind to Im Γ ⊆ W* sees exactly the
/// quotient Rⁿ / S*.
/// @param A n×n; @param C p×n; @param W n×w orthonormal basis of W* (from ConditionedInvariant).
/// @throws fdi::InvalidArgument on a size mismatch, a non-finite entry or bad options.
SubspaceIterationResult UnobservabilitySubspace(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C,
                                                const Eigen::MatrixXd& W,
                                                const SubspaceIterationOptions& options = {});

/// As UnobservabilitySubspace, with an orthonormal basis K0 (n×k) of Ker C precomputed.
SubspaceIterationResult UnobservabilitySubspaceGivenKernel(
    const Eigen::MatrixXd& A, const Eigen::MatrixXd& K0, const Eigen::MatrixXd& W,
    const SubspaceIterationOptions& options = {});

/// The unobservable subspace of the pair (C, A): the largest A-invariant subspace of Ker C,
/// V_0 = Ker C, V_{k+1} = V_k ∩ A⁻¹(V_k). Dimension 0 ⇔ (C, A) observable.
/// @param A n×n; @param C p×n (p may be 0, then everything is unobservable).
SubspaceIterationResult UnobservableSubspace(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C,
                                             const SubspaceIterationOptions& options = {});

}  // namespace fdi::geometric
