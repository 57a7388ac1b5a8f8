// A pipeline that starts mid-run (a restarted RSU monitor, a recorded log cut anywhere) warms
// up from its first frame, as one started at t = 0 does: with the warm-up counted
// from absolute time, a monitor restarted at 40 s of paper C decided on unsettled residuals at
// once (a false R5 and "vehicle 2 gps" in 1 of 3 runs; offline, a log cut at tick 4000 gave
// "vehicle 2 gps").
#include <gtest/gtest.h>

#include "pipeline_runner.hpp"

namespace fdi::testing {
namespace {

constexpr int kSeeds = 10;

// Paper C's frames from `start_s` on, through a pipeline that sees no earlier one; before
// `samples_from_s` every sample is missing (the roadside spacings are there), as for a restarted
// monitor that hears the platoon's truth before its samples.
std::vector<FdiEvent> RunFrom(const scenario::Scenario& sc, double start_s,
                              double samples_from_s = 0.0) {
  sim::PlatoonSimulator simulator(sc.sim);
  pipeline::FdiPipeline fdi(pipeline::OptionsFor(sc));
  pipeline::MonitorFrame frame;
  std::vector<FdiEvent> events;
  double first_t_s = NAN;
  while (!simulator.done()) {
    pipeline::ToMonitorFrame(simulator.Step(), &frame);
    if (frame.t_s + 1e-9 < start_s) continue;
    if (frame.t_s + 1e-9 < samples_from_s) {
      for (sim::SensorSample& s : frame.samples) {
        const sim::SensorSample tick_only = s;
        s = sim::SensorSample{};  // every reading missing
        s.vehicle = tick_only.vehicle;
        s.tick = tick_only.tick;
        s.t_s = tick_only.t_s;
      }
      EXPECT_FALSE(pipeline::HasSampleData(frame));
    } else if (std::isnan(first_t_s)) {
      first_t_s = frame.t_s;
    }
    fdi.Step(frame, &events);
    if (std::isnan(first_t_s)) {
      EXPECT_TRUE(std::isnan(fdi.snapshot().first_t_s)) << "t = " << frame.t_s;
      EXPECT_FALSE(fdi.snapshot().warm) << "t = " << frame.t_s;
      continue;
    }
    EXPECT_EQ(fdi.snapshot().first_t_s, first_t_s);
    EXPECT_EQ(fdi.snapshot().warm, frame.t_s - first_t_s >= sc.fdi.warmup_s);
  }
  return events;
}

// The diagnoses are paper C's two faults, in order (vehicle 1 ir_front, vehicle 2 encoder_right),
// and nothing else.
void ExpectThePaperCFaultsOnly(const std::vector<FdiEvent>& events, int seed) {
  const auto d = Diagnoses(events);
  ASSERT_EQ(d.size(), 2u) << "seed " << seed << "\n" << Describe(events);
  EXPECT_EQ(d[0].vehicle, 1);
  EXPECT_EQ(d[0].component, "ir_front");
  EXPECT_EQ(d[1].vehicle, 2);
  EXPECT_EQ(d[1].component, "encoder_right");
}

TEST(MidRunStart, NoDecisionInTheFirstWarmUpAfterTheFirstFrame) {
  scenario::Scenario sc = PaperScenario("paper_c");
  for (int seed = 1; seed <= kSeeds; ++seed) {
    sc.sim.seed = seed;
    const auto events = RunFrom(sc, 40.0);
    for (const FdiEvent& e : events) {
      if (e.level == EventLevel::kData) continue;  // refused readings are reported at once
      EXPECT_GE(e.t_s, 40.0 + sc.fdi.warmup_s) << "seed " << seed << "\n" << Describe(events);
    }
  }
}

TEST(MidRunStart, StartedAt40SItDiagnosesTheFaultStillPresentAndTheNextOneOnly) {
  // At 40 s vehicle 1's front IR bias (from 28 s) is present: the new pipeline finds it after
  // its warm-up; vehicle 2's encoder fault (53 s) as a run from t = 0 does. Nothing else.
  scenario::Scenario sc = PaperScenario("paper_c");
  for (int seed = 1; seed <= kSeeds; ++seed) {
    sc.sim.seed = seed;
    const auto events = RunFrom(sc, 40.0);
    const auto d = Diagnoses(events);
    ASSERT_EQ(d.size(), 2u) << "seed " << seed << "\n" << Describe(events);
    EXPECT_EQ(d[0].vehicle, 1);
    EXPECT_EQ(d[0].component, "ir_front");
    EXPECT_GE(d[0].t_s, 45.0);
    EXPECT_LE(d[0].t_s, 47.0);
    EXPECT_EQ(d[1].vehicle, 2);
    EXPECT_EQ(d[1].component, "encoder_right");
    EXPECT_GE(d[1].t_s, 53.0);
    EXPECT_LE(d[1].t_s, 55.0);
  }
}

TEST(MidRunStart, FramesWithoutSamplesFirstDoNotShortenTheWarmUp) {
  // integration.monitor_restart: the restarted monitor assembled frames of truth alone from
  // tick 4518 and heard the first sample at tick 4785; with the warm-up counted from 45.18 s
  // it decided after 2.3 s of data (once a false "vehicle 0 actuator"). It counts from the
  // first frame with data: nothing before 47.67 + 5 s, then the same two diagnoses.
  scenario::Scenario sc = PaperScenario("paper_c");
  for (int seed = 1; seed <= kSeeds; ++seed) {
    sc.sim.seed = seed;
    const auto events = RunFrom(sc, 40.0, 42.67);
    for (const FdiEvent& e : events) {
      if (e.level == EventLevel::kData) continue;
      EXPECT_GE(e.t_s, 42.67 + sc.fdi.warmup_s) << "seed " << seed << "\n" << Describe(events);
    }
    ExpectThePaperCFaultsOnly(events, seed);
  }
}

TEST(MidRunStart, TwoFaultsAtItsFirstDecisionAreNotTheLeader) {
  // integration.monitor_restart once restarted late: frames from 48.41 s, samples from 50.25 s,
  // so its first decision (55.25 s) found r1 (the IR fault) and r2 (the encoder fault of 53 s)
  // in alarm together, which the isolator took for the leader ("vehicle 0 actuator"). Each
  // residual has a follower's signature behind it: the two faults, not the leader.
  scenario::Scenario sc = PaperScenario("paper_c");
  for (int seed = 1; seed <= kSeeds; ++seed) {
    sc.sim.seed = seed;
    const auto events = RunFrom(sc, 48.41, 50.25);
    ExpectThePaperCFaultsOnly(events, seed);
  }
}

TEST(MidRunStart, StartedBeforeTheFaultsItDiagnosesBothInTime) {
  scenario::Scenario sc = PaperScenario("paper_c");
  for (int seed = 1; seed <= kSeeds; ++seed) {
    sc.sim.seed = seed;
    const auto d = Diagnoses(RunFrom(sc, 17.3));
    ASSERT_EQ(d.size(), 2u) << "seed " << seed;
    EXPECT_EQ(d[0].component, "ir_front");
    EXPECT_GE(d[0].t_s, 28.0);
    EXPECT_LE(d[0].t_s, 30.0);
    EXPECT_EQ(d[1].component, "encoder_right");
    EXPECT_LE(d[1].t_s, 55.0);
  }
}

}  // namespace
}  // namespace fdi::testing
