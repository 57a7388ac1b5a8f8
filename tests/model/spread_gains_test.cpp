#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "fdi/common/error.hpp"
#include "fdi/model/platoon_params.hpp"

namespace fdi::model {
namespace {

TEST(SpreadGains, ZeroLeavesTheGainsAsTheyAre) {
  PlatoonParams p = PlatoonParams::Uniform(5);
  p.gains = {1.0, 0.8, 1.2, 1.0, 0.9};
  const std::vector<double> before = p.gains;
  SpreadGains(0.0, 42, &p);
  EXPECT_EQ(p.gains, before);
}

TEST(SpreadGains, EachGainWithinTheSpreadDeterministicPerSeed) {
  const PlatoonParams base = PlatoonParams::Uniform(20);
  PlatoonParams a = base, b = base, c = base;
  SpreadGains(0.3, 7, &a);
  SpreadGains(0.3, 7, &b);
  SpreadGains(0.3, 8, &c);
  EXPECT_EQ(a.gains, b.gains);  // the same seed, the same platoon
  EXPECT_NE(a.gains, c.gains);
  std::set<double> distinct(a.gains.begin(), a.gains.end());
  EXPECT_EQ(distinct.size(), a.gains.size());  // unequal gains
  double lo = 2.0, hi = 0.0;
  for (double k : a.gains) {
    EXPECT_GE(k, 0.7);
    EXPECT_LT(k, 1.3);
    lo = std::min(lo, k);
    hi = std::max(hi, k);
  }
  // 20 draws over [0.7, 1.3): they use most of it.
  EXPECT_LT(lo, 0.85);
  EXPECT_GT(hi, 1.15);
  EXPECT_NO_THROW(a.Validate());
}

TEST(SpreadGains, RefusesASpreadThatCouldMakeAGainNonPositive) {
  PlatoonParams p = PlatoonParams::Uniform(3);
  for (double bad : {1.0, -0.1, std::nan(""), 2.5}) {
    EXPECT_THROW(SpreadGains(bad, 1, &p), InvalidArgument) << bad;
  }
}

}  // namespace
}  // namespace fdi::model
