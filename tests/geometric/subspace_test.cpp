#include "fdi/geometric/subspace.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fdi/common/error.hpp"
#include "test_support.hpp"

namespace fdi::geometric {
namespace {

using testing::RandomMatrix;

// ‖(I − VVᵀ) X‖ / ‖X‖: how far Im X sticks out of Im V.
double OutsideFraction(const Eigen::MatrixXd& V, const Eigen::MatrixXd& X) {
  const Eigen::MatrixXd P = X - V * (V.transpose() * X);
  return P.norm() / std::max(1e-300, X.norm());
}

// A rank-r n×m matrix with singular values spread over [1, 10].
Eigen::MatrixXd RankDeficient(int n, int m, int r, std::mt19937& rng) {
  return RandomMatrix(n, r, rng) * RandomMatrix(r, m, rng);
}

TEST(Subspace, OrthAndNullOfRandomRankDeficientMatrices) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 3 + trial % 7, m = 2 + (trial * 3) % 9;
    const int r = 1 + trial % std::min(n, m);
    const Eigen::MatrixXd X = RankDeficient(n, m, r, rng);
    RankDecision d;
    const Eigen::MatrixXd U = Orth(X, {}, &d);
    EXPECT_EQ(U.cols(), r);
    EXPECT_EQ(d.rank, r);
    EXPECT_TRUE(IsOrthonormal(U));
    EXPECT_LT(OutsideFraction(U, X), 1e-12);
    EXPECT_GT(d.Gap(), 1e6);  // a clear-cut decision

    const Eigen::MatrixXd N = Null(X, {}, &d);
    EXPECT_EQ(N.cols(), m - r);
    EXPECT_TRUE(IsOrthonormal(N));
    if (N.cols() > 0) {
      EXPECT_LT((X * N).norm(), 1e-12 * X.norm());
    }
    // Wide case takes the other code path.
    const Eigen::MatrixXd Nt = Null(X.transpose());
    EXPECT_EQ(Nt.cols(), n - r);
    if (Nt.cols() > 0) {
      EXPECT_LT((X.transpose() * Nt).norm(), 1e-12 * X.norm());
    }
  }
}

TEST(Subspace, ToleranceDecidesTheRankAndIsReported) {
  const Eigen::MatrixXd X = Eigen::Vector3d(1.0, 1e-6, 0.0).asDiagonal();
  RankDecision d;
  EXPECT_EQ(Orth(X, {1e-9}, &d).cols(), 2);
  EXPECT_DOUBLE_EQ(d.smallest_kept, 1e-6);
  EXPECT_EQ(Orth(X, {1e-5}, &d).cols(), 1);
  EXPECT_DOUBLE_EQ(d.largest_dropped, 1e-6);
  EXPECT_NEAR(d.Gap(), 1e6, 1.0);
  EXPECT_DOUBLE_EQ(d.threshold, 1e-5);
  EXPECT_EQ(Null(X, {1e-5}).cols(), 2);
}

TEST(Subspace, ScaleOfTheRankDecisionIsTheLargestSingularValue) {
  // threshold = 1e-9 · σ_1 = 1e-3: σ_2 = 1e-4 is dropped, σ_2 = 1e-2 is kept.
  const Eigen::MatrixXd X = Eigen::Vector2d(1e6, 1e-4).asDiagonal();
  EXPECT_EQ(Orth(X, {1e-9}).cols(), 1);
  const Eigen::MatrixXd Y = Eigen::Vector2d(1e6, 1e-2).asDiagonal();
  EXPECT_EQ(Orth(Y, {1e-9}).cols(), 2);
}

TEST(Subspace, SumContainsBothAndHasTheRightDimension) {
  std::mt19937 rng(5);
  const int n = 9;
  const Eigen::MatrixXd shared = RandomMatrix(n, 2, rng);
  const Eigen::MatrixXd V =
      Orth(Eigen::MatrixXd((Eigen::MatrixXd(n, 4) << shared, RandomMatrix(n, 2, rng)).finished()));
  const Eigen::MatrixXd Y =
      (Eigen::MatrixXd(n, 4) << shared * RandomMatrix(2, 2, rng), RandomMatrix(n, 2, rng))
          .finished();
  const Eigen::MatrixXd S = Sum(V, Y);
  EXPECT_EQ(S.cols(), 6);
  EXPECT_TRUE(IsOrthonormal(S, 1e-10));
  EXPECT_LT(OutsideFraction(S, V), 1e-12);
  EXPECT_LT(OutsideFraction(S, Y), 1e-12);
  EXPECT_TRUE(S.leftCols(4).isApprox(V));
}

TEST(Subspace, IntersectionOfRandomSubspacesWithAKnownCommonPart) {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 8 + trial, k = 1 + trial % 3;
    const Eigen::MatrixXd X = RandomMatrix(n, k, rng);
    const Eigen::MatrixXd V =
        Orth((Eigen::MatrixXd(n, k + 3) << X, RandomMatrix(n, 3, rng)).finished());
    const Eigen::MatrixXd W =
        Orth((Eigen::MatrixXd(n, k + 2) << RandomMatrix(n, 2, rng), X).finished());
    RankDecision d;
    const Eigen::MatrixXd I = Intersection(V, W, {}, &d);
    ASSERT_EQ(I.cols(), k) << "trial " << trial;
    EXPECT_LT(SubspaceDistance(I, Orth(X)), 1e-10);
    EXPECT_TRUE(IsOrthonormal(I, 1e-10));
    EXPECT_EQ(Intersection(W, V).cols(), k);  // symmetric
  }
}

