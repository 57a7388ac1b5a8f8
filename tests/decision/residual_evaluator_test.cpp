// SystemResidualEvaluator: the adaptive threshold's inputs and memory, and every detector (DESIGN
// §6).
#include "fdi/decision/residual_evaluator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "fdi/common/error.hpp"
#include "fdi/geometric/monitor_bank.hpp"

namespace fdi::decision {
namespace {

geometric::ResidualBankDesign FollowerBank(int n) {
  model::PlatoonParams p = model::PlatoonParams::Uniform(n);
  return geometric::DesignMonitorBank(model::BuildMonitorModel(p));
}

// DESIGN §6: for the follower bank the uncertain inputs reaching r_j are I_j = {0, j}.
TEST(AdaptiveThreshold, InputsAreLeaderAndOwnVehicle) {
  const auto bank = FollowerBank(5);
  for (size_t j = 0; j < bank.channels.size(); ++j) {
    SystemResidualEvaluator ev(bank.channels[j], DetectorOptions{});
    EXPECT_EQ(ev.inputs(), (std::vector<int>{0, static_cast<int>(j) + 1})) << "channel " << j;
  }
}

// TA = θ with no excitation, rises with accelerations, and returns to θ once the window has
// passed (the max-hold forgets).
TEST(AdaptiveThreshold, FollowsTheInputAndForgetsAfterTheWindow) {
  const auto bank = FollowerBank(3);
  DetectorOptions o;
  SystemResidualEvaluator ev(bank.channels[0], o);
  Eigen::VectorXd O = Eigen::VectorXd::Zero(3);
  for (int k = 0; k < 100; ++k) EXPECT_DOUBLE_EQ(ev.Step(0.0, O, true, false).threshold, o.theta);
  O(1) = -0.05;  // own vehicle braking for 1 s
  double peak = 0.0;
  for (int k = 0; k < 100; ++k) peak = std::max(peak, ev.Step(0.0, O, true, false).threshold);
  EXPECT_GT(peak, o.theta * 1.2);
  O.setZero();
  for (int k = 0; k < 2000; ++k) ev.Step(0.0, O, true, false);
  EXPECT_NEAR(ev.output().threshold, o.theta, 1e-4);
  // Another follower's acceleration does not reach r1's threshold.
  SystemResidualEvaluator other(bank.channels[0], o);
  O(2) = -0.05;
  for (int k = 0; k < 100; ++k)
    EXPECT_DOUBLE_EQ(other.Step(0.0, O, true, false).threshold, o.theta);
}

TEST(Detectors, EachRaisesOnAStepAndStaysQuietOnZero) {
  const auto bank = FollowerBank(3);
  for (DetectorKind kind : kDetectorKinds) {
    DetectorOptions o;
    o.kind = kind;
    o.glr_sigma = 0.005;
    o.engine_tau_s = {0.2, 0.2, 0.2};
    SystemResidualEvaluator ev(bank.channels[0], o);
    const Eigen::VectorXd O = Eigen::VectorXd::Zero(3);
    for (int k = 0; k < 500; ++k)
      EXPECT_FALSE(ev.Step(0.0, O, true, false).alarm) << ToString(kind);
    int raised_after = -1;
    for (int k = 0; k < 300 && raised_after < 0; ++k) {
      if (ev.Step(0.08, O, true, false).alarm) raised_after = k;
    }
    EXPECT_GE(raised_after, 0) << ToString(kind);
    EXPECT_LT(raised_after, 100) << ToString(kind);
    EXPECT_EQ(ParseDetectorKind(ToString(kind)), kind);
  }
  EXPECT_FALSE(ParseDetectorKind("bayes").has_value());
}

// The one list of detectors: the command line's choices and the campaign files' messages come
// from it, each name parsing back to its detector.
TEST(Detectors, TheNamesListEveryDetectorOnceInOrder) {
  const std::vector<std::string> names = DetectorNames();
  ASSERT_EQ(names,
            (std::vector<std::string>{"adaptive", "fixed", "cusum", "glr", "lag_compensated"}));
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(ParseDetectorKind(names[i]), kDetectorKinds[i]) << names[i];
  }
  EXPECT_EQ(DetectorNameList(), "adaptive, fixed, cusum, glr or lag_compensated");
}

// A step μ of r with no excitation: r̄ (r̄ᶜ) = μ(1 − (1 − α)^k) k samples after it (α of the
// 0.5 s low-pass), above θ from the first k with (1 − α)^k < 1 − θ/μ, raised N_c − 1 samples
// later. The adaptive threshold and the lag-compensated one, both θ here, take exactly that.
TEST(Detectors, AStepIsRaisedAfterTheFilterRiseAndTheConfirmation) {
  const auto bank = FollowerBank(3);
  for (DetectorKind kind : {DetectorKind::kAdaptive, DetectorKind::kLagCompensated}) {
    for (double mu : {0.02, 0.08}) {
      DetectorOptions o;
      o.kind = kind;
      o.engine_tau_s = {0.2, 0.2, 0.2};
      SystemResidualEvaluator ev(bank.channels[0], o);
      const Eigen::VectorXd O = Eigen::VectorXd::Zero(3);
      for (int k = 0; k < 500; ++k) ev.Step(0.0, O, true, false);
      const double alpha = 1.0 - std::exp(-o.period_s / o.filter_s);
      const int above =
          static_cast<int>(std::ceil(std::log(1.0 - o.theta / mu) / std::log(1.0 - alpha) + 1e-9));
      const int expected = above + o.confirm_samples - 1;  // 1-based sample of the raise
      int raised = 0;
      for (int k = 1; k <= 400 && raised == 0; ++k) {
        if (ev.Step(mu, O, true, false).alarm) raised = k;
      }
      EXPECT_EQ(raised, expected) << ToString(kind) << " μ = " << mu;
    }
  }
}

// DESIGN §6: the lag's term is τ·d/dt of the response to the acceleration, so TC rises with a
// change of acceleration and forgets it one window later even while the acceleration lasts;
// the adaptive threshold, which bounds a relative error of the acceleration itself, stays up.
TEST(LagCompensated, ThresholdFollowsTheJerkNotTheAcceleration) {
  const auto bank = FollowerBank(3);
  DetectorOptions o;
  o.engine_tau_s = {0.2, 0.2, 0.2};
  DetectorOptions lag = o;
  lag.kind = DetectorKind::kLagCompensated;
  SystemResidualEvaluator adaptive(bank.channels[0], o), compensated(bank.channels[0], lag);
  Eigen::VectorXd O = Eigen::VectorXd::Zero(3);
  for (int k = 0; k < 100; ++k) {
    EXPECT_DOUBLE_EQ(compensated.Step(0.0, O, true, false).threshold, o.theta);
    adaptive.Step(0.0, O, true, false);
  }
  O(1) = -0.05;  // own vehicle braking, and braking on
  double peak = 0.0;
  for (int k = 0; k < 100; ++k) {
    peak = std::max(peak, compensated.Step(0.0, O, true, false).threshold);
    adaptive.Step(0.0, O, true, false);
  }
  EXPECT_GT(peak, o.theta * 1.05);
  for (int k = 0; k < 1000; ++k) {
    compensated.Step(0.0, O, true, false);
    adaptive.Step(0.0, O, true, false);
  }
  EXPECT_NEAR(compensated.output().threshold, o.theta, 1e-4);
  EXPECT_GT(adaptive.output().threshold, o.theta * 1.2);
}

// With nothing accelerating the lag term is zero: on the same noise the lag-compensated
// detector decides exactly as a fixed θ (its false alarms are a fixed threshold's, DESIGN §6).
// The accelerometers' own noise (σ 0.01 m/s², §7), differenced into the lag term, adds to r̄ᶜ
// less than θ/20 (0.0004 m/s here): the 6σ rule of θ still holds with it.
TEST(LagCompensated, OnNoiseAloneItIsAFixedThreshold) {
  const auto bank = FollowerBank(3);
  DetectorOptions fixed_o;
  fixed_o.kind = DetectorKind::kFixed;
  DetectorOptions lag_o = fixed_o;
  lag_o.kind = DetectorKind::kLagCompensated;
  lag_o.engine_tau_s = {0.2, 0.2, 0.2};
  SystemResidualEvaluator fixed(bank.channels[0], fixed_o), lag(bank.channels[0], lag_o);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.06);  // r̄'s σ ≈ 0.006 = θ/2: alarms
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(3);
  int alarms = 0;
  for (int k = 0; k < 200000; ++k) {
    const double r = noise(rng);
    const auto& a = fixed.Step(r, still, true, false);
    const auto& b = lag.Step(r, still, true, false);
    ASSERT_EQ(a.alarm, b.alarm) << "sample " << k;
    ASSERT_DOUBLE_EQ(a.filtered, b.filtered) << "sample " << k;
    alarms += a.transition == PersistenceCheck::Transition::kRaised;
  }
  EXPECT_GT(alarms, 0) << "the comparison saw no alarm";
  // r = 0, the accelerations pure accelerometer noise: what the compensation adds.
  SystemResidualEvaluator quiet(bank.channels[0], lag_o);
  std::normal_distribution<double> accel(0.0, 0.01);
  Eigen::VectorXd O(3);
  double sum2 = 0.0;
  const int samples = 100000;
  for (int k = 0; k < samples; ++k) {
    for (int i = 0; i < 3; ++i) O(i) = accel(rng);
    const double x = quiet.Step(0.0, O, true, false).filtered;
    if (k >= 1000) sum2 += x * x;
  }
  EXPECT_LT(std::sqrt(sum2 / (samples - 1000)), lag_o.theta / 20.0);
}

TEST(LagCompensated, RefusesAMissingOrBadEngineLag) {
  const auto bank = FollowerBank(3);
  DetectorOptions o;
  o.kind = DetectorKind::kLagCompensated;
  for (const std::vector<double>& tau : {std::vector<double>{}, {0.2, 0.2, 0.0}, {NAN, 0.2, 0.2}}) {
    o.engine_tau_s = tau;
    try {
      SystemResidualEvaluator ev(bank.channels[1], o);
      ADD_FAILURE() << "accepted " << tau.size() << " lags";
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("engine lag of input"), std::string::npos) << e.what();
    }
  }
  // The other detectors do not need it.
  o.kind = DetectorKind::kAdaptive;
  o.engine_tau_s.clear();
  EXPECT_NO_THROW(SystemResidualEvaluator(bank.channels[1], o));
}

}  // namespace
}  // namespace fdi::decision
