// Algorithms 1 and 2 (conditioned invariant, unobservability subspace) and the unobservable
// subspace of a pair.
#include <gtest/gtest.h>

#include "fdi/common/error.hpp"
#include "fdi/geometric/conditioned_invariant.hpp"
#include "fdi/geometric/subspace.hpp"
#include "fdi/geometric/unobservability_subspace.hpp"
#include "test_support.hpp"

namespace fdi::geometric {
namespace {

using testing::RandomMatrix;

double OutsideFraction(const Eigen::MatrixXd& V, const Eigen::MatrixXd& X) {
  if (X.cols() == 0) return 0.0;
  const Eigen::MatrixXd P = X - V * (V.transpose() * X);
  return P.norm() / std::max(1e-300, X.norm());
}

// Triple integrator ẋ1 = x2, ẋ2 = x3, measured x1, disturbance on x3: the disturbance reaches
// the output through the whole chain, so W* = R³, found in dimensions 1, 2, 3.
TEST(ConditionedInvariant, ChainOfIntegratorsGrowsOneDimensionPerStep) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3, 3);
  A(0, 1) = 1.0;
  A(1, 2) = 1.0;
  const Eigen::MatrixXd C = Eigen::RowVector3d(1, 0, 0);
  const Eigen::MatrixXd Gamma = Eigen::Vector3d(0, 0, 1);
  const SubspaceIterationResult W = ConditionedInvariant(A, C, Gamma);
  EXPECT_TRUE(W.converged);
  EXPECT_EQ(W.dimension(), 3);
  ASSERT_EQ(W.steps.size(), 4u);
  EXPECT_EQ(W.steps[0].dimension, 1);
  EXPECT_EQ(W.steps[1].dimension, 2);
  EXPECT_EQ(W.steps[2].dimension, 3);
  EXPECT_EQ(W.steps[3].dimension, 3);
  EXPECT_EQ(W.iterations, 3);
  // Measuring x3 instead stops the chain at once: W* ∩ Ker C = 0.
  const SubspaceIterationResult W3 = ConditionedInvariant(A, Eigen::RowVector3d(0, 0, 1), Gamma);
  EXPECT_EQ(W3.dimension(), 1);
}

class RandomSystems : public ::testing::TestWithParam<unsigned> {};

// W* ⊇ Im Γ, A (W* ∩ Ker C) ⊆ W* (conditioned invariance) and W* = Im Γ + A(W* ∩ Ker C) (the
// fixed point); S* ⊇ W*, S* = W* + (A⁻¹S* ∩ Ker C); dimensions monotone per step.
TEST_P(RandomSystems, FixedPointsAndInvariance) {
  std::mt19937 rng(GetParam());
  const int n = 5 + GetParam() % 6, p = 1 + GetParam() % 3, g = 1 + GetParam() % 2;
  const Eigen::MatrixXd A = RandomMatrix(n, n, rng);
  const Eigen::MatrixXd C = RandomMatrix(p, n, rng);
  // Γ with a component in Ker C, so that the algorithm has work to do.
  const Eigen::MatrixXd K0 = Null(C);
  const Eigen::MatrixXd Gamma = K0 * RandomMatrix(K0.cols(), g, rng);
  const SubspaceIterationResult W = ConditionedInvariant(A, C, Gamma);
  ASSERT_TRUE(W.converged);
  const Eigen::MatrixXd& Wb = W.basis;
  EXPECT_TRUE(IsOrthonormal(Wb, 1e-10));
  EXPECT_LT(OutsideFraction(Wb, Gamma), 1e-10);
  const Eigen::MatrixXd WK = Intersection(Wb, K0);
  EXPECT_LT(OutsideFraction(Wb, A * WK), 1e-9);
  EXPECT_LT(SubspaceDistance(Sum(Orth(Gamma), A * WK), Wb), 1e-9);
  for (size_t k = 1; k < W.steps.size(); ++k) {
    EXPECT_GE(W.steps[k].dimension, W.steps[k - 1].dimension);
  }
  EXPECT_EQ(W.iterations + 1, static_cast<int>(W.steps.size()));

  const SubspaceIterationResult S = UnobservabilitySubspace(A, C, Wb);
  ASSERT_TRUE(S.converged);
  const Eigen::MatrixXd& Sb = S.basis;
  EXPECT_LT(OutsideFraction(Sb, Wb), 1e-10);
  EXPECT_LT(SubspaceDistance(Sum(Wb, Intersection(Preimage(A, Sb), K0)), Sb), 1e-9);
  for (size_t k = 1; k < S.steps.size(); ++k) {
    EXPECT_LE(S.steps[k].dimension, S.steps[k - 1].dimension);
  }
  EXPECT_GT(S.SmallestGap(), 1e3);
}

