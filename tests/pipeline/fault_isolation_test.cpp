// Every component fault on every vehicle of a 3- and a 5-vehicle platoon, one at a time, is
// isolated to the right vehicle and component; the leader's faults too (DESIGN §3.3: every
// residual in alarm). Magnitudes are chosen above each residual's threshold (DESIGN §7).
#include <gtest/gtest.h>

#include "pipeline_runner.hpp"

namespace fdi::testing {
namespace {

using sim::Component;
using sim::FaultKind;

struct FaultCase {
  int vehicles;
  int vehicle;
  Component component;
};

constexpr double kOnset = 12.0;

sim::FaultSpec FaultFor(const FaultCase& c) {
  sim::FaultSpec f;
  f.vehicle = c.vehicle;
  f.component = c.component;
  f.start_s = kOnset;
  switch (c.component) {
    case Component::kIrFront:
      f.kind = FaultKind::kBias;
      f.value = -0.08;
      break;
    case Component::kIrRear:
      f.kind = FaultKind::kBias;
      f.value = 0.08;
      break;
    case Component::kEncoderLeft:
    case Component::kEncoderRight:
      f.kind = FaultKind::kGain;
      f.value = 0.5;
      break;
    case Component::kGps:
      f.kind = FaultKind::kDrift;
      f.value = 0.1;
      break;  // 0.1 m/s
    case Component::kGyro:
      f.kind = FaultKind::kBias;
      f.value = 0.5;
      break;
    case Component::kAccelerometer:
      f.kind = FaultKind::kBias;
      f.value = 0.1;
      break;
    case Component::kActuator:
      f.kind = FaultKind::kBias;
      f.value = -0.1;
      break;
  }
  return f;
}

class FaultIsolation : public ::testing::TestWithParam<FaultCase> {};

TEST_P(FaultIsolation, NamesTheRightVehicleAndComponent) {
  const FaultCase& c = GetParam();
  sim::SimulationConfig cfg;
  cfg.platoon = model::PlatoonParams::Uniform(c.vehicles);
  cfg.duration_s = 25.0;
  cfg.seed = 100 + c.vehicle;
  cfg.faults = {FaultFor(c)};
  const auto events = RunPipeline(cfg, OptionsFor(cfg));
  const auto d = Diagnoses(events);
  ASSERT_FALSE(d.empty()) << "no diagnosis\n" << Describe(events);
  EXPECT_GE(d[0].t_s, kOnset) << Describe(events);
  EXPECT_EQ(d[0].vehicle, c.vehicle) << Describe(events);
  EXPECT_EQ(d[0].component, std::string(sim::ComponentName(c.component))) << Describe(events);
  // One conclusion per fault (no correction either), and nothing blamed on another vehicle.
  EXPECT_EQ(d.size(), 1u) << Describe(events);
  EXPECT_EQ(d[0].type, EventType::kDiagnosis) << Describe(events);
  if (c.component == Component::kActuator) {
    // An actuator (or leader) fault is concluded within 1.5 s of its system alarm,
    // the component residuals' response bound, not after the whole ±5 s window.
    EXPECT_LE(d[0].t_s - d[0].onset_s, 1.5) << Describe(events);
  }
  for (const FdiEvent& e : d) EXPECT_EQ(e.vehicle, c.vehicle) << Describe(events);
}

std::vector<FaultCase> AllCases() {
  std::vector<FaultCase> cases;
  for (int n : {3, 5}) {
    for (int v = 0; v < n; ++v) {
      for (Component comp : {Component::kIrFront, Component::kIrRear, Component::kEncoderLeft,
                             Component::kEncoderRight, Component::kGps, Component::kGyro,
                             Component::kAccelerometer, Component::kActuator}) {
        if (comp == Component::kIrFront && v == 0) continue;
        if (comp == Component::kIrRear && v == n - 1) continue;
        cases.push_back({n, v, comp});
      }
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(EveryVehicleEveryComponent, FaultIsolation,
                         ::testing::ValuesIn(AllCases()),
                         [](const ::testing::TestParamInfo<FaultCase>& info) {
                           return "n" + std::to_string(info.param.vehicles) + "_vehicle" +
                                  std::to_string(info.param.vehicle) + "_" +
                                  std::string(sim::ComponentName(info.param.component));
                         });

// A leader fault cannot be decoupled: it shows in every residual, and that signature is
// reported as the leader's (DESIGN §3.3).
TEST(FaultIsolation, LeaderActuatorFaultRaisesEveryResidual) {
  sim::SimulationConfig cfg;
  cfg.platoon = model::PlatoonParams::Uniform(4);
  cfg.duration_s = 25.0;
  cfg.faults = {FaultFor({4, 0, Component::kActuator})};
  const auto events = RunPipeline(cfg, OptionsFor(cfg));
  EXPECT_EQ(SystemAlarms(events).size(), 3u) << Describe(events);
  const auto d = Diagnoses(events);
  ASSERT_EQ(d.size(), 1u) << Describe(events);
  EXPECT_EQ(d[0].vehicle, 0);
  EXPECT_EQ(d[0].component, "actuator");
  EXPECT_NE(d[0].message.find("every residual"), std::string::npos) << d[0].message;
  EXPECT_LE(d[0].t_s - d[0].onset_s, 1.5) << Describe(events);
}

}  // namespace
}  // namespace fdi::testing
