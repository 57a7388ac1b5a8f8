// Fault-free closed loop (DESIGN §3.1): from a disturbed start every spacing settles to
// d* = t_h v_c + Δd and every speed to v_c.
#include <gtest/gtest.h>

#include <cmath>

#include "test_scenarios.hpp"

namespace fdi::sim {
namespace {

SimulationConfig DisturbedStart(int n, double duration_s) {
  SimulationConfig c = testing::PaperConfig(n, duration_s);
  c.initial_gap_error_m.assign(n - 1, 0.0);
  c.initial_speed_error_m_s.assign(n, 0.0);
  for (int j = 0; j < n - 1; ++j) c.initial_gap_error_m[j] = (j % 2 ? -0.05 : 0.08);
  c.initial_speed_error_m_s[n / 2] = 0.05;
  return c;
}

// The slowest mode of the chain slows down with n (≈ 250 s time constant at n = 50), so the
// run is long enough for the initial 8 cm error to shrink below 2 %.
class PlatoonEquilibrium : public ::testing::TestWithParam<std::pair<int, double>> {};

TEST_P(PlatoonEquilibrium, NoiseFreeSpacingsAndSpeedsConverge) {
  const auto [n, duration_s] = GetParam();
  SimulationConfig c = DisturbedStart(n, duration_s);
  c.noise = NoiseParams{0, 0, 0, 0, 0, 0, 10};
  const double d_star = c.platoon.DesiredGap(c.platoon.cruise_speed_m_s);
  Frame last;
  testing::RunSimulation(c, [&](const Frame& f) {
    if (f.tick + 1 == c.ticks()) last = f;
  });
  for (int j = 0; j < n - 1; ++j)
    EXPECT_NEAR(last.true_gap_m[j], d_star, 1.6e-3) << "spacing " << j;
  for (int i = 0; i < n; ++i) EXPECT_NEAR(last.truth[i].speed_m_s, 0.2, 1e-3) << "vehicle " << i;
}

INSTANTIATE_TEST_SUITE_P(Sizes, PlatoonEquilibrium,
                         ::testing::Values(std::pair{3, 60.0}, std::pair{10, 150.0},
                                           std::pair{50, 1200.0}));

// With the DESIGN §7 noise the time averages still sit at the equilibrium.
class NoisyPlatoonEquilibrium : public ::testing::TestWithParam<int> {};

TEST_P(NoisyPlatoonEquilibrium, AveragesSettleAtEquilibrium) {
  const int n = GetParam();
  const SimulationConfig c = DisturbedStart(n, 90.0);
  const double d_star = c.platoon.DesiredGap(c.platoon.cruise_speed_m_s);

  std::vector<double> gap_mean(n - 1, 0.0), speed_mean(n, 0.0);
  int averaged = 0;
  const std::int64_t average_from = c.ticks() - 1000;  // the last 10 s
  testing::RunSimulation(c, [&](const Frame& f) {
    if (f.tick < average_from) return;
    ++averaged;
    for (int j = 0; j < n - 1; ++j) gap_mean[j] += f.true_gap_m[j];
    for (int i = 0; i < n; ++i) speed_mean[i] += f.truth[i].speed_m_s;
  });
  for (int j = 0; j < n - 1; ++j) {
    EXPECT_NEAR(gap_mean[j] / averaged, d_star, 5e-3) << "spacing " << j;
  }
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(speed_mean[i] / averaged, c.platoon.cruise_speed_m_s, 2e-3) << "vehicle " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, NoisyPlatoonEquilibrium, ::testing::Values(3, 10));

// Without noise the equilibrium is exact: a platoon started there stays there.
TEST(PlatoonEquilibrium, NoiseFreeEquilibriumIsAFixedPoint) {
  SimulationConfig c = testing::PaperConfig(4, 5.0);
  c.noise = NoiseParams{0, 0, 0, 0, 0, 0, 10};
  const double d_star = c.platoon.DesiredGap(c.platoon.cruise_speed_m_s);
  testing::RunSimulation(c, [&](const Frame& f) {
    for (double g : f.true_gap_m) ASSERT_NEAR(g, d_star, 1e-12);
    for (const VehicleTruth& t : f.truth) ASSERT_NEAR(t.speed_m_s, 0.2, 1e-12);
  });
}

}  // namespace
}  // namespace fdi::sim
