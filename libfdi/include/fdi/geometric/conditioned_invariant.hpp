#pragma once

#include <Eigen/Dense>

#include "fdi/geometric/subspace_iteration.hpp"

namespace fdi::geometric {

/// The smallest (C, A)-conditioned invariant subspace containing Im Γ, W* = inf 𝒲(A, Ker C, Im Γ)
/// — Algorithm 1, eq. (54)–(55):
///
///   W_0 = Im Γ,   W_{k+1} = Im Γ + A (W_k ∩ Ker C),   until dim W_k is constant.
///
/// It satisfies A (W* ∩ Ker C) ⊆ W*, i.e. an output injection D exists with (A + DC) W* ⊆ W*.
/// @param A n×n (any rank); @param C p×n; @param Gamma n×m, the directions to contain.
/// @throws fdi::InvalidArgument on a size mismatch, a non-finite entry or bad options.
SubspaceIterationResult ConditionedInvariant(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C,
                                             const Eigen::MatrixXd& Gamma,
                                             const SubspaceIterationOptions& options = {});

/// As ConditionedInvariant, with an orthonormal basis K0 (n×k) of Ker C precomputed once for a
/// bank of channels.
SubspaceIterationResult ConditionedInvariantGivenKernel(
    const Eigen::MatrixXd& A, const Eigen::MatrixXd& K0, const Eigen::MatrixXd& Gamma,
    const SubspaceIterationOptions& options = {});

}  // namespace fdi::geometric
