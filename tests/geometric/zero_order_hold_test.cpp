#include "fdi/geometric/zero_order_hold.hpp"

#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include "fdi/common/error.hpp"
#include "test_support.hpp"

namespace fdi::geometric {
namespace {

// Ψ = ∫₀ᵀ e^{As} ds by composite Simpson's rule, independent of the augmented exponential.
Eigen::MatrixXd PsiBySimpson(const Eigen::MatrixXd& A, double T, int intervals) {
  const double h = T / intervals;
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(A.rows(), A.cols());
  for (int k = 0; k <= intervals; ++k) {
    const double w = (k == 0 || k == intervals) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    sum += w * (A * (k * h)).exp();
  }
  return sum * h / 3.0;
}

TEST(ZeroOrderHold, MatchesExponentialAndQuadratureForSingularA) {
  const model::MonitorModel m = testing::Platoon(5, true);  // A is singular (A·1 = 0)
  for (double T : {0.01, 0.5}) {
    const ZeroOrderHold zoh = DiscretizeZeroOrderHold(m.A, T);
    EXPECT_TRUE(zoh.Phi.isApprox((m.A * T).exp(), 1e-12));
    EXPECT_TRUE(zoh.Psi.isApprox(PsiBySimpson(m.A, T, 200), 1e-10));
    // A Ψ = Φ − I holds for any A.
    EXPECT_LT((m.A * zoh.Psi - (zoh.Phi - Eigen::MatrixXd::Identity(5, 5))).norm(), 1e-12);
  }
  EXPECT_THROW(DiscretizeZeroOrderHold(m.A, 0.0), InvalidArgument);
  EXPECT_THROW(DiscretizeZeroOrderHold(Eigen::MatrixXd::Ones(2, 3), 0.1), InvalidArgument);
}

}  // namespace
}  // namespace fdi::geometric
