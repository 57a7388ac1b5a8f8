#include "fdi/sim/longitudinal_dynamics.hpp"

#include <gtest/gtest.h>

#include "fdi/common/error.hpp"

namespace fdi::sim {
namespace {

// The ZOH integrator is exact for a held command: after many substeps it must agree with the
// closed-form solution of eq. 14 to rounding.
TEST(LongitudinalDynamics, MatchesAnalyticSolutionUnderHeldCommand) {
  for (double tau : {0.05, 0.2, 1.0}) {
    for (double u : {-0.7, 0.0, 0.35}) {
      const LongitudinalDynamics dyn(tau, 1e-3);
      LongitudinalState s{1.5, 0.2, -0.1};
      const LongitudinalState initial = s;
      for (int k = 1; k <= 5000; ++k) {
        dyn.Advance(u, &s);
        if (k % 1000 == 0) {
          const LongitudinalState exact = AnalyticLongitudinalSolution(initial, u, tau, k * 1e-3);
          EXPECT_NEAR(s.position_m, exact.position_m, 1e-11) << "tau " << tau << " k " << k;
          EXPECT_NEAR(s.speed_m_s, exact.speed_m_s, 1e-12);
          EXPECT_NEAR(s.accel_m_s2, exact.accel_m_s2, 1e-12);
        }
      }
    }
  }
}

TEST(LongitudinalDynamics, OneLongStepEqualsManySubsteps) {
  const LongitudinalDynamics fine(0.2, 1e-3), coarse(0.2, 1e-2);
  LongitudinalState a{0.0, 0.1, 0.3}, b = a;
  for (int k = 0; k < 10; ++k) fine.Advance(0.5, &a);
  coarse.Advance(0.5, &b);
  EXPECT_NEAR(a.position_m, b.position_m, 1e-15);
  EXPECT_NEAR(a.speed_m_s, b.speed_m_s, 1e-15);
  EXPECT_NEAR(a.accel_m_s2, b.accel_m_s2, 1e-15);
}

TEST(LongitudinalDynamics, RejectsNonPositiveTimeConstantAndStep) {
  EXPECT_THROW(LongitudinalDynamics(0.0, 1e-3), InvalidArgument);
  EXPECT_THROW(LongitudinalDynamics(0.2, -1.0), InvalidArgument);
  EXPECT_THROW(LongitudinalDynamics(std::nan(""), 1e-3), InvalidArgument);
}

}  // namespace
}  // namespace fdi::sim
