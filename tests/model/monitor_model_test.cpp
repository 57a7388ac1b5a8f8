#include "fdi/model/monitor_model.hpp"

#include <gtest/gtest.h>

#include <random>

#include "fdi/common/error.hpp"

namespace fdi::model {
namespace {

PlatoonParams RandomGains(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> gain(0.3, 3.0), length(0.1, 0.6);
  PlatoonParams p = PlatoonParams::Uniform(n);
  for (int i = 0; i < n; ++i) {
    p.gains[i] = gain(rng);
    p.length_m[i] = length(rng);
  }
  return p;
}

class MonitorModelIdentities : public ::testing::TestWithParam<int> {};

// DESIGN §3.2: A·1 = 0 and C·1 = 0 (absolute position unobservable), kᵀG = 0.
TEST_P(MonitorModelIdentities, HoldForRandomGains) {
  const int n = GetParam();
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const MonitorModel m = BuildMonitorModel(RandomGains(n, seed));
    const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n);
    EXPECT_LT((m.A * ones).norm(), 1e-12 * m.A.norm());
    EXPECT_LT((m.C * ones).norm(), 1e-15);
    EXPECT_LT((m.gains.transpose() * m.G).norm(), 1e-12 * m.gains.norm());
    ASSERT_EQ(m.A.rows(), n);
    ASSERT_EQ(m.C.rows(), n - 1);
    EXPECT_TRUE(m.A.isApprox(m.G * m.C));
    EXPECT_TRUE(m.B.isApprox(Eigen::MatrixXd((-m.gains.cwiseInverse()).asDiagonal())));
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, MonitorModelIdentities, ::testing::Values(2, 3, 6, 20));

TEST(MonitorModel, LastRowMatchesDesignAndPaperVariantDiffers) {
  PlatoonParams p = PlatoonParams::Uniform(3);
  p.gains = {1.0, 2.0, 0.5};
  const MonitorModel corrected = BuildMonitorModel(p);
  const MonitorModel paper = BuildMonitorModel(p, ModelVariant::kPaper);
  const double m1 = 2.0 / 0.5;
  EXPECT_DOUBLE_EQ(corrected.A(2, 1), m1);
  EXPECT_DOUBLE_EQ(corrected.A(2, 2), -m1);
  EXPECT_DOUBLE_EQ(paper.A(2, 2), -1.0 - m1);
  EXPECT_GT((paper.A * Eigen::VectorXd::Ones(3)).norm(), 0.5);
}

TEST(MonitorModel, ExogenousMatchesDefinition) {
  const PlatoonParams p = RandomGains(5, 9);
  const MonitorModel m = BuildMonitorModel(p);
  const double v_ref = 0.2, d_star = p.DesiredGap(v_ref);
  Eigen::VectorXd lengths(4);
  for (int j = 0; j < 4; ++j) lengths(j) = p.length_m[j + 1];
  const Eigen::VectorXd expected =
      -m.G * (lengths + Eigen::VectorXd::Constant(4, d_star)) + Eigen::VectorXd::Constant(5, v_ref);
  EXPECT_TRUE(m.Exogenous(v_ref, d_star).isApprox(expected, 1e-14));
}

// Fault-free equilibrium: P with spacings d* moving at v_ref satisfies Ṗ = v_ref·1.
TEST(MonitorModel, EquilibriumIsAFixedPointOfTheIdentity) {
  const PlatoonParams p = RandomGains(6, 3);
  const MonitorModel m = BuildMonitorModel(p);
  const double v_ref = 0.3, d_star = p.DesiredGap(v_ref);
  Eigen::VectorXd P(6);
  P(0) = 10.0;
  for (int i = 1; i < 6; ++i) P(i) = P(i - 1) - d_star - p.length_m[i];
  const Eigen::VectorXd z = m.C * P + m.c_z;
  EXPECT_TRUE(z.isApprox(Eigen::VectorXd::Constant(5, d_star), 1e-12));
  const Eigen::VectorXd Pdot = m.A * P + m.Exogenous(v_ref, d_star);
  EXPECT_TRUE(Pdot.isApprox(Eigen::VectorXd::Constant(6, v_ref), 1e-12));
}

TEST(MonitorModel, SteadyStateSatisfiesTheIdentity) {
  const PlatoonParams p = RandomGains(4, 11);
  const MonitorModel m = BuildMonitorModel(p);
  Eigen::VectorXd f(4);
  f << 0.0, -0.03, 0.0, 0.01;
  const SteadyState s = SteadyStateUnderFaults(m, f);
  // G δ + f = Δv·1 must hold exactly (the identity with Ṗ = (v_ref + Δv)·1).
  const Eigen::VectorXd lhs = m.G * s.gap_offset_m + f;
  EXPECT_TRUE(lhs.isApprox(Eigen::VectorXd::Constant(4, s.speed_offset_m_s), 1e-12));
  EXPECT_NEAR(s.speed_offset_m_s, m.gains.dot(f) / m.gains.sum(), 1e-15);
}

TEST(PlatoonParams, ValidationNamesTheField) {
  PlatoonParams p = PlatoonParams::Uniform(3);
  p.gains[2] = -1.0;
  try {
    p.Validate();
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "platoon.gains[2] must be positive and finite (got -1)");
  }
  p = PlatoonParams::Uniform(3);
  p.length_m.pop_back();
  EXPECT_THROW(p.Validate(), InvalidArgument);
  p = PlatoonParams::Uniform(3);
  p.origin.lat_deg = 95;
  EXPECT_THROW(p.Validate(), InvalidArgument);
  EXPECT_THROW(PlatoonParams::Uniform(1), InvalidArgument);
}

}  // namespace
}  // namespace fdi::model
