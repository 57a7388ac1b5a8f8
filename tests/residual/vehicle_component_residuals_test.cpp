// R1–R6 (DESIGN §5): analytically zero for healthy sensors (only noise remains, far below the
// thresholds), each sensor fault moves exactly the residuals of its signature row, and a
// refused reading never enters a filter.
#include "fdi/residual/vehicle_component_residuals.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fdi/decision/component_signature.hpp"
#include "fdi/sim/platoon_simulator.hpp"

namespace fdi::residual {
namespace {

constexpr double kThresholds[kComponentResidualCount] = {0.03, 0.3, 0.02, 0.02, 0.03, 0.03};

struct Peaks {
  std::array<double, kComponentResidualCount> before{}, after{};  // max |R̄| per vehicle 1
};

// Runs a 3-vehicle platoon (a curve and a speed change, so that every term is exercised) and
// records the peak filtered residuals of vehicle 1 before and after the fault onset.
Peaks RunVehicle1(std::optional<sim::FaultSpec> fault, double noise_scale = 1.0) {
  sim::SimulationConfig c;
  c.platoon = model::PlatoonParams::Uniform(3);
  c.duration_s = 30.0;
  c.seed = 21;
  c.road = {sim::RoadArc{2.0, 4.0, 0.25}};
  c.leader_profile = {{sim::SpeedProfileSegment::Kind::kSinusoid, 5.0, 20.0, 0.03, 8.0}};
  c.noise.ir_m *= noise_scale;
  if (fault) c.faults = {*fault};
  ComponentResidualOptions o;
  std::vector<VehicleComponentResiduals> v;
  for (int i = 0; i < 3; ++i) v.emplace_back(o, i > 0, i < 2);
  Peaks p;
  sim::PlatoonSimulator s(c);
  while (!s.done()) {
    const sim::Frame& f = s.Step();
    for (int i = 0; i < 3; ++i) {
      v[i].Step(f.samples[i], i > 0 ? f.roadside_gap_m[i - 1] : NAN,
                i < 2 ? f.roadside_gap_m[i] : NAN);
    }
    if (f.t_s < 5.0) continue;  // filters and windows filling
    for (int r = 0; r < kComponentResidualCount; ++r) {
      const auto& res = v[1].residuals()[r];
      if (!res.updated) continue;
      auto& peak = f.t_s < 15.0 ? p.before[r] : p.after[r];
      peak = std::max(peak, std::abs(res.value) / kThresholds[r]);
    }
  }
  return p;
}

TEST(ComponentResiduals, HealthySensorsStayFarBelowTheThresholds) {
  const Peaks p = RunVehicle1(std::nullopt);
  for (int r = 0; r < kComponentResidualCount; ++r) {
    EXPECT_LT(std::max(p.before[r], p.after[r]), 0.5) << ComponentResidualName(r);
    EXPECT_GT(std::max(p.before[r], p.after[r]), 0.0)
        << ComponentResidualName(r) << " never updated";
  }
}

// Without noise every residual is an identity of the kinematics: zero up to discretisation.
TEST(ComponentResiduals, AreIdenticallyZeroWithoutNoise) {
  sim::SimulationConfig c;
  c.platoon = model::PlatoonParams::Uniform(3);
  c.duration_s = 20.0;
  c.road = {sim::RoadArc{2.0, 4.0, 0.25}};
  c.leader_profile = {{sim::SpeedProfileSegment::Kind::kSinusoid, 3.0, 15.0, 0.03, 6.0}};
  c.noise = sim::NoiseParams{0, 0, 0, 0, 0, 0, 10};
  ComponentResidualOptions o;
  o.stuck_samples = 0;  // noise-free readings legitimately repeat
  o.gps_stuck_fixes = 0;
  VehicleComponentResiduals v(o, true, true);
  sim::PlatoonSimulator s(c);
  std::array<double, kComponentResidualCount> peak{};
  while (!s.done()) {
    const sim::Frame& f = s.Step();
    v.Step(f.samples[1], f.roadside_gap_m[0], f.roadside_gap_m[1]);
    for (int r = 0; r < kComponentResidualCount; ++r) {
      if (v.residuals()[r].updated && f.t_s > 3.0)
        peak[r] = std::max(peak[r], std::abs(v.residuals()[r].raw));
    }
  }
  EXPECT_LT(peak[kR1IrFront], 1e-12);
  EXPECT_LT(peak[kR6IrRear], 1e-12);
  EXPECT_LT(peak[kR2WheelGyro], 1e-9);
  // R3/R4: the trapezoid rule integrates a sampled acceleration whose engine lag bends it
  // between samples; over W = 2 s that leaves ~1e-4 m/s, under 1/40 of the 0.02 threshold.
  EXPECT_LT(peak[kR3RightIncrement], 5e-4);
  EXPECT_LT(peak[kR4LeftIncrement], 5e-4);
  // R5: the course over the last second lags on the curve.
  EXPECT_LT(peak[kR5Gps], 2e-3);
}

// A gap in the data (a vehicle out of radio range) on a tight curve: the first fixes after it
// must not take their course from a fix before the gap (another heading), which read the turn
// as a GPS error of several cm/s.
TEST(ComponentResiduals, R5AfterAGapOnACurveTakesNoCourseFromBeforeIt) {
  sim::SimulationConfig c;
  c.platoon = model::PlatoonParams::Uniform(3);
  c.duration_s = 30.0;
  c.road = {sim::RoadArc{2.5, 1.5708, 2.0}};  // a U-turn of 0.5 m radius at 0.2 m/s
  c.noise = sim::NoiseParams{0, 0, 0, 0, 0, 0, 10};
  ComponentResidualOptions o;
  o.stuck_samples = 0;
  o.gps_stuck_fixes = 0;
  for (double gap_s : {0.6, 1.5, 3.0}) {
    VehicleComponentResiduals v(o, true, true);
    sim::PlatoonSimulator s(c);
    double peak = 0.0;
    int updated_after = 0;
    // Vehicle 1 enters the turn at ≈ 16 s; its data is missing from 17 s for gap_s.
    while (!s.done()) {
      const sim::Frame& f = s.Step();
      if (f.t_s >= 17.0 && f.t_s < 17.0 + gap_s) continue;
      v.Step(f.samples[1], f.roadside_gap_m[0], f.roadside_gap_m[1]);
      const auto& r5 = v.residuals()[kR5Gps];
      if (r5.updated && f.t_s > 3.0) peak = std::max(peak, std::abs(r5.raw));
      if (r5.updated && f.t_s > 17.0 + gap_s && f.t_s < 17.0 + gap_s + 3.0) ++updated_after;
    }
    EXPECT_LT(peak, 0.01) << "gap " << gap_s << " s: R5 threshold 0.03 m/s";
    EXPECT_GT(updated_after, 10) << "R5 resumes once a baseline of fixes after the gap exists";
  }
}

struct SignatureCase {
  sim::Component component;
  sim::FaultKind kind;
  double value;
};

class ComponentSignature : public ::testing::TestWithParam<SignatureCase> {};

TEST_P(ComponentSignature, FaultMovesExactlyItsRow) {
  const SignatureCase& c = GetParam();
  sim::FaultSpec f;
  f.vehicle = 1;
  f.component = c.component;
  f.kind = c.kind;
  f.value = c.value;
  f.start_s = 15.0;
  const Peaks p = RunVehicle1(f);
  decision::ResidualMask fired = 0;
  for (int r = 0; r < kComponentResidualCount; ++r) {
    EXPECT_LT(p.before[r], 0.5) << ComponentResidualName(r);
    if (p.after[r] > 1.0) fired |= decision::Bit(r);
  }
  const auto match = decision::MatchSignature(fired);
  ASSERT_TRUE(match.has_value()) << "fired mask " << int(fired);
  EXPECT_EQ(*match, c.component) << "fired mask " << int(fired);
}

INSTANTIATE_TEST_SUITE_P(
    DesignRows, ComponentSignature,
    ::testing::Values(SignatureCase{sim::Component::kIrFront, sim::FaultKind::kBias, -0.08},
                      SignatureCase{sim::Component::kIrRear, sim::FaultKind::kBias, 0.08},
                      SignatureCase{sim::Component::kEncoderRight, sim::FaultKind::kGain, 0.5},
                      SignatureCase{sim::Component::kEncoderLeft, sim::FaultKind::kGain, 0.5},
                      SignatureCase{sim::Component::kGps, sim::FaultKind::kDrift, 0.1},
                      SignatureCase{sim::Component::kGyro, sim::FaultKind::kBias, 0.5},
                      SignatureCase{sim::Component::kAccelerometer, sim::FaultKind::kBias, 0.1}),
    [](const ::testing::TestParamInfo<SignatureCase>& info) {
      return std::string(sim::ComponentName(info.param.component));
    });

TEST(ComponentSignature, EveryRowDiffersFromEveryOther) {
  for (size_t a = 0; a < kMonitoredSensorTable.size(); ++a) {
    for (size_t b = a + 1; b < kMonitoredSensorTable.size(); ++b) {
      EXPECT_NE(kMonitoredSensorTable[a].signature, kMonitoredSensorTable[b].signature);
    }
  }
}

TEST(ComponentResiduals, RefusedReadingsNeverEnterAFilter) {
  ComponentResidualOptions o;
  VehicleComponentResiduals v(o, true, true);
  sim::SensorSample s;
  auto healthy = [&](int k) {
    s.tick = k;
    s.t_s = k * 0.01;
    s.ir_front_m = 0.5 + 1e-4 * (k % 7);
    s.ir_rear_m = 0.5 + 1e-4 * (k % 5);
    s.wheel_left_rad_s = s.wheel_right_rad_s = 0.2 / 0.033 + 1e-3 * (k % 3);
    s.gyro_rad_s = 1e-4 * (k % 4);
    s.accel_m_s2 = 1e-4 * (k % 6);
    s.gps_fresh = false;
  };
  for (int k = 0; k < 300; ++k) {
    healthy(k);
    v.Step(s, 0.5, 0.5);
  }
  const auto before = v.residuals();
  for (double bad : {std::nan(""), double(INFINITY), -double(INFINITY), 1e12}) {
    healthy(300);
    s.ir_front_m = s.wheel_left_rad_s = s.gyro_rad_s = s.accel_m_s2 = bad;
    v.Step(s, 0.5, 0.5);
    EXPECT_FALSE(v.residuals()[kR1IrFront].updated);
    EXPECT_FALSE(v.residuals()[kR2WheelGyro].updated);
    EXPECT_FALSE(v.residuals()[kR3RightIncrement].updated);
    EXPECT_TRUE(v.residuals()[kR6IrRear].updated);  // its sensors are fine
    EXPECT_EQ(v.residuals()[kR1IrFront].value, before[kR1IrFront].value);
    EXPECT_EQ(v.residuals()[kR2WheelGyro].value, before[kR2WheelGyro].value);
    EXPECT_NE(v.data_status(sim::Component::kIrFront), DataStatus::kValid);
    for (const auto& r : v.residuals()) EXPECT_TRUE(std::isfinite(r.value));
  }
  EXPECT_EQ(v.data_status(sim::Component::kGyro), DataStatus::kOutOfRange);
  // R3/R4 come back only once the window has refilled with clean samples (W = 2 s).
  int back_after = -1;
  for (int k = 301; k < 700 && back_after < 0; ++k) {
    healthy(k);
    v.Step(s, 0.5, 0.5);
    if (v.residuals()[kR3RightIncrement].updated) back_after = k - 300;
  }
  EXPECT_EQ(back_after, 201);
  EXPECT_EQ(v.data_status(sim::Component::kIrFront), DataStatus::kValid);
}

TEST(SensorValidator, ClassifiesReadings) {
  SensorValidator v(0.0, 5.0, 3);
  EXPECT_EQ(v.Check(1.0), DataStatus::kValid);
  EXPECT_EQ(v.Check(std::nan("")), DataStatus::kMissing);
  EXPECT_EQ(v.Check(INFINITY), DataStatus::kNonFinite);
  EXPECT_EQ(v.Check(-0.1), DataStatus::kOutOfRange);
  EXPECT_EQ(v.Check(2.0), DataStatus::kValid);
  EXPECT_EQ(v.Check(2.0), DataStatus::kValid);
  EXPECT_EQ(v.Check(2.0), DataStatus::kStuck);  // third identical reading
  EXPECT_EQ(v.Check(2.1), DataStatus::kValid);
  EXPECT_EQ(ToString(DataStatus::kOutOfRange), "out_of_range");
}

}  // namespace
}  // namespace fdi::residual
