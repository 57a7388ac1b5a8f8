// SensorFaultInjector: a fault changes exactly its component's reading as FaultKind says, the
// streams are drawn whether used or not (adding a fault shifts no other draw), and the same
// seed gives the same faulty readings.
#include "fdi/sim/sensor_fault_injector.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fdi::sim {
namespace {

SensorSample Healthy() {
  SensorSample s;
  s.ir_front_m = 0.5;
  s.ir_rear_m = 0.6;
  s.wheel_left_rad_s = 6.0;
  s.wheel_right_rad_s = 6.1;
  s.gyro_rad_s = 0.01;
  s.accel_m_s2 = -0.02;
  s.gps_lat_deg = 45.75;
  s.gps_lon_deg = 21.23;
  return s;
}

FaultSpec Fault(Component c, FaultKind k, std::optional<double> value, double start_s = 0.0) {
  FaultSpec f;
  f.component = c;
  f.kind = k;
  f.value = value;
  f.start_s = start_s;
  return f;
}

TEST(SensorFaultInjector, ScalarReadingNamesEachSensorsField) {
  SensorSample s;
  EXPECT_EQ(ScalarReading(&s, Component::kIrFront), &s.ir_front_m);
  EXPECT_EQ(ScalarReading(&s, Component::kIrRear), &s.ir_rear_m);
  EXPECT_EQ(ScalarReading(&s, Component::kEncoderLeft), &s.wheel_left_rad_s);
  EXPECT_EQ(ScalarReading(&s, Component::kEncoderRight), &s.wheel_right_rad_s);
  EXPECT_EQ(ScalarReading(&s, Component::kGyro), &s.gyro_rad_s);
  EXPECT_EQ(ScalarReading(&s, Component::kAccelerometer), &s.accel_m_s2);
  EXPECT_EQ(ScalarReading(&s, Component::kGps), nullptr);
  EXPECT_EQ(ScalarReading(&s, Component::kActuator), nullptr);
}

TEST(SensorFaultInjector, AFaultChangesOnlyItsComponentFromItsStart) {
  SensorFaultInjector f(1, 2);
  EXPECT_TRUE(f.empty());
  f.Add(Fault(Component::kEncoderRight, FaultKind::kGain, 0.5, 10.0));
  EXPECT_FALSE(f.empty());
  SensorSample s = Healthy();
  f.ApplyTo(&s, 9.99);
  EXPECT_EQ(s.wheel_right_rad_s, 6.1) << "not active yet";
  s = Healthy();
  f.ApplyTo(&s, 10.0);
  EXPECT_DOUBLE_EQ(s.wheel_right_rad_s, 3.05);
  const SensorSample h = Healthy();
  EXPECT_EQ(s.ir_front_m, h.ir_front_m);
  EXPECT_EQ(s.ir_rear_m, h.ir_rear_m);
  EXPECT_EQ(s.wheel_left_rad_s, h.wheel_left_rad_s);
  EXPECT_EQ(s.gyro_rad_s, h.gyro_rad_s);
  EXPECT_EQ(s.accel_m_s2, h.accel_m_s2);
  EXPECT_EQ(s.gps_lat_deg, h.gps_lat_deg);
  f.Clear(Component::kEncoderRight);
  EXPECT_TRUE(f.empty());
  s = Healthy();
  f.ApplyTo(&s, 11.0);
  EXPECT_EQ(s.wheel_right_rad_s, 6.1);
}

TEST(SensorFaultInjector, ADropoutIsNoReadingAndTheActuatorsIsNoCommand) {
  SensorFaultInjector f(1, 0);
  f.Add(Fault(Component::kGyro, FaultKind::kDropout, std::nullopt));
  f.Add(Fault(Component::kActuator, FaultKind::kDropout, std::nullopt));
  SensorSample s = Healthy();
  f.ApplyTo(&s, 1.0);
  EXPECT_TRUE(std::isnan(s.gyro_rad_s));
  EXPECT_EQ(f.Apply(Component::kActuator, 0.3, 1.0, 0.0), 0.0);
}

TEST(SensorFaultInjector, AddingAFaultShiftsNoOtherDrawAndTheSeedDecides) {
  // Noise faults on the accelerometer: the same draws with or without a fault elsewhere.
  SensorFaultInjector a(7, 1), b(7, 1), c(8, 1);
  for (SensorFaultInjector* f : {&a, &b, &c}) {
    f->Add(Fault(Component::kAccelerometer, FaultKind::kNoise, 0.1));
  }
  b.Add(Fault(Component::kIrFront, FaultKind::kNoise, 0.2));
  bool differs_by_seed = false;
  for (int k = 0; k < 100; ++k) {
    SensorSample sa = Healthy(), sb = Healthy(), sc = Healthy();
    a.ApplyTo(&sa, k * 0.01);
    b.ApplyTo(&sb, k * 0.01);
    c.ApplyTo(&sc, k * 0.01);
    ASSERT_EQ(sa.accel_m_s2, sb.accel_m_s2) << k;
    differs_by_seed |= sa.accel_m_s2 != sc.accel_m_s2;
  }
  EXPECT_TRUE(differs_by_seed);
}

}  // namespace
}  // namespace fdi::sim