TEST(Subspace, IntersectionResolvesSmallAnglesBySines) {
  // Two lines at angle 1e-7: cosines could not tell them apart (1 − 5e-15), sines can.
  const double theta = 1e-7;
  const Eigen::MatrixXd a = Eigen::Vector3d(1, 0, 0);
  const Eigen::MatrixXd b = Eigen::Vector3d(std::cos(theta), std::sin(theta), 0);
  RankDecision d;
  EXPECT_EQ(Intersection(a, b, {1e-9}, &d).cols(), 0);
  EXPECT_NEAR(d.smallest_kept, theta, 1e-15);
  EXPECT_EQ(Intersection(a, b, {1e-6}).cols(), 1);
  EXPECT_NEAR(PrincipalAngles(a, b)(0), theta, 1e-15);
}

TEST(Subspace, PreimageUnderASingularMap) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 6 + trial % 4, r = 3, z = 2;
    const Eigen::MatrixXd A = RankDeficient(n, n, r, rng);  // kernel of dimension n − r
    const Eigen::MatrixXd Z = Orth(RandomMatrix(n, z, rng));
    const Eigen::MatrixXd P = Preimage(A, Z);
    // A P ⊆ Z, Ker A ⊆ P, and dim P = dim Ker A + dim(Z ∩ Im A) (= n − r + 0 generically).
    // (A P is ~0 here, so its distance to Z is measured against ‖A‖.)
    const Eigen::MatrixXd AP = A * P;
    EXPECT_LT((AP - Z * (Z.transpose() * AP)).norm(), 1e-12 * A.norm());
    EXPECT_LT(OutsideFraction(P, Null(A)), 1e-12);
    EXPECT_EQ(P.cols(), n - r + Intersection(Z, Orth(A)).cols());
    // With Z ⊆ Im A the preimage grows by dim Z.
    const Eigen::MatrixXd Z2 = Orth(A * RandomMatrix(n, z, rng));
    const Eigen::MatrixXd P2 = Preimage(A, Z2);
    EXPECT_EQ(P2.cols(), n - r + z);
    EXPECT_LT(OutsideFraction(Z2, A * P2), 1e-12);
  }
  // Z = Rⁿ: everything; A = 0: everything.
  EXPECT_EQ(Preimage(Eigen::MatrixXd::Zero(4, 4), Eigen::MatrixXd(4, 0)).cols(), 4);
  EXPECT_EQ(Preimage(Eigen::MatrixXd::Identity(4, 4), Eigen::MatrixXd(4, 0)).cols(), 0);
}

TEST(Subspace, PrincipalAnglesAreInvariantUnderRotationAndAccurateNearBothEnds) {
  std::mt19937 rng(8);
  const Eigen::MatrixXd R = testing::RandomOrthogonal(5, rng);
  for (double theta : {1e-12, 1e-3, 0.7, M_PI / 2 - 1e-9}) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(5, 1), b = Eigen::MatrixXd::Zero(5, 1);
    a(0, 0) = 1.0;
    b(0, 0) = std::cos(theta);
    b(1, 0) = std::sin(theta);
    const double got = PrincipalAngles(R * a, R * b)(0);
    EXPECT_NEAR(got, theta, 1e-14 + 1e-12 * theta) << theta;
  }
  EXPECT_DOUBLE_EQ(
      SubspaceDistance(Eigen::MatrixXd::Identity(3, 2), Eigen::MatrixXd::Identity(3, 1)), 1.0);
}

TEST(Subspace, ComplementIsOrthogonalAndCompletesTheSpace) {
  std::mt19937 rng(4);
  const Eigen::MatrixXd V = Orth(RandomMatrix(7, 3, rng));
  const Eigen::MatrixXd N = Complement(V);
  EXPECT_EQ(N.cols(), 4);
  EXPECT_LT((V.transpose() * N).norm(), 1e-14);
  EXPECT_TRUE(IsOrthonormal(N));
}

// The complement of the whole space is empty (n×0). It used to make an n×0 matrix and take its
// bottom 0 rows, a block n rows past a null data pointer: undefined behaviour that every
// pipeline of 3 vehicles reached (UBSan: "applying non-zero offset 24 to null pointer",
// found by tests/fuzz/run_csv_fuzzer; run under deploy/test_sanitized.sh it fails without the
// fix).
TEST(Subspace, ComplementOfTheWholeSpaceIsEmpty) {
  std::mt19937 rng(5);
  for (int n : {1, 3, 6}) {
    const Eigen::MatrixXd N = Complement(Orth(RandomMatrix(n, n, rng)));
    EXPECT_EQ(N.rows(), n);
    EXPECT_EQ(N.cols(), 0);
  }
  const Eigen::MatrixXd N = Complement(Eigen::MatrixXd::Identity(3, 3));
  EXPECT_EQ(N.cols(), 0);
}

TEST(Subspace, BadInputIsRejectedWithAMessage) {
  Eigen::MatrixXd X = Eigen::MatrixXd::Identity(2, 2);
  X(0, 1) = std::numeric_limits<double>::quiet_NaN();
  try {
    Orth(X);
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos);
  }
  EXPECT_THROW(Sum(Eigen::MatrixXd::Identity(3, 1), Eigen::MatrixXd::Ones(2, 1)), InvalidArgument);
  EXPECT_THROW(Orth(Eigen::MatrixXd::Identity(2, 2), {0.0}), InvalidArgument);
  EXPECT_THROW(Preimage(Eigen::MatrixXd::Identity(2, 3), Eigen::MatrixXd::Identity(2, 1)),
               InvalidArgument);
}

}  // namespace
}  // namespace fdi::geometric
