#include "fdi/geometric/subspace_iteration.hpp"

#include <limits>

#include "internal.hpp"

namespace fdi::geometric {

double SubspaceIterationResult::SmallestGap() const {
  double gap = std::numeric_limits<double>::infinity();
  for (const SubspaceIterationStep& s : steps) gap = std::min(gap, s.decisive.Gap());
  return gap;
}

namespace internal {

RankDecision LessDecisive(const RankDecision& a, const RankDecision& b) {
  return b.Gap() < a.Gap() ? b : a;
}

int IterationLimit(const SubspaceIterationOptions& options, Eigen::Index n) {
  return options.max_iterations > 0 ? options.max_iterations : static_cast<int>(n) + 1;
}

void IterateUntilDimensionRepeats(
    int limit, const std::function<Eigen::MatrixXd(const Eigen::MatrixXd&, RankDecision*)>& step,
    SubspaceIterationResult* result) {
  while (result->iterations < limit) {
    RankDecision decisive;
    Eigen::MatrixXd next = step(result->basis, &decisive);
    ++result->iterations;
    result->steps.push_back({static_cast<int>(next.cols()), decisive});
    const bool settled = next.cols() == result->basis.cols();
    result->basis = std::move(next);
    if (settled) {
      result->converged = true;
      return;
    }
  }
}

}  // namespace internal
}  // namespace fdi::geometric
