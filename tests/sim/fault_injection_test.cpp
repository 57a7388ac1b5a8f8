// Each fault kind does exactly what it says on the component it names, and nothing elsewhere:
// the faulty run is compared with a fault-free run of the same seed, whose noise draws are the
// same, so healthy_reading = truth + (nominal reading − nominal truth).
#include <gtest/gtest.h>

#include <cmath>

#include "fdi/common/error.hpp"
#include "fdi/sim/local_tangent_plane.hpp"
#include "test_scenarios.hpp"

namespace fdi::sim {
namespace {

constexpr double kStart = 2.0, kEnd = 4.0;

std::vector<Frame> Record(const SimulationConfig& c) {
  std::vector<Frame> frames;
  testing::RunSimulation(c, [&](const Frame& f) { frames.push_back(f); });
  return frames;
}

// The true value each scalar sensor of vehicle i measures, and its reading.
double TruthOf(Component c, const Frame& f, int i) {
  switch (c) {
    case Component::kIrFront:
      return f.true_gap_m[i - 1];
    case Component::kIrRear:
      return f.true_gap_m[i];
    case Component::kEncoderLeft:
      return f.truth[i].wheel_left_rad_s;
    case Component::kEncoderRight:
      return f.truth[i].wheel_right_rad_s;
    case Component::kGyro:
      return f.truth[i].yaw_rate_rad_s;
    case Component::kAccelerometer:
      return f.truth[i].accel_m_s2;
    default:
      return NAN;
  }
}

double ReadingOf(Component c, const Frame& f, int i) {
  const SensorSample& s = f.samples[i];
  switch (c) {
    case Component::kIrFront:
      return s.ir_front_m;
    case Component::kIrRear:
      return s.ir_rear_m;
    case Component::kEncoderLeft:
      return s.wheel_left_rad_s;
    case Component::kEncoderRight:
      return s.wheel_right_rad_s;
    case Component::kGyro:
      return s.gyro_rad_s;
    case Component::kAccelerometer:
      return s.accel_m_s2;
    default:
      return NAN;
  }
}

constexpr Component kScalarSensors[] = {Component::kIrFront,     Component::kIrRear,
                                        Component::kEncoderLeft, Component::kEncoderRight,
                                        Component::kGyro,        Component::kAccelerometer};

double FaultValue(FaultKind k) {
  switch (k) {
    case FaultKind::kBias:
      return -0.08;
    case FaultKind::kGain:
      return 0.5;
    case FaultKind::kDrift:
      return 0.02;
    case FaultKind::kNoise:
      return 0.3;
    default:
      return NAN;
  }
}

SimulationConfig WithFault(Component c, FaultKind k, int vehicle = 1) {
  SimulationConfig cfg = testing::PaperConfig(3, 5.0, 11);
  // A gentle curve so that the gyro and the two encoders see distinct, non-zero signals.
  cfg.road = {RoadArc{0.0, 100.0, 0.2}};
  FaultSpec f;
  f.vehicle = vehicle;
  f.component = c;
  f.kind = k;
  if (k != FaultKind::kStuck && k != FaultKind::kDropout) f.value = FaultValue(k);
  f.start_s = kStart;
  f.end_s = kEnd;
  cfg.faults = {f};
  return cfg;
}

// Every other sensor (all vehicles) sees exactly the nominal noise: the fault touched nothing
// but its own component.
void ExpectOtherSensorsUntouched(const std::vector<Frame>& nominal,
                                 const std::vector<Frame>& faulty, int vehicle, Component own) {
  for (size_t k = 0; k < nominal.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      for (Component c : kScalarSensors) {
        if ((i == vehicle && c == own) || (c == Component::kIrFront && i == 0) ||
            (c == Component::kIrRear && i == 2)) {
          continue;
        }
        const double nominal_noise = ReadingOf(c, nominal[k], i) - TruthOf(c, nominal[k], i);
        const double faulty_noise = ReadingOf(c, faulty[k], i) - TruthOf(c, faulty[k], i);
        ASSERT_NEAR(faulty_noise, nominal_noise, 1e-9)
            << ComponentName(c) << " of vehicle " << i << " at tick " << k;
      }
      ASSERT_EQ(faulty[k].truth[i].u_applied_m_s2, faulty[k].truth[i].u_command_m_s2);
    }
    for (size_t j = 0; j < nominal[k].roadside_gap_m.size(); ++j) {
      ASSERT_NEAR(faulty[k].roadside_gap_m[j] - faulty[k].true_gap_m[j],
                  nominal[k].roadside_gap_m[j] - nominal[k].true_gap_m[j], 1e-12);
    }
  }
}

using SensorFaultCase = std::tuple<Component, FaultKind>;
class SensorFault : public ::testing::TestWithParam<SensorFaultCase> {};

TEST_P(SensorFault, DoesWhatItSaysOnItsComponentOnly) {
  const auto [component, kind] = GetParam();
  const int vehicle = 1;
  const SimulationConfig faulty_cfg = WithFault(component, kind, vehicle);
  SimulationConfig nominal_cfg = faulty_cfg;
  nominal_cfg.faults.clear();
  const std::vector<Frame> nominal = Record(nominal_cfg), faulty = Record(faulty_cfg);
  ASSERT_EQ(nominal.size(), faulty.size());

  double frozen = NAN;
  double extra_sum2 = 0.0;
  int extra_count = 0;
  for (size_t k = 0; k < nominal.size(); ++k) {
    const double t = faulty[k].t_s;
    const double noise =
        ReadingOf(component, nominal[k], vehicle) - TruthOf(component, nominal[k], vehicle);
    const double healthy = TruthOf(component, faulty[k], vehicle) + noise;
    const double reading = ReadingOf(component, faulty[k], vehicle);
    const bool active = t >= kStart && t < kEnd;
    if (!active) {
      ASSERT_NEAR(reading, healthy, 1e-9) << "t " << t;
      frozen = t < kStart ? reading : frozen;
      continue;
    }
    const double v = FaultValue(kind);
    switch (kind) {
      case FaultKind::kBias:
        ASSERT_NEAR(reading, healthy + v, 1e-9) << t;
        break;
      case FaultKind::kGain:
        ASSERT_NEAR(reading, v * healthy, 1e-9) << t;
        break;
      case FaultKind::kDrift:
        ASSERT_NEAR(reading, healthy + v * (t - kStart), 1e-9) << t;
        break;
      case FaultKind::kStuck:
        ASSERT_EQ(reading, frozen) << t;
        break;
      case FaultKind::kDropout:
        ASSERT_TRUE(std::isnan(reading)) << t;
        break;
      case FaultKind::kNoise:
        extra_sum2 += (reading - healthy) * (reading - healthy);
        ++extra_count;
        break;
    }
  }
  if (kind == FaultKind::kNoise) {
    // 200 draws: the sample σ is within ±25 % of the asked 0.3 with overwhelming probability.
    EXPECT_NEAR(std::sqrt(extra_sum2 / extra_count), FaultValue(kind), 0.075);
  }
  ExpectOtherSensorsUntouched(nominal, faulty, vehicle, component);
}

INSTANTIATE_TEST_SUITE_P(AllKindsOnAllScalarSensors, SensorFault,
                         ::testing::Combine(::testing::ValuesIn(kScalarSensors),
                                            ::testing::Values(FaultKind::kBias, FaultKind::kGain,
                                                              FaultKind::kStuck, FaultKind::kDrift,
                                                              FaultKind::kNoise,
                                                              FaultKind::kDropout)),
                         [](const ::testing::TestParamInfo<SensorFaultCase>& info) {
                           return std::string(ComponentName(std::get<0>(info.param))) + "_" +
                                  std::string(FaultKindName(std::get<1>(info.param)));
                         });

class ActuatorFault : public ::testing::TestWithParam<FaultKind> {};

TEST_P(ActuatorFault, ChangesOnlyTheAppliedCommand) {
  const FaultKind kind = GetParam();
  const std::vector<Frame> faulty = Record(WithFault(Component::kActuator, kind));
  SimulationConfig nominal_cfg = WithFault(Component::kActuator, kind);
  nominal_cfg.faults.clear();
  const std::vector<Frame> nominal = Record(nominal_cfg);
  double frozen = NAN;
  for (const Frame& f : faulty) {
    const double u = f.truth[1].u_command_m_s2, applied = f.truth[1].u_applied_m_s2;
    const bool active = f.t_s >= kStart && f.t_s < kEnd;
    if (!active) {
      ASSERT_EQ(applied, u);
      if (f.t_s < kStart) frozen = u;
      continue;
    }
    switch (kind) {
      case FaultKind::kBias:
        ASSERT_NEAR(applied, u - 0.08, 1e-12);
        break;
      case FaultKind::kGain:
        ASSERT_NEAR(applied, 0.5 * u, 1e-12);
        break;
      case FaultKind::kDrift:
        ASSERT_NEAR(applied, u + 0.02 * (f.t_s - kStart), 1e-12);
        break;
      case FaultKind::kStuck:
        ASSERT_EQ(applied, frozen);
        break;
      case FaultKind::kDropout:
        ASSERT_EQ(applied, 0.0);
        break;
      case FaultKind::kNoise:
        ASSERT_NE(applied, u);
        break;
    }
  }
  // The sensors keep their nominal noise (the vehicle moves differently, the sensors do not lie).
  for (size_t k = 0; k < nominal.size(); ++k) {
    for (Component c : kScalarSensors) {
      ASSERT_NEAR(ReadingOf(c, faulty[k], 1) - TruthOf(c, faulty[k], 1),
                  ReadingOf(c, nominal[k], 1) - TruthOf(c, nominal[k], 1), 1e-9);
    }
  }
  // And the fault did move the vehicle.
  EXPECT_NE(faulty.back().truth[1].position_m, nominal.back().truth[1].position_m);
}

INSTANTIATE_TEST_SUITE_P(AllKinds, ActuatorFault,
                         ::testing::Values(FaultKind::kBias, FaultKind::kGain, FaultKind::kStuck,
                                           FaultKind::kDrift, FaultKind::kNoise,
                                           FaultKind::kDropout));

// GPS faults act on the fix in metres (east/north): bias and drift along the heading.
class GpsFault : public ::testing::TestWithParam<FaultKind> {};

TEST_P(GpsFault, ActsOnTheFixInMetres) {
  const FaultKind kind = GetParam();
  SimulationConfig faulty_cfg = WithFault(Component::kGps, kind);
  faulty_cfg.road.clear();
  faulty_cfg.platoon.origin.heading_deg = 90.0;  // due north: "along the heading" is +y.
  SimulationConfig nominal_cfg = faulty_cfg;
  nominal_cfg.faults.clear();
  const std::vector<Frame> nominal = Record(nominal_cfg), faulty = Record(faulty_cfg);
  const LocalTangentPlane plane(faulty_cfg.platoon.origin.lat_deg,
                                faulty_cfg.platoon.origin.lon_deg);
  double frozen_lat = NAN;
  int fixes_in_window = 0;
  for (size_t k = 0; k < faulty.size(); ++k) {
    const SensorSample &fs = faulty[k].samples[1], &ns = nominal[k].samples[1];
    const double t = fs.t_s;
    const bool active = t >= kStart && t < kEnd;
    if (!ns.gps_fresh) continue;
    double ne, nn, fe, fn;
    plane.ToEastNorth(ns.gps_lat_deg, ns.gps_lon_deg, &ne, &nn);
    const double healthy_e = faulty[k].truth[1].x_m + (ne - nominal[k].truth[1].x_m);
    const double healthy_n = faulty[k].truth[1].y_m + (nn - nominal[k].truth[1].y_m);
    if (!active) {
      ASSERT_TRUE(fs.gps_fresh);
      plane.ToEastNorth(fs.gps_lat_deg, fs.gps_lon_deg, &fe, &fn);
      ASSERT_NEAR(fe, healthy_e, 1e-6);
      ASSERT_NEAR(fn, healthy_n, 1e-6);
      if (t < kStart) frozen_lat = fs.gps_lat_deg;
      continue;
    }
    ++fixes_in_window;
    if (kind == FaultKind::kDropout) {
      ASSERT_FALSE(fs.gps_fresh);
      ASSERT_TRUE(std::isnan(fs.gps_lat_deg));
      continue;
    }
    plane.ToEastNorth(fs.gps_lat_deg, fs.gps_lon_deg, &fe, &fn);
    switch (kind) {
      case FaultKind::kBias:
        ASSERT_NEAR(fn, healthy_n - 0.08, 1e-6);
        ASSERT_NEAR(fe, healthy_e, 1e-6);
        break;
      case FaultKind::kGain:
        ASSERT_NEAR(fn, 0.5 * healthy_n, 1e-6);
        break;
      case FaultKind::kDrift:
        ASSERT_NEAR(fn, healthy_n + 0.02 * (t - kStart), 1e-6);
        break;
      case FaultKind::kStuck:
        ASSERT_EQ(fs.gps_lat_deg, frozen_lat);
        break;
      case FaultKind::kNoise:
        ASSERT_GT(std::hypot(fe - healthy_e, fn - healthy_n), 1e-6);
        break;
      default:
        break;
    }
  }
  EXPECT_EQ(fixes_in_window, 20);  // 10 Hz over 2 s
}

INSTANTIATE_TEST_SUITE_P(AllKinds, GpsFault,
                         ::testing::Values(FaultKind::kBias, FaultKind::kGain, FaultKind::kStuck,
                                           FaultKind::kDrift, FaultKind::kNoise,
                                           FaultKind::kDropout));

// A fault added at run time acts like a scenario fault: on the readings and, through them, on
// the controller; ClearFaults removes it.
TEST(RunTimeFault, AddFaultEqualsAScenarioFaultAndClearRemovesIt) {
  const SimulationConfig scenario_fault = WithFault(Component::kIrFront, FaultKind::kBias);
  SimulationConfig clean = scenario_fault;
  clean.faults.clear();
  const auto initial = InitialStates(clean);
  SimulatedVehicle with(scenario_fault, 1, initial[1]), added(clean, 1, initial[1]);
  added.AddFault(scenario_fault.faults[0]);
  const RoadProfile road(clean.road);
  for (int k = 0; k < 500; ++k) {
    const double t = k * 0.01;
    const SensorSample& a = with.Sense(k, t, 0.2, 0.5, 0.5);
    const SensorSample& b = added.Sense(k, t, 0.2, 0.5, 0.5);
    ASSERT_EQ(a.ir_front_m, b.ir_front_m) << t;
    ASSERT_EQ(with.Control(0.5), added.Control(0.5)) << t;  // the controller sees the fault
    with.Advance(road);
    added.Advance(road);
  }
  added.ClearFaults(Component::kIrFront);
  SimulatedVehicle none(clean, 1, initial[1]);
  for (int k = 0; k < 10; ++k) {
    const double t = 3.0 + k * 0.01;  // inside the fault's window [2, 4)
    EXPECT_NEAR(
        added.Sense(k, t, 0.2, 0.5, 0.5).ir_front_m - none.Sense(k, t, 0.2, 0.5, 0.5).ir_front_m,
        0.0, 0.05);
  }
  FaultSpec wrong = scenario_fault.faults[0];
  wrong.vehicle = 2;
  EXPECT_THROW(added.AddFault(wrong), InvalidArgument);
  SimulatedVehicle leader(clean, 0, initial[0]);
  FaultSpec front_of_leader = scenario_fault.faults[0];
  front_of_leader.vehicle = 0;  // the leader has no front IR
  EXPECT_THROW(leader.AddFault(front_of_leader), InvalidArgument);
}

TEST(FaultSpec, StuckWithAValueHoldsThatValue) {
  ScalarFaultChain chain;
  FaultSpec f;
  f.kind = FaultKind::kStuck;
  f.value = 0.42;
  f.start_s = 1.0;
  chain.Add(f);
  EXPECT_EQ(chain.Apply(0.1, 0.5, 0.0, NAN), 0.1);
  EXPECT_EQ(chain.Apply(0.2, 1.5, 0.0, NAN), 0.42);
}

}  // namespace
}  // namespace fdi::sim
