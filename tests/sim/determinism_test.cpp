#include <gtest/gtest.h>

#include <cstring>

#include "test_scenarios.hpp"

namespace fdi::sim {
namespace {

// Bitwise equality (NaN == NaN) of every double a frame holds.
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectIdentical(const Frame& a, const Frame& b) {
  ASSERT_EQ(a.tick, b.tick);
  for (size_t i = 0; i < a.samples.size(); ++i) {
    const SensorSample &x = a.samples[i], &y = b.samples[i];
    for (auto [p, q] : {std::pair{x.ir_front_m, y.ir_front_m},
                        {x.ir_rear_m, y.ir_rear_m},
                        {x.wheel_left_rad_s, y.wheel_left_rad_s},
                        {x.wheel_right_rad_s, y.wheel_right_rad_s},
                        {x.gyro_rad_s, y.gyro_rad_s},
                        {x.accel_m_s2, y.accel_m_s2},
                        {x.gps_lat_deg, y.gps_lat_deg},
                        {x.gps_lon_deg, y.gps_lon_deg}}) {
      ASSERT_TRUE(SameBits(p, q)) << "tick " << a.tick << " vehicle " << i;
    }
    ASSERT_TRUE(SameBits(a.truth[i].position_m, b.truth[i].position_m));
    ASSERT_TRUE(SameBits(a.truth[i].x_m, b.truth[i].x_m));
  }
  for (size_t j = 0; j < a.roadside_gap_m.size(); ++j) {
    ASSERT_TRUE(SameBits(a.roadside_gap_m[j], b.roadside_gap_m[j]));
  }
}

SimulationConfig Busy() {
  SimulationConfig c = testing::PaperConfig(4, 20.0, 99);
  c.leader_profile = {{SpeedProfileSegment::Kind::kSinusoid, 2.0, 10.0, 0.05, 4.0}};
  c.road = {RoadArc{1.0, 2.0, 0.3}};
  c.faults = {FaultSpec{2, Component::kGps, FaultKind::kNoise, 0.5, 3.0, 9.0},
              FaultSpec{1, Component::kEncoderLeft, FaultKind::kDropout, std::nullopt, 5.0, 6.0}};
  return c;
}

TEST(Determinism, SameSeedGivesBitIdenticalFrames) {
  PlatoonSimulator a(Busy()), b(Busy());
  while (!a.done()) {
    const Frame& fa = a.Step();
    const Frame& fb = b.Step();
    ExpectIdentical(fa, fb);
  }
  EXPECT_TRUE(b.done());
}

TEST(Determinism, OtherSeedGivesOtherNoise) {
  SimulationConfig c = Busy();
  c.seed = 100;
  PlatoonSimulator a(Busy()), b(c);
  const Frame fa = a.Step();
  const Frame& fb = b.Step();
  EXPECT_NE(fa.samples[1].ir_front_m, fb.samples[1].ir_front_m);
  EXPECT_EQ(fa.truth[1].position_m, fb.truth[1].position_m);  // same start, other noise
}

}  // namespace
}  // namespace fdi::sim
