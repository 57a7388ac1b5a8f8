// The sequential component evidence and the undetermined level (DESIGN §6) on simulated
// platoons: the block CUSUMs' σ_B cover the residuals' fault-free block means in the
// manoeuvres base; faults the system level detects below the fixed component thresholds are
// isolated right (or left undetermined), never blamed on another component; the fault-free
// manoeuvres give no diagnosis.
#include <gtest/gtest.h>

#include <cmath>

#include "fdi/decision/block_cusum.hpp"
#include "fdi/residual/vehicle_component_residuals.hpp"
#include "pipeline_runner.hpp"

namespace fdi::testing {
namespace {

using sim::Component;
using sim::FaultKind;

scenario::Scenario Manoeuvres(int vehicles, std::uint64_t seed) {
  scenario::ScenarioOverrides o;
  o.vehicles = vehicles;
  o.seed = seed;
  return scenario::LoadScenarioFile(
      std::string(FDI_SOURCE_DIR) + "/deploy/campaigns/bases/manoeuvres.yaml", o);
}

TEST(SequentialEvidence, SigmasCoverTheFaultFreeBlockMeansOfTheManoeuvres) {
  // Follower 1's residuals, three seeds, after the warm-up: the rms of the block means (0.5 s,
  // R5's 1 s) is within σ_B, and no fault-free block mean is beyond 4.5 σ_B.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const scenario::Scenario sc = Manoeuvres(3, seed);
    const pipeline::PipelineOptions o = pipeline::OptionsFor(sc);
    residual::ComponentResidualOptions co;
    co.period_s = o.period_s;
    std::vector<residual::VehicleComponentResiduals> comps;
    for (int i = 0; i < 3; ++i) comps.emplace_back(co, i > 0, i < 2);
    std::array<double, residual::kComponentResidualCount> sum{}, sum2{}, worst{};
    std::array<int, residual::kComponentResidualCount> n{}, blocks{};
    sim::PlatoonSimulator simulator(sc.sim);
    pipeline::MonitorFrame frame;
    std::array<double, residual::kComponentResidualCount> block_start{};
    block_start.fill(5.0);
    while (!simulator.done()) {
      pipeline::ToMonitorFrame(simulator.Step(), &frame);
      for (int i = 0; i < 3; ++i) {
        comps[i].Step(frame.samples[i], i > 0 ? frame.roadside_gap_m[i - 1] : NAN,
                      i < 2 ? frame.roadside_gap_m[i] : NAN);
      }
      if (frame.t_s < 5.0) continue;
      const auto& r1 = comps[1].residuals();
      for (int r = 0; r < residual::kComponentResidualCount; ++r) {
        if (r1[r].present && r1[r].updated) {
          sum[r] += r1[r].raw;
          ++n[r];
        }
      }
      for (int r = 0; r < residual::kComponentResidualCount; ++r) {
        if (frame.t_s - block_start[r] < o.sequential[r].block_s - 1e-9) continue;
        block_start[r] = frame.t_s;
        if (n[r] == 0) continue;
        const double y = sum[r] / n[r] / o.sequential_sigma[r];
        sum2[r] += y * y;
        worst[r] = std::max(worst[r], std::abs(y));
        ++blocks[r];
        sum[r] = 0.0;
        n[r] = 0;
      }
    }
    for (int r = 0; r < residual::kComponentResidualCount; ++r) {
      ASSERT_GT(blocks[r], 60);
      EXPECT_LE(std::sqrt(sum2[r] / blocks[r]), 1.0)
          << residual::ComponentResidualName(r) << " seed " << seed;
      EXPECT_LE(worst[r], 4.5) << residual::ComponentResidualName(r) << " seed " << seed;
    }
  }
}

struct LimitCase {
  Component component;
  FaultKind kind;
  double value;
  const char* expected;  // the right component, or "" where undetermined is the honest answer
};

class FaultAtTheLimit : public ::testing::TestWithParam<LimitCase> {};

// Sizes the system level detects in every run but no fixed component threshold sees
// (docs/EVALUATION.md, the sensitivity campaign), on follower 1 of the manoeuvres base.
TEST_P(FaultAtTheLimit, IsIsolatedRightOrUndeterminedNeverWrong) {
  const LimitCase& c = GetParam();
  for (int vehicles : {3, 10}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      scenario::Scenario sc = Manoeuvres(vehicles, seed);
      sim::FaultSpec f;
      f.vehicle = 1;
      f.component = c.component;
      f.kind = c.kind;
      f.value = c.value;
      f.start_s = 35.0;
      sc.sim.faults = {f};
      sc.sim.duration_s = 45.0;
      const auto events = RunPipeline(sc.sim, pipeline::OptionsFor(sc));
      const auto d = Diagnoses(events);
      ASSERT_FALSE(d.empty()) << vehicles << " vehicles, seed " << seed << "\n" << Describe(events);
      // What the operator is told for good: the first definite diagnosis, if any.
      const FdiEvent* definite = nullptr;
      for (const FdiEvent& e : d) {
        EXPECT_EQ(e.vehicle, 1) << Describe(events);
        if (!definite && e.component != decision::kUndeterminedComponent) definite = &e;
      }
      if (*c.expected != '\0') {
        ASSERT_NE(definite, nullptr) << vehicles << " vehicles, seed " << seed << "\n"
                                     << Describe(events);
        EXPECT_EQ(definite->component, c.expected) << Describe(events);
      } else if (definite != nullptr) {
        EXPECT_EQ(definite->component, std::string(sim::ComponentName(c.component)))
            << Describe(events);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    SensitivityLimits, FaultAtTheLimit,
    ::testing::Values(
        // R1 at 0.02 m against its 0.03 m threshold: the CUSUM sees it in one block.
        LimitCase{Component::kIrFront, FaultKind::kBias, -0.02, "ir_front"},
        // R2, R3 over their thresholds, R5 (0.02 m/s) under: completed by R5's CUSUM.
        LimitCase{Component::kEncoderRight, FaultKind::kGain, 0.8, "encoder_right"},
        LimitCase{Component::kEncoderRight, FaultKind::kGain, 1.2, "encoder_right"},
        // R2 alone over its threshold; R3/R4's 8 mm/s transients only in their CUSUMs.
        LimitCase{Component::kGyro, FaultKind::kBias, 0.1, "gyro"},
        // R2 at its threshold, R3's −10 mm/s onset transient in its CUSUM, R5 by 5 mm/s (1.3 σ_B
        // of its 1 s blocks): no signature, the encoders and the gyro left open; the likelihood
        // test tells them apart by S = (R3 + R4)/2's step at the onset and R5's level.
        LimitCase{Component::kEncoderRight, FaultKind::kGain, 0.95, "encoder_right"},
        LimitCase{Component::kEncoderRight, FaultKind::kGain, 1.05, "encoder_right"},
        LimitCase{Component::kEncoderLeft, FaultKind::kGain, 0.95, "encoder_left"},
        // The gyro bias of the same R2 (0.3 rad/s = (d/r)·0.062): S and R5 do not move.
        LimitCase{Component::kGyro, FaultKind::kBias, 0.062, "gyro"}));

TEST(SequentialEvidence, TheFaultFreeManoeuvresGiveNoDiagnosis) {
  // The runs where the adaptive threshold false-alarms at the braking step (10 vehicles, seed
  // 1; 20 vehicles, seed 4): the alarm clears within 0.4 s, before the decision wait.
  for (auto [vehicles, seed] : {std::pair<int, std::uint64_t>{10, 1}, {20, 4}, {3, 1}, {5, 2}}) {
    const scenario::Scenario sc = Manoeuvres(vehicles, seed);
    const auto events = RunPipeline(sc.sim, pipeline::OptionsFor(sc));
    EXPECT_TRUE(Diagnoses(events).empty()) << vehicles << " vehicles, seed " << seed << "\n"
                                           << Describe(events);
  }
}

}  // namespace
}  // namespace fdi::testing
