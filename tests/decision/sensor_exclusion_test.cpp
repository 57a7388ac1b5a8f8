// PredictResponse inverts DESIGN §3.2's table (the f_i each sensor's fault gives) into the
// component residuals' shifts of §5; SensorExclusion's quiet time follows the CUSUM's delay.
#include "fdi/decision/sensor_exclusion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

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

TEST(SensorExclusion, BlocksToDetectBoundTheCusumsMissProbability) {
  // n(shift − k) − 3.09√n ≥ h with k = 1, h = 5.
  EXPECT_EQ(BlocksToDetect(10.0, 1.0, 5.0), 1);  // 9 − 3.09 ≥ 5
  EXPECT_EQ(BlocksToDetect(6.5, 1.0, 5.0), 2);   // 5.5 − 3.09 < 5; 11 − 4.37 ≥ 5
  EXPECT_EQ(BlocksToDetect(1.5, 1.0, 5.0), 0);   // never within 20 blocks
  // Checked by simulation: a CUSUM on N(shift, 1) block means has risen after n blocks in
  // all but about 10⁻³ of the runs (here: none of 20 000 at shift 6.5, n = 2).
  std::mt19937 rng(3);
  std::normal_distribution<double> y(6.5, 1.0);
  int missed = 0;
  for (int run = 0; run < 20000; ++run) {
    double g = 0.0;
    for (int b = 0; b < 2; ++b) g = std::max(0.0, g + y(rng) - 1.0);
    missed += g < 5.0;
  }
  EXPECT_LE(missed, 20 * 2) << "10⁻³ of 20 000, with room for chance";
}

TEST(SensorExclusion, QuietTimeIsTheBlocksToDetectTheMarginedShiftAndOneMore) {
  const std::array<double, residual::kComponentResidualCount> sigma{0.001, 0.01,  0.002,
                                                                    0.002, 0.006, 0.001};
  const std::array<BlockCusumOptions, residual::kComponentResidualCount> cusum{};  // 0.5 s
  const SensorExclusion ex({VehicleLoop{}}, sigma, cusum, 2.0, 0.5);
  // f = 0.02: a 2 cm front IR bias, 10 σ_B after the margin: one block, and the one under way.
  EXPECT_DOUBLE_EQ(ex.QuietTimeToExclude(0, Component::kIrFront, 0.02, kR1IrFront), 1.0);
  // f = 0.013: 6.5 σ_B, two blocks.
  EXPECT_DOUBLE_EQ(ex.QuietTimeToExclude(0, Component::kIrFront, 0.013, kR1IrFront), 1.5);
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
