#include "fdi/geometric/bank_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fdi/common/error.hpp"
#include "fdi/geometric/monitor_bank.hpp"
#include "test_support.hpp"

namespace fdi::geometric {
namespace {

using testing::Platoon;

// Definition 1 for the follower bank: Ω_0 = every residual (the leader), Ω_i = {r_i}; all
// distinct, so every single vehicle fault is isolable for n ≥ 3.
TEST(BankAnalysis, FollowerBankSignature) {
  for (int n : {3, 6, 12}) {
    for (bool discrete : {false, true}) {
      ResidualDesignOptions o;
      o.period_s = discrete ? 0.01 : 0.0;
      const ResidualBankDesign d = DesignMonitorBank(Platoon(n, true), ChannelSet::kFollowers, o);
      const BankAnalysis a = AnalyzeBank(d);
      ASSERT_EQ(a.signature.rows(), n - 1);
      ASSERT_EQ(a.signature.cols(), n);
      ASSERT_EQ(static_cast<int>(a.omega[0].size()), n - 1);
      for (int i = 1; i < n; ++i) {
        ASSERT_EQ(a.omega[i].size(), 1u) << "vehicle " << i;
        EXPECT_EQ(a.omega[i][0], i - 1);
      }
      for (int i = 0; i < n; ++i) EXPECT_EQ(a.isolability[i], FaultIsolability::kIsolable);
      // Markov parameters agree with the signature and have the quotient's dimension.
      for (int j = 0; j < n - 1; ++j) {
        ASSERT_EQ(a.markov[j].rows(), d.channels[j].quotient_dimension());
        for (int i = 0; i < n; ++i) {
          EXPECT_EQ(a.signature(j, i) == 1, a.markov[j].col(i).cwiseAbs().maxCoeff() > 1e-6);
        }
      }
    }
  }
}

TEST(BankAnalysis, TwoVehiclesLeaderAndFollowerAreDetectableOnly) {
  const BankAnalysis a = AnalyzeBank(DesignMonitorBank(Platoon(2, false)));
  EXPECT_EQ(a.isolability[0], FaultIsolability::kDetectableOnly);
  EXPECT_EQ(a.isolability[1], FaultIsolability::kDetectableOnly);
  EXPECT_NE(a.Summary().find("fault 0: detectable_only"), std::string::npos) << a.Summary();
}

TEST(BankAnalysis, InfeasibleChannelsGiveNaNRowsAndInvisibleFaults) {
  const ResidualBankDesign d = DesignMonitorBank(Platoon(4, false), ChannelSet::kAllVehicles);
  const BankAnalysis a = AnalyzeBank(d);
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) {
      EXPECT_TRUE(std::isnan(a.dc_gain(j, i)));
      EXPECT_EQ(a.signature(j, i), -1);
    }
  }
  for (auto iso : a.isolability) EXPECT_EQ(iso, FaultIsolability::kInvisible);
}

// The DC gain predicted by the analysis is the steady state of the discrete filter: iterate the
// error recursion ε⁺ = F ε − QΨ d and compare.
TEST(BankAnalysis, DcGainIsTheSteadyStateOfTheErrorRecursion) {
  const model::MonitorModel m = Platoon(5, true);
  const ResidualBankDesign d = DesignMonitorBank(m);
  const BankAnalysis a = AnalyzeBank(d);
  for (size_t j = 0; j < d.channels.size(); ++j) {
    const ChannelDesign& ch = d.channels[j];
    for (int i = 0; i < 5; ++i) {
      Eigen::VectorXd eps = Eigen::VectorXd::Zero(ch.quotient_dimension());
      const Eigen::VectorXd drive = ch.Q * d.exogenous_matrix.col(i);
      for (int k = 0; k < 5000; ++k) eps = ch.F * eps - drive;
      EXPECT_NEAR(ch.c.dot(ch.M * eps), a.dc_gain(j, i), 1e-6);
    }
  }
}

TEST(BankAnalysis, RejectsDirectionsOfTheWrongSize) {
  const ResidualBankDesign d = DesignMonitorBank(Platoon(3, false));
  EXPECT_THROW(AnalyzeBank(d, Eigen::MatrixXd::Identity(2, 2)), InvalidArgument);
  BankAnalysisOptions o;
  o.structural_tolerance = 0.0;
  EXPECT_THROW(AnalyzeBank(d, o), InvalidArgument);
}

}  // namespace
}  // namespace fdi::geometric
