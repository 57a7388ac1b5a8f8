// Noise statistics of every sensor (DESIGN §7 σ) over a long fault-free run.
#include <gtest/gtest.h>

#include <cmath>

#include "fdi/sim/gaussian_noise.hpp"
#include "fdi/sim/local_tangent_plane.hpp"
#include "test_scenarios.hpp"

namespace fdi::sim {
namespace {

struct Stats {
  double sum = 0, sum2 = 0;
  int n = 0;
  void Add(double x) {
    sum += x;
    sum2 += x * x;
    ++n;
  }
  double mean() const { return sum / n; }
  double sigma() const { return std::sqrt(sum2 / n - mean() * mean()); }
};

// With N samples the sample mean has σ/√N spread and the sample σ about σ/√(2N): ±5σ/√N and
// ±6 % are far outside what chance produces, and far inside what a wrong σ would give.
void ExpectNoise(const Stats& s, double sigma, const char* what) {
  EXPECT_NEAR(s.mean(), 0.0, 5.0 * sigma / std::sqrt(s.n)) << what;
  EXPECT_NEAR(s.sigma(), sigma, 0.06 * sigma) << what;
}

TEST(SensorNoise, EverySensorHasTheConfiguredSigma) {
  SimulationConfig c = testing::PaperConfig(3, 100.0, 5);
  c.road = {RoadArc{0.0, 1000.0, 0.1}};  // a curve, so that the gyro sees a non-zero rate
  const NoiseParams& np = c.noise;
  Stats ir_front, ir_rear, wheel_left, wheel_right, gyro, accel, roadside, gps_speed;
  std::vector<double> last_e(3, NAN), last_n(3, NAN), last_t(3, NAN);
  const LocalTangentPlane plane(c.platoon.origin.lat_deg, c.platoon.origin.lon_deg);
  testing::RunSimulation(c, [&](const Frame& f) {
    for (int i = 0; i < 3; ++i) {
      const SensorSample& s = f.samples[i];
      const VehicleTruth& t = f.truth[i];
      if (i > 0) ir_front.Add(s.ir_front_m - f.true_gap_m[i - 1]);
      if (i < 2) ir_rear.Add(s.ir_rear_m - f.true_gap_m[i]);
      wheel_left.Add(s.wheel_left_rad_s - t.wheel_left_rad_s);
      wheel_right.Add(s.wheel_right_rad_s - t.wheel_right_rad_s);
      gyro.Add(s.gyro_rad_s - t.yaw_rate_rad_s);
      accel.Add(s.accel_m_s2 - t.accel_m_s2);
      if (s.gps_fresh) {
        double e, n;
        plane.ToEastNorth(s.gps_lat_deg, s.gps_lon_deg, &e, &n);
        if (!std::isnan(last_e[i])) {
          // Speed from two fixes minus the true speed over the same interval.
          const double dt = f.t_s - last_t[i];
          gps_speed.Add((e - last_e[i]) / dt - t.speed_m_s * std::cos(t.heading_rad));
        }
        last_e[i] = e;
        last_n[i] = n;
        last_t[i] = f.t_s;
      }
    }
    for (size_t j = 0; j < f.true_gap_m.size(); ++j)
      roadside.Add(f.roadside_gap_m[j] - f.true_gap_m[j]);
  });
  ExpectNoise(ir_front, np.ir_m, "ir_front");
  ExpectNoise(ir_rear, np.ir_m, "ir_rear");
  ExpectNoise(wheel_left, np.wheel_rad_s, "encoder_left");
  ExpectNoise(wheel_right, np.wheel_rad_s, "encoder_right");
  ExpectNoise(gyro, np.gyro_rad_s, "gyro");
  ExpectNoise(accel, np.accel_m_s2, "accelerometer");
  ExpectNoise(roadside, np.roadside_m, "roadside");
  // The speed over 0.1 s also includes the change of speed within it, which is tiny here;
  // 3 vehicles × 999 differences.
  EXPECT_EQ(gps_speed.n, 3 * 999);
  EXPECT_NEAR(gps_speed.sigma(), np.gps_speed_m_s, 0.08 * np.gps_speed_m_s);
}

TEST(GaussianNoise, StreamsAreIndependentAndReproducible) {
  GaussianNoise a(1, 0, 0), b(1, 0, 0), c(1, 0, 1), d(2, 0, 0);
  double corr = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double x = a.Next();
    ASSERT_EQ(x, b.Next());
    corr += x * c.Next();
    d.Next();
  }
  EXPECT_NEAR(corr / 20000, 0.0, 5.0 / std::sqrt(20000.0));
  GaussianNoise e(1, 0, 0), f(2, 0, 0);
  EXPECT_NE(e.Next(), f.Next());
}

}  // namespace
}  // namespace fdi::sim
