// Planar kinematics (eq. 3–7, θ from east), GPS from WGS-84 radii (eq. 8–9 corrected), and
// the leader's reference-speed profiles.
#include <gtest/gtest.h>

#include <cmath>

#include "fdi/sim/local_tangent_plane.hpp"
#include "test_scenarios.hpp"

namespace fdi::sim {
namespace {

TEST(LocalTangentPlane, RadiiAndRoundTrip) {
  // WGS-84 at 45° (geodesy tables): N = 6 388 838.29 m (prime vertical), M = 6 367 381.82 m
  // (meridian).
  const LocalTangentPlane at45(45.0, 0.0);
  EXPECT_NEAR(at45.prime_vertical_radius_m(), 6388838.29, 0.01);
  EXPECT_NEAR(at45.meridian_radius_m(), 6367381.82, 0.01);
  const LocalTangentPlane p(45.75, 21.23);
  double lat, lon, e, n;
  p.ToLatLon(123.4, -56.7, &lat, &lon);
  EXPECT_GT(lon, 21.23);  // east is +longitude
  EXPECT_LT(lat, 45.75);  // south is −latitude
  p.ToEastNorth(lat, lon, &e, &n);
  EXPECT_NEAR(e, 123.4, 1e-8);
  EXPECT_NEAR(n, -56.7, 1e-8);
  // One degree of latitude is M·π/180 metres.
  p.ToEastNorth(46.75, 21.23, &e, &n);
  EXPECT_NEAR(n, p.meridian_radius_m() * M_PI / 180.0, 1e-6);
}

TEST(Kinematics, StraightRoadAtAHeadingMovesAlongIt) {
  SimulationConfig c = testing::PaperConfig(2, 10.0);
  c.noise = NoiseParams{0, 0, 0, 0, 0, 0, 10};
  c.platoon.origin.heading_deg = 30.0;
  Frame last;
  testing::RunSimulation(c, [&](const Frame& f) { last = f; });
  const VehicleTruth& t = last.truth[0];
  EXPECT_NEAR(t.x_m, t.position_m * std::cos(M_PI / 6), 1e-9);
  EXPECT_NEAR(t.y_m, t.position_m * std::sin(M_PI / 6), 1e-9);
  EXPECT_NEAR(t.heading_rad, M_PI / 6, 1e-15);
  EXPECT_NEAR(last.samples[0].wheel_left_rad_s, last.samples[0].wheel_right_rad_s, 1e-12);
}

// A quarter circle of radius R to the left: heading +90°, displacement (R, R) over the arc,
// ω_R > ω_L with r(ω_R − ω_L)/d = ω = v/R, and the gyro reads ω.
TEST(Kinematics, LeftArcTurnsCounterClockwise) {
  const double radius = 2.0, arc_start = 0.5;
  SimulationConfig c = testing::PaperConfig(2, 25.0);
  c.noise = NoiseParams{0, 0, 0, 0, 0, 0, 10};
  c.road = {RoadArc{arc_start, M_PI / 2 * radius, 1.0 / radius}};
  double x_start = NAN, y_start = NAN;
  bool checked_turn = false;
  Frame last;
  testing::RunSimulation(c, [&](const Frame& f) {
    const VehicleTruth& t = f.truth[0];
    if (std::isnan(x_start) && t.position_m >= arc_start) {
      // Still on the straight (heading 0) within this tick: step back to the arc's start.
      x_start = t.x_m - (t.position_m - arc_start);
      y_start = t.y_m;
    }
    if (!checked_turn && t.position_m > arc_start + 1.0) {
      const double omega = t.speed_m_s / radius;
      EXPECT_NEAR(t.yaw_rate_rad_s, omega, 1e-9);
      EXPECT_NEAR(f.samples[0].gyro_rad_s, omega, 1e-9);
      EXPECT_GT(t.wheel_right_rad_s, t.wheel_left_rad_s);
      EXPECT_NEAR(c.platoon.wheel_radius_m * (t.wheel_right_rad_s - t.wheel_left_rad_s) /
                      c.platoon.wheelbase_m,
                  omega, 1e-9);
      checked_turn = true;
    }
    last = f;
  });
  ASSERT_TRUE(checked_turn);
  const VehicleTruth& t = last.truth[0];
  // The arc's ends fall inside a 1 ms substep: up to κ·v·h = 1e-4 rad of heading error.
  EXPECT_NEAR(t.heading_rad, M_PI / 2, 1e-4);
  // After the arc the road runs north: x stays at x_start + R.
  EXPECT_NEAR(t.x_m, x_start + radius, 5e-4);
  const double beyond = t.position_m - arc_start - M_PI / 2 * radius;
  EXPECT_NEAR(t.y_m, y_start + radius + beyond, 5e-4);
}

TEST(ReferenceProfile, RaisedCosineDipStepAndSinusoid) {
  using Kind = SpeedProfileSegment::Kind;
  const ReferenceProfile dip(0.2, {{Kind::kSpeedDip, 67.0, 4.0, 0.1, 0.0}});
  EXPECT_DOUBLE_EQ(dip.SpeedAt(66.9), 0.2);
  EXPECT_NEAR(dip.SpeedAt(67.0), 0.2, 1e-15);
  EXPECT_NEAR(dip.SpeedAt(69.0), 0.1, 1e-15);  // deepest at mid-dip
  EXPECT_NEAR(dip.SpeedAt(68.0), 0.15, 1e-15);
  EXPECT_NEAR(dip.SpeedAt(71.0), 0.2, 1e-15);
  EXPECT_DOUBLE_EQ(dip.SpeedAt(80.0), 0.2);
  const ReferenceProfile step(0.2, {{Kind::kStep, 10.0, 0.0, 0.05, 0.0}});
  EXPECT_DOUBLE_EQ(step.SpeedAt(9.99), 0.2);
  EXPECT_DOUBLE_EQ(step.SpeedAt(10.0), 0.25);
  const ReferenceProfile sine(0.2, {{Kind::kSinusoid, 5.0, 8.0, 0.03, 4.0}});
  EXPECT_NEAR(sine.SpeedAt(6.0), 0.23, 1e-15);
  EXPECT_NEAR(sine.SpeedAt(8.0), 0.17, 1e-15);
  EXPECT_DOUBLE_EQ(sine.SpeedAt(13.5), 0.2);
}

}  // namespace
}  // namespace fdi::sim
