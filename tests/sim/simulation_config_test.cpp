// SimulationConfig's bounds on the period and the run length: a run of any valid
// config is finite and its tick count fits 64 bits.
#include "fdi/sim/simulation_config.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>

#include "fdi/common/error.hpp"

namespace fdi::sim {
namespace {

// The field and the message Validate() refuses `c` with ("" if it passes).
std::string Refusal(const SimulationConfig& c) {
  try {
    c.Validate();
  } catch (const FieldError& e) {
    return e.field() + " " + e.problem();
  }
  return "";
}

TEST(SimulationConfig, PeriodWithinItsDocumentedRange) {
  SimulationConfig c;
  for (double ok : {SimulationConfig::kMinPeriodS, 0.01, SimulationConfig::kMaxPeriodS}) {
    c.period_s = ok;
    c.noise.gps_rate_hz = 1.0;
    EXPECT_EQ(Refusal(c), "") << ok;
  }
  for (double bad : {1e-9, 9.9e-5, 1.01, 0.0, -0.01}) {
    c.period_s = bad;
    const std::string why = Refusal(c);
    EXPECT_EQ(why.rfind("period_s must be", 0), 0u) << bad << ": " << why;
    if (bad > 0.0) {
      EXPECT_NE(why.find("within [0.0001, 1] s"), std::string::npos) << why;
    }
  }
}

TEST(SimulationConfig, AtMostABillionTicks) {
  SimulationConfig c;  // T = 0.01 s
  c.duration_s = 1e7;  // exactly 1e9 ticks
  EXPECT_EQ(Refusal(c), "");
  EXPECT_EQ(c.ticks(), 1000000000);
  for (double bad : {1.0000001e7, 1e17, 1e300}) {
    c.duration_s = bad;
    const std::string why = Refusal(c);
    EXPECT_EQ(why.rfind("duration_s must be at most 1e9 ticks of period_s", 0), 0u) << why;
    EXPECT_NE(why.find("1e+07 s at period_s 0.01"), std::string::npos) << why;
  }
  c.duration_s = 2.0;
  c.period_s = 1e-4;  // 2e4 ticks: the shortest period is fine for a short run
  EXPECT_EQ(Refusal(c), "");
  c.duration_s = 1e6;  // 1e10 ticks of 0.1 ms
  EXPECT_NE(Refusal(c).find("100000 s at period_s 0.0001"), std::string::npos) << Refusal(c);
}

TEST(SimulationConfig, TicksSaturatesInsteadOfOverflowing) {
  SimulationConfig c;
  c.duration_s = 1e300;  // invalid, but ticks() of it is still defined
  EXPECT_EQ(c.ticks(), std::numeric_limits<std::int64_t>::max());
  c.duration_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.ticks(), 0);
  c.duration_s = -5.0;
  EXPECT_EQ(c.ticks(), 0);
  c.duration_s = 100.0;
  EXPECT_EQ(c.ticks(), 10000);
}

}  // namespace
}  // namespace fdi::sim
