#include "fdi/geometric/unobservability_subspace.hpp"

#include "internal.hpp"

namespace fdi::geometric {

SubspaceIterationResult UnobservabilitySubspace(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C,
                                                const Eigen::MatrixXd& W,
                                                const SubspaceIterationOptions& options) {
  internal::RequireSystem(A, C, W, "UnobservabilitySubspace");
  return UnobservabilitySubspaceGivenKernel(A, Null(C, options.rank), W, options);
}

SubspaceIterationResult UnobservabilitySubspaceGivenKernel(
    const Eigen::MatrixXd& A, const Eigen::MatrixXd& K0, const Eigen::MatrixXd& W,
    const SubspaceIterationOptions& options) {
  internal::RequireSystem(A, K0.transpose(), W, "UnobservabilitySubspace");
  options.rank.Validate();
  const Eigen::Index n = A.rows();
  const int limit = internal::IterationLimit(options, n);
  SubspaceIterationResult result;
  // Eq. (56): S_0 = Rⁿ.
  result.basis = Eigen::MatrixXd::Identity(n, n);
  result.steps.push_back({static_cast<int>(n), RankDecision{}});
  // Eq. (57): S_{k+1} = W* + (A⁻¹(S_k) ∩ Ker C). The sequence shrinks, so it has settled as
  // soon as the dimension repeats.
  internal::IterateUntilDimensionRepeats(
      limit,
      [&](const Eigen::MatrixXd& Sk, RankDecision* decisive) {
        RankDecision d_pre, d_int, d_sum;
        const Eigen::MatrixXd pre = Preimage(A, Sk, options.rank, &d_pre);
        const Eigen::MatrixXd pk = Intersection(pre, K0, options.rank, &d_int);
        Eigen::MatrixXd next = Sum(W, pk, options.rank, &d_sum);
        *decisive = internal::LessDecisive(d_pre, internal::LessDecisive(d_int, d_sum));
        return next;
      },
      &result);
  return result;
}

SubspaceIterationResult UnobservableSubspace(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C,
                                             const SubspaceIterationOptions& options) {
  internal::RequireSystem(A, C, Eigen::MatrixXd(A.rows(), 0), "UnobservableSubspace");
  options.rank.Validate();
  const int limit = internal::IterationLimit(options, A.rows());
  SubspaceIterationResult result;
  RankDecision d;
  result.basis = Null(C, options.rank, &d);  // V_0 = Ker C
  result.steps.push_back({static_cast<int>(result.basis.cols()), d});
  result.converged = result.basis.cols() == 0;
  while (!result.converged && result.iterations < limit) {
    // V_{k+1} = V_k ∩ A⁻¹(V_k): the largest A-invariant subspace of Ker C is its limit.
    RankDecision d_pre, d_int;
    const Eigen::MatrixXd pre = Preimage(A, result.basis, options.rank, &d_pre);
    Eigen::MatrixXd next = Intersection(result.basis, pre, options.rank, &d_int);
    ++result.iterations;
    result.steps.push_back({static_cast<int>(next.cols()), internal::LessDecisive(d_pre, d_int)});
    result.converged = next.cols() == result.basis.cols() || next.cols() == 0;
    result.basis = std::move(next);
  }
  return result;
}

}  // namespace fdi::geometric
