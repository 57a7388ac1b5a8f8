// PipelineOptions: a scenario's options carry its platoon, period, fix rate and fdi section;
// the component response bound follows the component filters (R5 decides at DESIGN §7).
#include "fdi/pipeline/pipeline_options.hpp"

#include <gtest/gtest.h>

#include "pipeline_runner.hpp"

namespace fdi::pipeline {
namespace {

TEST(PipelineOptions, AScenarioGivesItsPlatoonPeriodFixRateAndFdiSection) {
  const scenario::Scenario s = scenario::ParseScenario(R"(
name: t
duration_s: 10
period_s: 0.02
seed: 1
platoon: {vehicles: 4}
noise: {gps_rate_hz: 5}
fdi: {epsilon: 0.9, component: {gps_filter_s: 2.0}}
)",
                                                       "t.yaml");
  const PipelineOptions o = OptionsFor(s, decision::DetectorKind::kCusum);
  EXPECT_EQ(o.platoon.vehicles(), 4);
  EXPECT_DOUBLE_EQ(o.period_s, 0.02);
  EXPECT_DOUBLE_EQ(o.gps_rate_hz, 5.0);
  EXPECT_DOUBLE_EQ(o.fdi.epsilon, 0.9);
  EXPECT_DOUBLE_EQ(o.fdi.gps_filter_s, 2.0);
  EXPECT_EQ(o.detector, decision::DetectorKind::kCusum);
}

TEST(PipelineOptions, TheComponentResponseBoundFollowsTheSlowestFilter) {
  PipelineOptions o;
  // DESIGN §7: R5's 1 s fix filter + 0.2 s confirmation + one 0.1 s fix period.
  EXPECT_NEAR(ComponentResponseBound(o), 1.3, 1e-12);
  o.fdi.gps_filter_s = 0.2;  // now R1–R4, R6 decide: 0.5 s + 0.2 s
  EXPECT_NEAR(ComponentResponseBound(o), 0.7, 1e-12);
  o.fdi.component_filter_s = 2.0;
  EXPECT_NEAR(ComponentResponseBound(o), 2.2, 1e-12);
  // The pipeline's isolator waits exactly that long.
  FdiPipeline fdi(o);
  EXPECT_NEAR(fdi.isolator().options().decision_wait_s, 2.2, 1e-12);
}

}  // namespace
}  // namespace fdi::pipeline
