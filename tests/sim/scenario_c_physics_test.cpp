// Scenario C's physics (DESIGN §3.2, §7). A front-IR bias b on follower i is a constant fault
// f_i = m_{i−1} b of the control-law identity; a right-encoder gain g on a straight road makes
// v̂ = (1 + g)/2 · v, a fault f = −(v̂ − v) = (1 − g)/2 · v_s that depends on the settled speed.
// In steady state Ṗ = v_s·1 and O = 0, so kᵀG = 0 gives Δv = kᵀf/Σk and G δ = Δv·1 − f
// gives the spacing offsets (SteadyStateUnderFaults). The simulation must settle there.
#include <gtest/gtest.h>

#include "fdi/model/monitor_model.hpp"
#include "fdi/scenario/scenario.hpp"
#include "test_scenarios.hpp"

namespace fdi::sim {
namespace {

struct Averages {
  std::vector<double> gaps;
  double speed = 0.0;
};

Averages AverageOver(const std::vector<Frame>& frames, double from_s, double to_s) {
  Averages a;
  a.gaps.assign(frames.front().true_gap_m.size(), 0.0);
  int count = 0;
  for (const Frame& f : frames) {
    if (f.t_s < from_s || f.t_s >= to_s) continue;
    for (size_t j = 0; j < a.gaps.size(); ++j) a.gaps[j] += f.true_gap_m[j];
    a.speed += f.truth[0].speed_m_s;
    ++count;
  }
  for (double& g : a.gaps) g /= count;
  a.speed /= count;
  return a;
}

TEST(ScenarioCPhysics, SpacingsSettleWhereTheMonitorModelSays) {
  const scenario::Scenario sc =
      scenario::LoadScenarioFile(std::string(FDI_SOURCE_DIR) + "/deploy/scenarios/paper_c.yaml");
  const SimulationConfig& c = sc.sim;
  ASSERT_EQ(c.faults.size(), 2u);
  const double b = *c.faults[0].value, g = *c.faults[1].value;
  std::vector<Frame> frames;
  testing::RunSimulation(c, [&](const Frame& f) { frames.push_back(f); });

  const model::MonitorModel m = model::BuildMonitorModel(c.platoon);
  const double v_ref = c.platoon.cruise_speed_m_s, d_star = c.platoon.DesiredGap(v_ref);
  const double m0 = c.platoon.gains[0] / c.platoon.gains[1];

  // Phase 1 (28 s … 53 s): the IR bias alone; averaged once the transient has died (> 45 s).
  Eigen::VectorXd f = Eigen::VectorXd::Zero(3);
  f(1) = m0 * b;
  const model::SteadyState phase1 = model::SteadyStateUnderFaults(m, f);
  const Averages a1 = AverageOver(frames, 45.0, 53.0);
  EXPECT_NEAR(a1.speed, v_ref + phase1.speed_offset_m_s, 1.5e-3);
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(a1.gaps[j], d_star + phase1.gap_offset_m(j), 3e-3) << "spacing " << j;
  }
  // The bias really moved the spacings (by m0·b/3 = 2.7 cm), far beyond the tolerance.
  EXPECT_GT(std::abs(phase1.gap_offset_m(0)), 0.02);

  // Phase 2 (after 53 s): add the encoder fault, whose size depends on the settled speed:
  // iterate v_s = v_ref + Δv(f(v_s)) to its fixed point.
  model::SteadyState phase2 = phase1;
  for (int it = 0; it < 100; ++it) {
    f(2) = 0.5 * (1.0 - g) * (v_ref + phase2.speed_offset_m_s);
    phase2 = model::SteadyStateUnderFaults(m, f);
  }
  const Averages a2 = AverageOver(frames, 80.0, 100.0);
  EXPECT_NEAR(a2.speed, v_ref + phase2.speed_offset_m_s, 1.5e-3);
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(a2.gaps[j], d_star + phase2.gap_offset_m(j), 3e-3) << "spacing " << j;
  }
  EXPECT_GT(std::abs(phase2.gap_offset_m(1) - phase1.gap_offset_m(1)), 0.02);
}

}  // namespace
}  // namespace fdi::sim
