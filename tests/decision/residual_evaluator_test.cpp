// SystemResidualEvaluator: the adaptive threshold's inputs and memory, and every detector (DESIGN
// §6).
#include "fdi/decision/residual_evaluator.hpp"

#include <gtest/gtest.h>

#include <algorithm>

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
  for (DetectorKind kind :
       {DetectorKind::kAdaptive, DetectorKind::kFixed, DetectorKind::kCusum, DetectorKind::kGlr}) {
    DetectorOptions o;
    o.kind = kind;
    o.glr_sigma = 0.005;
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
  ASSERT_EQ(names, (std::vector<std::string>{"adaptive", "fixed", "cusum", "glr"}));
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(ParseDetectorKind(names[i]), kDetectorKinds[i]) << names[i];
  }
  EXPECT_EQ(DetectorNameList(), "adaptive, fixed, cusum or glr");
}

}  // namespace
}  // namespace fdi::decision
