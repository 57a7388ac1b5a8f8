#include "fdi/geometric/subspace_iteration.hpp"

#include <limits>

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

}  // namespace internal
}  // namespace fdi::geometric