// Under x = T x' (T orthogonal): A' = TᵀAT, C' = CT, Γ' = TᵀΓ, and the subspaces map by Tᵀ.
TEST_P(RandomSystems, CoordinateFree) {
  std::mt19937 rng(100 + GetParam());
  const int n = 6, p = 2;
  const Eigen::MatrixXd A = RandomMatrix(n, n, rng);
  const Eigen::MatrixXd C = RandomMatrix(p, n, rng);
  const Eigen::MatrixXd Gamma = Null(C) * RandomMatrix(n - p, 1, rng);
  const Eigen::MatrixXd T = testing::RandomOrthogonal(n, rng);
  const SubspaceIterationResult W = ConditionedInvariant(A, C, Gamma);
  const SubspaceIterationResult Wt =
      ConditionedInvariant(T.transpose() * A * T, C * T, T.transpose() * Gamma);
  EXPECT_LT(SubspaceDistance(T * Wt.basis, W.basis), 1e-9);
  const SubspaceIterationResult S = UnobservabilitySubspace(A, C, W.basis);
  const SubspaceIterationResult St =
      UnobservabilitySubspace(T.transpose() * A * T, C * T, Wt.basis);
  EXPECT_LT(SubspaceDistance(T * St.basis, S.basis), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomSystems, ::testing::Range(1u, 13u));

TEST(UnobservableSubspace, FindsAHiddenBlock) {
  std::mt19937 rng(2);
  // The last h states are not measured and do not reach the measured ones: unobservable.
  const int n = 6, h = 2;
  Eigen::MatrixXd A = RandomMatrix(n, n, rng);
  A.topRightCorner(n - h, h).setZero();
  Eigen::MatrixXd C = RandomMatrix(2, n, rng);
  C.rightCols(h).setZero();
  const Eigen::MatrixXd T = testing::RandomOrthogonal(n, rng);
  const SubspaceIterationResult V = UnobservableSubspace(T.transpose() * A * T, C * T);
  ASSERT_EQ(V.dimension(), h);
  EXPECT_LT(SubspaceDistance(T * V.basis, Eigen::MatrixXd::Identity(n, n).rightCols(h)), 1e-9);
  // A generic pair is observable.
  EXPECT_EQ(UnobservableSubspace(RandomMatrix(n, n, rng), RandomMatrix(1, n, rng)).dimension(), 0);
  // No output at all: everything is unobservable.
  EXPECT_EQ(UnobservableSubspace(A, Eigen::MatrixXd(0, n)).dimension(), n);
}

// Platoon, DESIGN §3.3 (continuous): for follower channel j, W* = span{e_i : i ≥ 1, i ≠ j} and
// S* = W* ⊕ span{1}.
TEST(SubspaceAlgorithms, PlatoonFollowerChannelMatchesDesign) {
  for (int n : {3, 6, 10}) {
    const model::MonitorModel m = testing::Platoon(n, true, 3);
    for (int j = 1; j < n; ++j) {
      Eigen::MatrixXd Gamma(n, n - 2);
      for (int i = 1, c = 0; i < n; ++i) {
        if (i != j) Gamma.col(c++) = Eigen::VectorXd::Unit(n, i);
      }
      const SubspaceIterationResult W = ConditionedInvariant(m.A, m.C, Gamma);
      EXPECT_LT(SubspaceDistance(W.basis, Orth(Gamma)), 1e-12);
      const SubspaceIterationResult S = UnobservabilitySubspace(m.A, m.C, W.basis);
      const Eigen::MatrixXd expected =
          Orth((Eigen::MatrixXd(n, n - 1) << Gamma, Eigen::VectorXd::Ones(n)).finished());
      EXPECT_LT(SubspaceDistance(S.basis, expected), 1e-12) << "n=" << n << " j=" << j;
    }
  }
}

TEST(SubspaceAlgorithms, RejectsMismatchedSizes) {
  EXPECT_THROW(ConditionedInvariant(Eigen::MatrixXd::Identity(3, 3), Eigen::MatrixXd::Ones(1, 2),
                                    Eigen::MatrixXd::Ones(3, 1)),
               InvalidArgument);
  EXPECT_THROW(UnobservabilitySubspace(Eigen::MatrixXd::Identity(3, 3), Eigen::MatrixXd::Ones(1, 3),
                                       Eigen::MatrixXd::Ones(2, 1)),
               InvalidArgument);
}

}  // namespace
}  // namespace fdi::geometric
