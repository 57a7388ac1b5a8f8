#include "fdi/geometric/pole_placement.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "fdi/common/error.hpp"
#include "test_support.hpp"

namespace fdi::geometric {
namespace {

using Complex = std::complex<double>;
using testing::RandomMatrix;

// Independent check: the eigenvalues of the closed loop, matched to the asked ones.
double MaxPoleError(const Eigen::MatrixXd& closed, std::vector<Complex> asked) {
  Eigen::EigenSolver<Eigen::MatrixXd> eig(closed, false);
  std::vector<Complex> got(eig.eigenvalues().data(), eig.eigenvalues().data() + closed.rows());
  double worst = 0.0;
  for (const Complex& p : asked) {
    auto it = std::min_element(got.begin(), got.end(), [&](Complex a, Complex b) {
      return std::abs(a - p) < std::abs(b - p);
    });
    worst = std::max(worst, std::abs(*it - p) / std::max(1.0, std::abs(p)));
    got.erase(it);
  }
  return worst;
}

class RandomPairs : public ::testing::TestWithParam<unsigned> {};

TEST_P(RandomPairs, SingleAndMultiInputRealAndComplexPoles) {
  std::mt19937 rng(GetParam());
  const int n = 2 + GetParam() % 6, m = 1 + GetParam() % 3;
  const Eigen::MatrixXd A = RandomMatrix(n, n, rng);
  const Eigen::MatrixXd B = RandomMatrix(n, m, rng);
  std::vector<Complex> poles;
  for (int i = 0; i < n; ++i) {
    if (i + 1 < n && i % 3 == 0) {
      poles.push_back({-1.0 - i, 0.5 + i});
      poles.push_back({-1.0 - i, -0.5 - i});
      ++i;
    } else {
      poles.push_back(-0.5 - 0.7 * i);
    }
  }
  const PolePlacementResult r = PlaceStateFeedbackPoles(A, B, poles);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.gain.rows(), m);
  ASSERT_EQ(r.gain.cols(), n);
  const double err = MaxPoleError(A + B * r.gain, poles);
  EXPECT_LT(err, 1e-8);
  EXPECT_NEAR(r.max_pole_error, err, 1e-9);
  EXPECT_GE(r.eigenvector_condition, 1.0);
  EXPECT_TRUE(std::isfinite(r.eigenvector_condition));
  EXPECT_EQ(r.controllable_dimension, n);

  // Observer form: eig(A + D C).
  const Eigen::MatrixXd C = RandomMatrix(m, n, rng);
  const PolePlacementResult o = PlaceObserverPoles(A, C, poles);
  ASSERT_TRUE(o.ok()) << o.message;
  ASSERT_EQ(o.gain.rows(), n);
  ASSERT_EQ(o.gain.cols(), m);
  EXPECT_LT(MaxPoleError(A + o.gain * C, poles), 1e-8);
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomPairs, ::testing::Range(1u, 25u));

TEST(PolePlacement, RepeatedPoleWithEnoughInputsIsDiagonalisable) {
  std::mt19937 rng(3);
  const Eigen::MatrixXd A = RandomMatrix(3, 3, rng);
  const Eigen::MatrixXd B = RandomMatrix(3, 3, rng);
  const PolePlacementResult r = PlaceStateFeedbackPoles(A, B, {-1.0, -1.0, -1.0});
  ASSERT_TRUE(r.ok()) << r.message;
  // A + BK = −I up to rounding: every eigenvector basis works.
  EXPECT_LT((A + B * r.gain + Eigen::MatrixXd::Identity(3, 3)).norm(), 1e-9);
}

TEST(PolePlacement, RepeatedPoleWithOneInputIsAJordanChain) {
  std::mt19937 rng(4);
  const Eigen::MatrixXd A = RandomMatrix(2, 2, rng);
  const Eigen::MatrixXd B = RandomMatrix(2, 1, rng);
  const PolePlacementResult r = PlaceStateFeedbackPoles(A, B, {-2.0, -2.0});
  ASSERT_TRUE(r.ok()) << r.message;
  // (A + BK + 2I)² = 0 is the exact statement for a double pole.
  const Eigen::MatrixXd N = A + B * r.gain + 2.0 * Eigen::MatrixXd::Identity(2, 2);
  EXPECT_LT((N * N).norm(), 1e-9 * std::max(1.0, N.norm()));
}

TEST(PolePlacement, OpenLoopPoleEqualToAnAskedOne) {
  // The Sylvester equation is singular for the first try; the shifted retry places anyway.
  const Eigen::MatrixXd A = Eigen::Vector2d(-1.0, -2.0).asDiagonal();
  const Eigen::MatrixXd B = Eigen::Vector2d(1.0, 1.0);
  const PolePlacementResult r = PlaceStateFeedbackPoles(A, B, {-1.0, -3.0});
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(MaxPoleError(A + B * r.gain, {-1.0, -3.0}), 1e-8);
}

TEST(PolePlacement, UncontrollablePairIsReportedNotThrown) {
  const Eigen::MatrixXd A = Eigen::Vector2d(-1.0, 1.0).asDiagonal();
  const Eigen::MatrixXd B = Eigen::Vector2d(1.0, 0.0);
  const PolePlacementResult r = PlaceStateFeedbackPoles(A, B, {-1.0, -2.0});
  EXPECT_EQ(r.status, PolePlacementStatus::kUncontrollable);
  EXPECT_EQ(r.controllable_dimension, 1);
  EXPECT_NE(r.message.find("not controllable"), std::string::npos) << r.message;
  const PolePlacementResult o = PlaceObserverPoles(A, Eigen::RowVector2d(1.0, 0.0), {-1.0, -2.0});
  EXPECT_EQ(o.status, PolePlacementStatus::kUncontrollable);
  EXPECT_NE(o.message.find("not observable"), std::string::npos) << o.message;
}

TEST(PolePlacement, DeterministicForAGivenSeed) {
  std::mt19937 rng(6);
  const Eigen::MatrixXd A = RandomMatrix(4, 4, rng), B = RandomMatrix(4, 2, rng);
  const std::vector<Complex> poles{-1.0, -2.0, -3.0, -4.0};
  EXPECT_TRUE(PlaceStateFeedbackPoles(A, B, poles)
                  .gain.isApprox(PlaceStateFeedbackPoles(A, B, poles).gain));
}

TEST(PolePlacement, RejectsBadPoleSets) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2), B = Eigen::MatrixXd::Identity(2, 1);
  try {
    PlaceStateFeedbackPoles(A, B, {{-1.0, 1.0}, {-1.0, 2.0}});
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("closed under conjugation"), std::string::npos);
  }
  EXPECT_THROW(PlaceStateFeedbackPoles(A, B, {-1.0}), InvalidArgument);
  EXPECT_THROW(PlaceStateFeedbackPoles(A, B, {-1.0, std::nan("")}), InvalidArgument);
}

}  // namespace
}  // namespace fdi::geometric
