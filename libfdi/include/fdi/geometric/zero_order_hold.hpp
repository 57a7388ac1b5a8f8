#pragma once

#include <Eigen/Dense>

namespace fdi::geometric {

/// The zero-order-hold discretisation of ẋ = A x + u (DESIGN §4): x_{k+1} = Φ x_k + Ψ u_k for u
/// held over [kT, (k+1)T).
struct ZeroOrderHold {
  Eigen::MatrixXd Phi;  ///< n×n, Φ = e^{AT}.
  Eigen::MatrixXd Psi;  ///< n×n, Ψ = ∫₀ᵀ e^{As} ds (A may be singular).
};

/// Φ and Ψ from one matrix exponential, exp([[A, I], [0, 0]] T) = [[Φ, Ψ], [0, I]], so no
/// inverse of A is ever formed.
/// @param A n×n; @param period_s T > 0.
/// @throws fdi::InvalidArgument if A is not square or not finite, or T is not positive.
ZeroOrderHold DiscretizeZeroOrderHold(const Eigen::MatrixXd& A, double period_s);

}  // namespace fdi::geometric
