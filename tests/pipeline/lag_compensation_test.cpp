// The lag-compensated detector (DESIGN §6) on simulated platoons: the engine lags' term is
// what the manoeuvres put on the spacing residuals, a relative error of the lags within ε_τ
// raises no alarm, and the 2 cm front IR bias that the adaptive threshold takes up to 6.5 s
// to see is detected within 2.5 s and isolated.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pipeline_runner.hpp"

namespace fdi::testing {
namespace {

using decision::DetectorKind;

scenario::Scenario Base(const std::string& path, int vehicles, std::uint64_t seed) {
  scenario::ScenarioOverrides o;
  o.vehicles = vehicles;
  o.seed = seed;
  return scenario::LoadScenarioFile(std::string(FDI_SOURCE_DIR) + path, o);
}

const char kManoeuvres[] = "/deploy/campaigns/bases/manoeuvres.yaml";
const char kPaperA[] = "/deploy/scenarios/paper_a.yaml";

/// The largest |r̄_j| over every channel after the warm-up.
double LargestLevel(const scenario::Scenario& sc, DetectorKind kind) {
  const pipeline::PipelineOptions o = pipeline::OptionsFor(sc, kind);
  sim::PlatoonSimulator simulator(sc.sim);
  pipeline::FdiPipeline fdi(o);
  pipeline::MonitorFrame frame;
  std::vector<FdiEvent> events;
  double largest = 0.0;
  while (!simulator.done()) {
    pipeline::ToMonitorFrame(simulator.Step(), &frame);
    fdi.Step(frame, &events);
    if (!fdi.snapshot().warm) continue;
    for (Eigen::Index j = 0; j < fdi.snapshot().residual.size(); ++j) {
      largest = std::max(largest, std::abs(fdi.snapshot().residual(j)));
    }
  }
  return largest;
}

TEST(LagCompensation, TheLagsTermIsWhatTheManoeuvresPutOnTheResidual) {
  // Uncompensated, the manoeuvres move r̄ to 2–4 θ (the adaptive threshold covers it with ε);
  // with τ_i Δ(c M ξ_i)/T added back, less than half of it is left, under θ: at cruise the
  // sensors' noise alone reaches 0.6 θ on 9 channels.
  const double theta = scenario::FdiParams{}.theta_m_s;
  for (int vehicles : {3, 10}) {
    for (std::uint64_t seed : {1u, 2u}) {
      const scenario::Scenario sc = Base(kManoeuvres, vehicles, seed);
      const double raw = LargestLevel(sc, DetectorKind::kAdaptive);
      const double compensated = LargestLevel(sc, DetectorKind::kLagCompensated);
      EXPECT_GT(raw, 2.0 * theta) << vehicles << " vehicles, seed " << seed;
      EXPECT_LT(compensated, 0.5 * raw) << vehicles << " vehicles, seed " << seed;
      EXPECT_LT(compensated, theta) << vehicles << " vehicles, seed " << seed;
    }
  }
}

TEST(LagCompensation, LagsOffByAQuarterRaiseNoAlarm) {
  // The FDI keeps the nominal τ = 0.2 s while the vehicles' engines lag 0.15 s or 0.25 s:
  // within ε_τ = 0.3 of TC.
  for (double true_tau : {0.15, 0.25}) {
    for (int vehicles : {3, 10}) {
      scenario::Scenario sc = Base(kManoeuvres, vehicles, 1);
      const pipeline::PipelineOptions o = pipeline::OptionsFor(sc, DetectorKind::kLagCompensated);
      std::fill(sc.sim.platoon.engine_tau_s.begin(), sc.sim.platoon.engine_tau_s.end(), true_tau);
      const auto events = RunPipeline(sc.sim, o);
      EXPECT_TRUE(SystemAlarms(events).empty())
          << "τ = " << true_tau << ", " << vehicles << " vehicles\n"
          << Describe(events);
    }
  }
}

TEST(LagCompensation, DetectsTheTwoCentimetreIrBiasWithinTwoAndAHalfSeconds) {
  // The ROC campaign's hardest fault: front IR bias −0.02 m on follower 1 or 2 from 50 s.
  for (const char* base : {kPaperA, kManoeuvres}) {
    for (int vehicles : {3, 5}) {
      for (int vehicle : {1, 2}) {
        for (std::uint64_t seed : {1u, 2u}) {
          scenario::Scenario sc = Base(base, vehicles, seed);
          sim::FaultSpec f;
          f.vehicle = vehicle;
          f.component = sim::Component::kIrFront;
          f.kind = sim::FaultKind::kBias;
          f.value = -0.02;
          f.start_s = 50.0;
          sc.sim.faults = {f};
          sc.sim.duration_s = 60.0;
          const auto events =
              RunPipeline(sc.sim, pipeline::OptionsFor(sc, DetectorKind::kLagCompensated));
          const std::string where = std::string(base) + ", " + std::to_string(vehicles) +
                                    " vehicles, follower " + std::to_string(vehicle) + ", seed " +
                                    std::to_string(seed) + "\n" + Describe(events);
          const auto alarms = SystemAlarms(events);
          ASSERT_EQ(alarms.size(), 1u) << where;
          EXPECT_EQ(alarms[0].residual, "r" + std::to_string(vehicle)) << where;
          EXPECT_GE(alarms[0].t_s, 50.0) << where;
          EXPECT_LT(alarms[0].t_s, 52.5) << where;
          const auto d = Diagnoses(events);
          ASSERT_FALSE(d.empty()) << where;
          EXPECT_EQ(d[0].vehicle, vehicle) << where;
          EXPECT_EQ(d[0].component, "ir_front") << where;
        }
      }
    }
  }
}

}  // namespace
}  // namespace fdi::testing
