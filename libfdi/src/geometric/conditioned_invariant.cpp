#include "fdi/geometric/conditioned_invariant.hpp"

#include <string>

#include "fdi/common/error.hpp"
#include "internal.hpp"

namespace fdi::geometric {
namespace internal {

void RequireSystem(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, const Eigen::MatrixXd& X,
                   const char* what) {
  if (A.rows() != A.cols()) {
    throw InvalidArgument(std::string(what) + ": A must be square (got " +
                          std::to_string(A.rows()) + "x" + std::to_string(A.cols()) + ")");
  }
  if (C.cols() != A.rows()) {
    throw InvalidArgument(std::string(what) + ": C must have " + std::to_string(A.rows()) +
                          " columns (got " + std::to_string(C.cols()) + ")");
  }
  RequireRows(X, A.rows(), what);
  RequireFinite(A, what);
  RequireFinite(C, what);
  RequireFinite(X, what);
}

}  // namespace internal

SubspaceIterationResult ConditionedInvariant(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C,
                                             const Eigen::MatrixXd& Gamma,
                                             const SubspaceIterationOptions& options) {
  internal::RequireSystem(A, C, Gamma, "ConditionedInvariant");
  return ConditionedInvariantGivenKernel(A, Null(C, options.rank), Gamma, options);
}

SubspaceIterationResult ConditionedInvariantGivenKernel(const Eigen::MatrixXd& A,
                                                        const Eigen::MatrixXd& K0,
                                                        const Eigen::MatrixXd& Gamma,
                                                        const SubspaceIterationOptions& options) {
  internal::RequireSystem(A, K0.transpose(), Gamma, "ConditionedInvariant");
  options.rank.Validate();
  const int limit = internal::IterationLimit(options, A.rows());
  SubspaceIterationResult result;
  RankDecision d;
  // Eq. (54): W_0 = Im Γ.
  const Eigen::MatrixXd W0 = Orth(Gamma, options.rank, &d);
  result.basis = W0;
  result.steps.push_back({static_cast<int>(W0.cols()), d});
  // Eq. (55): W_{k+1} = Im Γ + A (W_k ∩ Ker C). The sequence grows, so it has settled as soon
  // as the dimension repeats.
  internal::IterateUntilDimensionRepeats(
      limit,
      [&](const Eigen::MatrixXd& Wk, RankDecision* decisive) {
        RankDecision d_int, d_sum;
        const Eigen::MatrixXd WK = Intersection(Wk, K0, options.rank, &d_int);
        Eigen::MatrixXd next = Sum(W0, A * WK, options.rank, &d_sum);
        *decisive = internal::LessDecisive(d_int, d_sum);
        return next;
      },
      &result);
  return result;
}

}  // namespace fdi::geometric
