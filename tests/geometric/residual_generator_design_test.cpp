#include "fdi/geometric/residual_generator_design.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fdi/common/error.hpp"
#include "fdi/geometric/bank_analysis.hpp"
#include "fdi/geometric/monitor_bank.hpp"
#include "fdi/geometric/subspace.hpp"
#include "test_support.hpp"

namespace fdi::geometric {
namespace {

using testing::Platoon;

ResidualDesignOptions Options(bool discrete) {
  ResidualDesignOptions o;
  o.period_s = discrete ? 0.01 : 0.0;
  o.poles = {-2.0};
  return o;
}

// DESIGN §4 reference values: n = 3, k = 1, T = 0.01 s, λ = −2 s⁻¹, channel 1 (vehicle 1).
TEST(ResidualGeneratorDesign, MatchesDesignReferenceValuesForThreeVehicles) {
  const ResidualBankDesign d = DesignMonitorBank(Platoon(3, false), ChannelSet::kFollowers);
  ASSERT_EQ(d.channels.size(), 2u);
  const ChannelDesign& ch = d.channels[0];
  ASSERT_EQ(ch.status, ChannelStatus::kOk) << ch.reason;
  EXPECT_EQ(ch.name, "r1");
  ASSERT_EQ(ch.Q.rows(), 1);
  // Q and H are defined up to sign; M and c follow the signs of Q and H.
  const double sq = ch.Q(0, 1) > 0 ? 1.0 : -1.0;
  EXPECT_NEAR(sq * ch.Q(0, 0), -0.70534, 1e-5);
  EXPECT_NEAR(sq * ch.Q(0, 1), 0.70886, 1e-5);
  EXPECT_NEAR(sq * ch.Q(0, 2), -0.00351, 1e-5);
  ASSERT_EQ(ch.H.rows(), 1);
  const double sh = ch.H(0, 0) < 0 ? 1.0 : -1.0;
  EXPECT_NEAR(sh * ch.H(0, 0), -0.99999, 1e-5);
  EXPECT_NEAR(sh * ch.H(0, 1), 0.00498, 1e-5);
  EXPECT_NEAR(sq * sh * ch.M(0, 0), 1.41773, 1e-5);
  EXPECT_NEAR(ch.F(0, 0), 0.980199, 1e-6);
  EXPECT_NEAR(sh * ch.c(0), -2.00004, 1e-5);
  const BankAnalysis a = AnalyzeBank(d);
  EXPECT_NEAR(a.dc_gain(0, 0), -1.0, 1e-9);
  EXPECT_NEAR(a.dc_gain(0, 1), 1.0, 1e-9);
  EXPECT_NEAR(a.dc_gain(0, 2), 0.0, 1e-9);
  EXPECT_NEAR(a.dc_gain(1, 0), -1.0, 1e-9);
  EXPECT_NEAR(a.dc_gain(1, 1), 0.0, 1e-9);
  EXPECT_NEAR(a.dc_gain(1, 2), 1.0, 1e-9);
}

}  // namespace
}  // namespace fdi::geometric
