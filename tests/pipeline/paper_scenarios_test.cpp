// DESIGN §7 scenarios over 20 seeds each, with the adaptive threshold (and the fixed-threshold
// baseline for scenario A, which must false-alarm: the point of the adaptive threshold).
#include <gtest/gtest.h>

#include "pipeline_runner.hpp"

namespace fdi::testing {
namespace {

constexpr int kSeeds = 20;

TEST(PaperScenarios, AFaultFreeWithDisturbanceRaisesNoAlarm) {
  scenario::Scenario sc = PaperScenario("paper_a");
  int fixed_false_alarm_seeds = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    sc.sim.seed = seed;
    const auto events = RunPipeline(sc.sim, OptionsFor(sc.sim));
    int alarms = 0;
    for (const FdiEvent& e : events)
      alarms += e.type == EventType::kAlarmRaised || e.type == EventType::kDiagnosis;
    EXPECT_EQ(alarms, 0) << "seed " << seed << "\n" << Describe(events);
    const auto fixed =
        SystemAlarms(RunPipeline(sc.sim, OptionsFor(sc.sim, decision::DetectorKind::kFixed)));
    if (!fixed.empty() && fixed.front().t_s > 66.0 && fixed.front().t_s < 76.0)
      ++fixed_false_alarm_seeds;
  }
  // DESIGN §7: a fixed threshold θ alone false-alarms at ≈ 70 s (the speed dip) in 20/20 seeds.
  EXPECT_EQ(fixed_false_alarm_seeds, kSeeds);
}

TEST(PaperScenarios, BOneIrBiasIsIsolatedToVehicle1IrFront) {
  scenario::Scenario sc = PaperScenario("paper_b");
  for (int seed = 1; seed <= kSeeds; ++seed) {
    sc.sim.seed = seed;
    const auto events = RunPipeline(sc.sim, OptionsFor(sc.sim));
    const auto alarms = SystemAlarms(events);
    ASSERT_EQ(alarms.size(), 1u) << "seed " << seed << "\n" << Describe(events);
    EXPECT_EQ(alarms[0].residual, "r1");  // r_2 silent
    EXPECT_GT(alarms[0].t_s, 40.0);
    EXPECT_LT(alarms[0].t_s, 41.5);  // DESIGN §7: ≈ 0.7 s after onset
    const auto d = Diagnoses(events);
    ASSERT_EQ(d.size(), 1u) << Describe(events);
    EXPECT_EQ(d[0].vehicle, 1);
    EXPECT_EQ(d[0].component, "ir_front");
    EXPECT_EQ(d[0].spacing, 0);
  }
}

TEST(PaperScenarios, CTwoFaultsAreIsolatedInTurnWithin2Seconds) {
  scenario::Scenario sc = PaperScenario("paper_c");
  for (int seed = 1; seed <= kSeeds; ++seed) {
    sc.sim.seed = seed;
    const auto events = RunPipeline(sc.sim, OptionsFor(sc.sim));
    const auto d = Diagnoses(events);
    ASSERT_EQ(d.size(), 2u) << "seed " << seed << "\n" << Describe(events);
    EXPECT_EQ(d[0].vehicle, 1);
    EXPECT_EQ(d[0].component, "ir_front");
    EXPECT_GE(d[0].t_s, 28.0);
    EXPECT_LE(d[0].t_s, 30.0);
    EXPECT_EQ(d[1].vehicle, 2);
    EXPECT_EQ(d[1].component, "encoder_right");
    EXPECT_EQ(d[1].residual, "r2");
    EXPECT_GE(d[1].t_s, 53.0);
    EXPECT_LE(d[1].t_s, 55.0);
  }
}

}  // namespace
}  // namespace fdi::testing
