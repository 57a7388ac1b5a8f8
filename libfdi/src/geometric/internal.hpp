#pragma once

// Private helpers of fdi::geometric, shared by its source files; not installed.
#include <Eigen/Dense>
#include <functional>

#include "fdi/geometric/subspace.hpp"

namespace fdi::geometric::internal {

/// rank = #{σ > tolerance · max(1, σ_1, scale)} for singular values in descending order.
RankDecision DecideRank(const Eigen::VectorXd& singular_values, double scale, double tolerance);

/// @throws fdi::InvalidArgument naming `what` if X has a non-finite entry.
void RequireFinite(const Eigen::MatrixXd& X, const char* what);

/// @throws fdi::InvalidArgument naming `what` if X does not have `rows` rows.
void RequireRows(const Eigen::MatrixXd& X, Eigen::Index rows, const char* what);

/// Writes d to *out when out is not null.
void Store(const RankDecision& d, RankDecision* out);

}  // namespace fdi::geometric::internal

#include "fdi/geometric/subspace_iteration.hpp"

namespace fdi::geometric::internal {

/// The decision of the two with the smaller singular-value gap.
RankDecision LessDecisive(const RankDecision& a, const RankDecision& b);

/// options.max_iterations, or n + 1 when it is 0.
int IterationLimit(const SubspaceIterationOptions& options, Eigen::Index n);

/// The fixed-point loop shared by Alg. 1 and Alg. 2: basis ← step(basis) until the dimension
/// repeats (both sequences are monotone, so that is convergence) or `limit` iterations. Each
/// step reports the least decisive rank decision it took; every iteration is recorded in
/// result->steps.
void IterateUntilDimensionRepeats(
    int limit, const std::function<Eigen::MatrixXd(const Eigen::MatrixXd&, RankDecision*)>& step,
    SubspaceIterationResult* result);

/// @throws fdi::InvalidArgument unless A is n×n, C has n columns and X has n rows.
void RequireSystem(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::MatrixXd& X,
                   const char* what);

}  // namespace fdi::geometric::internal
