// LowPassFilter: the exact discretisation of τẏ = x − y (a step reaches 1 − e^{−t/τ}), no
// start-up transient, irregular steps through UpdateOver, and Reset.
#include "fdi/residual/low_pass_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fdi::residual {
namespace {

TEST(LowPassFilter, TheFirstUpdateTakesTheInputAsItIs) {
  LowPassFilter f(0.5, 0.01);
  EXPECT_FALSE(f.started());
  EXPECT_DOUBLE_EQ(f.Update(3.0), 3.0);
  EXPECT_TRUE(f.started());
}

TEST(LowPassFilter, AStepFollowsOneMinusExpOfMinusTOverTau) {
  const double tau = 0.5, dt = 0.01;
  LowPassFilter f(tau, dt);
  f.Update(0.0);
  for (int k = 1; k <= 200; ++k) {
    const double y = f.Update(1.0);
    EXPECT_NEAR(y, 1.0 - std::exp(-k * dt / tau), 1e-12) << k;
  }
}

TEST(LowPassFilter, UpdateOverAnIntervalEqualsAsManySteps) {
  LowPassFilter a(1.0, 0.1), b(1.0, 0.1);
  a.Update(0.0);
  b.Update(0.0);
  for (int k = 0; k < 3; ++k) a.Update(2.0);
  b.UpdateOver(2.0, 0.3);
  EXPECT_NEAR(a.value(), b.value(), 1e-12);
}

TEST(LowPassFilter, ResetForgetsTheState) {
  LowPassFilter f(0.5, 0.01);
  f.Update(5.0);
  f.Reset();
  EXPECT_FALSE(f.started());
  EXPECT_DOUBLE_EQ(f.Update(-1.0), -1.0);
}

}  // namespace
}  // namespace fdi::residual
