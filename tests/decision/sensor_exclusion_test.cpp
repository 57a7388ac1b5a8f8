// PredictResponse inverts DESIGN §3.2's table (the f_i each sensor's fault gives) into the
// component residuals' shifts of §5; SensorExclusion's quiet time follows the CUSUM's delay.
#include "fdi/decision/sensor_exclusion.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fdi::decision {
namespace {

using residual::kR1IrFront;
using residual::kR2WheelGyro;
using residual::kR3RightIncrement;
using residual::kR4LeftIncrement;
using residual::kR5Gps;
using residual::kR6IrRear;
using sim::Component;

TEST(PredictResponse, InvertsTheTableOfHowSensorFaultsEnterTheLoop) {
  VehicleLoop loop;
  loop.front_gain_ratio = 2.0;  // k_{i−1} = 2 k_i
  loop.gain = 0.5;
  const double f = 0.04;
  // Front IR: f = m_{i−1} b.
  EXPECT_DOUBLE_EQ(PredictResponse(Component::kIrFront, f, loop, 2.0).shift[kR1IrFront], 0.02);
  // Rear IR: f = −b.
  EXPECT_DOUBLE_EQ(PredictResponse(Component::kIrRear, f, loop, 2.0).shift[kR6IrRear], -0.04);
  // Encoders: f = −Δv; the faulty wheel's ω moves by 2Δv/r; R5 = GPS − v̂ by −Δv.
  const auto right = PredictResponse(Component::kEncoderRight, f, loop, 2.0);
  EXPECT_NEAR(right.shift[kR2WheelGyro], 2.0 * 0.04 / 0.033, 1e-12);
  EXPECT_DOUBLE_EQ(right.shift[kR5Gps], 0.04);
  EXPECT_EQ(right.shift[kR3RightIncrement], 0.0) << "transient: not a steady shift";
  const auto left = PredictResponse(Component::kEncoderLeft, f, loop, 2.0);
  EXPECT_NEAR(left.shift[kR2WheelGyro], -2.0 * 0.04 / 0.033, 1e-12);
  // Accelerometer: b = k_i f, ∫a over W grows by b W.
  const auto accel = PredictResponse(Component::kAccelerometer, f, loop, 2.0);
  EXPECT_DOUBLE_EQ(accel.shift[kR3RightIncrement], -0.5 * 0.04 * 2.0);
  EXPECT_DOUBLE_EQ(accel.shift[kR4LeftIncrement], -0.5 * 0.04 * 2.0);
  // Neither the controller nor the bank uses the gyro or the GPS.
  EXPECT_FALSE(PredictResponse(Component::kGyro, f, loop, 2.0).enters_loop);
  EXPECT_FALSE(PredictResponse(Component::kGps, f, loop, 2.0).enters_loop);
  loop.has_front = false;
  EXPECT_FALSE(PredictResponse(Component::kIrFront, f, loop, 2.0).enters_loop);
}

TEST(SensorExclusion, QuietTimeIsThreeMeanDelaysOfTheCusumAtTheMarginedShift) {
  const std::array<double, residual::kComponentResidualCount> sigma{0.001, 0.01, 0.002,
                                                                    0.002, 0.006, 0.001};
  const BlockCusumOptions cusum;
  const SensorExclusion ex({VehicleLoop{}}, sigma, cusum, 2.0, 0.5);
  // f = 0.02: a 2 cm front IR bias, 10 σ_B after the margin.
  const double arl = CusumAverageRunLength(10.0, cusum.reference, cusum.threshold);
  EXPECT_NEAR(ex.QuietTimeToExclude(0, Component::kIrFront, 0.02, kR1IrFront),
              0.5 * (3.0 * arl + 1.0), 1e-12);
  // f = 0.003: 1.5 σ_B, under 2k: never.
  EXPECT_TRUE(std::isinf(ex.QuietTimeToExclude(0, Component::kIrFront, 0.003, kR1IrFront)));
  // A residual not in the sensor's response, and a sensor outside the loop: never.
  EXPECT_TRUE(std::isinf(ex.QuietTimeToExclude(0, Component::kIrFront, 0.02, kR6IrRear)));
  EXPECT_TRUE(std::isinf(ex.QuietTimeToExclude(0, Component::kGyro, 0.02, kR2WheelGyro)));
  EXPECT_TRUE(ex.CannotEnterLoop(0, Component::kGps));
  EXPECT_FALSE(ex.CannotEnterLoop(0, Component::kAccelerometer));
}

}  // namespace
}  // namespace fdi::decision
