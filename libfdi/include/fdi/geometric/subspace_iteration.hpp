#pragma once

#include <Eigen/Dense>
#include <vector>

#include "fdi/geometric/subspace.hpp"

namespace fdi::geometric {

/// Options of the fixed-point subspace algorithms (Alg. 1 and 2).
///
/// Defaults: rank.tolerance = 1e-9; max_iterations = 0, meaning n + 1 (a monotone sequence of
/// subspaces of Rⁿ settles in at most n steps).
struct SubspaceIterationOptions {
  RankOptions rank;        ///< Every rank decision of the iteration.
  int max_iterations = 0;  ///< ≥ 0; 0 = n + 1.
};

/// What one iteration of a subspace algorithm did.
struct SubspaceIterationStep {
  int dimension = 0;      ///< Dimension of the iterate after this step.
  RankDecision decisive;  ///< The rank decision of this step with the smallest gap.
};

/// A subspace computed by a fixed-point iteration, with its diagnostics.
struct SubspaceIterationResult {
  Eigen::MatrixXd basis;                     ///< n×d orthonormal basis of the limit.
  std::vector<SubspaceIterationStep> steps;  ///< Step 0 is the initial iterate.
  int iterations = 0;                        ///< Number of updates performed.
  bool converged = false;                    ///< The dimension stopped changing in time.

  int dimension() const { return static_cast<int>(basis.cols()); }
  /// Smallest singular-value gap over every step: how robust the computed dimension is.
  double SmallestGap() const;
};

}  // namespace fdi::geometric
