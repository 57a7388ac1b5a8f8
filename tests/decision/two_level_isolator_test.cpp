// TwoLevelIsolator (DESIGN §6): a system alarm and its candidates' component flags give one
// diagnosis; no signature within the decision wait is an actuator (provisional: a signature
// completed later in the window is a correction of its own); every residual in alarm is the
// leader; flags without a system alarm are diagnosed once their signature holds. Across outages:
// the window, the decision wait and the settle count only frames with every vehicle's data; a
// transient residual blind over the onset is matched without it, by direction.
#include "fdi/decision/two_level_isolator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fdi/decision/component_signature.hpp"
#include "fdi/pipeline/pipeline_options.hpp"

namespace fdi::decision {
namespace {

using residual::kR1IrFront;
using residual::kR2WheelGyro;
using residual::kR3RightIncrement;
using residual::kR4LeftIncrement;
using residual::kR5Gps;

constexpr double kT = 0.01;

class IsolatorTest : public ::testing::Test {
 protected:
  // Three vehicles; r1 isolates follower 1, r2 follower 2. The sensors are weighed against
  // the alarms' size with σ_B of 0.5 s blocks (a residual level of 0.1 m/s excludes each one
  // within 0.8 s of quiet).
  IsolatorTest() : iso_(3, {1, 2}, {"r1", "r2"}, IsolatorOptions{}) {
    std::vector<VehicleLoop> loops(3);
    loops[0].has_front = false;
    loops[2].has_rear = false;
    iso_.SetExclusion(SensorExclusion(loops, {0.0013, 0.014, 0.0019, 0.0019, 0.0078, 0.0013},
                                      std::array<BlockCusumOptions, 6>{}, 2.0));
  }

  // Steps from t_ to `until` (exclusive), with `active` system alarms at level_.
  void StepUntil(double until) {
    for (; t_ < until - 1e-9; t_ += kT) {
      std::vector<double> levels(active_.size());
      for (size_t j = 0; j < active_.size(); ++j) levels[j] = active_[j] ? level_ : 0.0;
      iso_.Step(t_, active_, levels, &events_);
    }
  }
  void RaiseSystem(int channel) {
    active_[channel] = true;
    iso_.OnSystemRaised(channel, t_);
  }
  std::vector<FdiEvent> Conclusions() const {
    std::vector<FdiEvent> d;
    for (const FdiEvent& e : events_) {
      if (IsDiagnosis(e.type)) d.push_back(e);
    }
    return d;
  }

  TwoLevelIsolator iso_;
  std::vector<bool> active_{false, false};
  double level_ = 0.1;  // r̄ of a raised channel [m/s]
  double t_ = 10.0;
  std::vector<FdiEvent> events_;
};

TEST_F(IsolatorTest, FlagsBeforeTheAlarmNameTheSensorAtOnce) {
  iso_.OnComponentFlag(1, kR1IrFront, true, t_);
  StepUntil(10.3);
  RaiseSystem(0);
  StepUntil(20.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].type, EventType::kDiagnosis);
  EXPECT_EQ(d[0].vehicle, 1);
  EXPECT_EQ(d[0].component, "ir_front");
  EXPECT_EQ(d[0].residual, "r1");
  EXPECT_EQ(d[0].spacing, 0);
  EXPECT_NEAR(d[0].t_s, 10.3, 1e-9) << "diagnosed on the alarm's step";
  EXPECT_NEAR(d[0].onset_s, 10.3, 1e-9);
}

TEST_F(IsolatorTest, NoSignatureWithinTheDecisionWaitIsTheFollowersActuator) {
  RaiseSystem(1);
  const double alarm = t_;
  StepUntil(20.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].vehicle, 2);
  EXPECT_EQ(d[0].component, "actuator");
  const double wait = iso_.options().decision_wait_s;
  EXPECT_GE(d[0].t_s, alarm + wait - 1e-9);
  EXPECT_LT(d[0].t_s, alarm + wait + kT + 1e-9);
  EXPECT_LE(d[0].t_s - d[0].onset_s, 1.5) << "within 1.5 s of the system alarm";
}

TEST_F(IsolatorTest, ASignatureCompletedWithinTheWaitIsNoActuator) {
  RaiseSystem(1);
  StepUntil(10.5);
  iso_.OnComponentFlag(2, kR2WheelGyro, true, t_);
  iso_.OnComponentFlag(2, kR3RightIncrement, true, t_);
  StepUntil(11.0);
  EXPECT_TRUE(Conclusions().empty()) << "R2 and R3 alone match no row";
  iso_.OnComponentFlag(2, kR5Gps, true, t_);
  StepUntil(20.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].type, EventType::kDiagnosis);
  EXPECT_EQ(d[0].component, "encoder_right");
}

TEST_F(IsolatorTest, ALaterSignatureCorrectsTheProvisionalActuatorDiagnosis) {
  RaiseSystem(1);
  const double alarm = t_;
  StepUntil(alarm + 2.0);
  ASSERT_EQ(Conclusions().size(), 1u);
  iso_.OnComponentFlag(1, kR1IrFront, true, t_);  // the other candidate's front IR
  StepUntil(20.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].component, "actuator");
  EXPECT_EQ(d[1].type, EventType::kDiagnosisCorrected);
  EXPECT_EQ(d[1].vehicle, 1);
  EXPECT_EQ(d[1].component, "ir_front");
  EXPECT_EQ(d[1].corrects_vehicle, 2);
  EXPECT_EQ(d[1].corrects_component, "actuator");
  EXPECT_NE(d[1].message.find("corrects"), std::string::npos) << d[1].message;
}

TEST_F(IsolatorTest, NoCorrectionAfterTheWindow) {
  RaiseSystem(1);
  const double alarm = t_;
  StepUntil(alarm + iso_.options().window_s + 0.5);
  iso_.OnComponentFlag(2, kR1IrFront, true, t_);
  StepUntil(alarm + 8.0);
  const auto d = Conclusions();
  ASSERT_FALSE(d.empty());
  EXPECT_EQ(d[0].component, "actuator");
  for (const FdiEvent& e : d) EXPECT_NE(e.type, EventType::kDiagnosisCorrected);
}

TEST_F(IsolatorTest, EveryResidualInAlarmIsTheLeader) {
  RaiseSystem(0);
  StepUntil(10.2);
  RaiseSystem(1);
  StepUntil(20.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].type, EventType::kDiagnosis);
  EXPECT_EQ(d[0].vehicle, 0);
  EXPECT_EQ(d[0].component, "actuator");
  EXPECT_NEAR(d[0].onset_s, 10.0, 1e-9) << "the first alarm";
  EXPECT_NE(d[0].message.find("every residual"), std::string::npos);
}

// Every residual crossing together with a follower's own signature behind each one (vehicle 1's
// front IR, vehicle 2's right encoder) is two faults, not the leader: what a monitor started
// mid-run sees when two faults are present at its first decision (it said "vehicle 0
// actuator" beside the two right diagnoses).
TEST_F(IsolatorTest, EveryResidualExplainedByItsOwnFollowerIsNoLeaderCase) {
  RaiseSystem(0);
  RaiseSystem(1);
  iso_.OnComponentFlag(1, kR1IrFront, true, t_);
  iso_.OnComponentFlag(2, kR2WheelGyro, true, t_);
  iso_.OnComponentFlag(2, residual::kR3RightIncrement, true, t_);
  StepUntil(10.3);
  iso_.OnComponentFlag(2, kR5Gps, true, t_);
  StepUntil(20.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 2u) << d.size();
  for (const FdiEvent& e : d) {
    EXPECT_EQ(e.type, EventType::kDiagnosis);
    EXPECT_NE(e.vehicle, 0) << e.message;
  }
  EXPECT_EQ(d[0].vehicle, 1);
  EXPECT_EQ(d[0].component, "ir_front");
  EXPECT_EQ(d[1].vehicle, 2);
  EXPECT_EQ(d[1].component, "encoder_right");
}

// One residual without a follower's signature keeps the leader case (vehicle 0 actuator): r1's
// follower (vehicle 1) has none, vehicle 2's right encoder explains r2 only.
TEST_F(IsolatorTest, EveryResidualInAlarmWithOneUnexplainedIsStillTheLeader) {
  RaiseSystem(0);
  RaiseSystem(1);
  iso_.OnComponentFlag(2, kR2WheelGyro, true, t_);
  iso_.OnComponentFlag(2, residual::kR3RightIncrement, true, t_);
  iso_.OnComponentFlag(2, kR5Gps, true, t_);
  StepUntil(20.0);
  bool leader = false;
  for (const FdiEvent& e : Conclusions()) {
    leader |= e.vehicle == 0 && e.component == "actuator";
  }
  EXPECT_TRUE(leader) << Conclusions().size();
}

// A leader fault reaches every residual with the same response: residuals raised further apart
// than the decision wait are two followers' faults (or one fault and the platoon's reaction),
// not the leader.
TEST_F(IsolatorTest, ResidualsRaisedFurtherApartThanTheWaitAreNoLeaderCase) {
  RaiseSystem(0);
  StepUntil(12.0);  // r1 alone for longer than the wait: vehicle 1 actuator
  RaiseSystem(1);
  StepUntil(20.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].vehicle, 1);
  EXPECT_EQ(d[0].component, "actuator");
  EXPECT_EQ(d[1].type, EventType::kDiagnosis);
  EXPECT_EQ(d[1].vehicle, 2);
  EXPECT_EQ(d[1].component, "actuator");
  for (const FdiEvent& e : d) EXPECT_NE(e.vehicle, 0);
}

TEST_F(IsolatorTest, FlagsWithoutASystemAlarmAreDiagnosedOnceTheyHold) {
  iso_.OnComponentFlag(2, kR5Gps, true, t_);
  StepUntil(10.9);
  EXPECT_TRUE(Conclusions().empty()) << "before component_settle_s";
  StepUntil(15.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].level, EventLevel::kComponent);
  EXPECT_EQ(d[0].vehicle, 2);
  EXPECT_EQ(d[0].component, "gps");
}

// Over a lossy network the system alarm can come after the component-only diagnosis of the
// same fault: it confirms it, and is no second diagnosis.
TEST_F(IsolatorTest, ALateSystemAlarmConfirmsTheComponentLevelDiagnosis) {
  iso_.OnComponentFlag(2, kR2WheelGyro, true, t_);
  iso_.OnComponentFlag(2, kR3RightIncrement, true, t_);
  iso_.OnComponentFlag(2, kR5Gps, true, t_);
  StepUntil(12.0);
  ASSERT_EQ(Conclusions().size(), 1u);
  EXPECT_EQ(Conclusions()[0].level, EventLevel::kComponent);
  RaiseSystem(1);
  StepUntil(20.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u) << "the system level repeated the diagnosis";
  EXPECT_EQ(d[0].component, "encoder_right");
}

TEST_F(IsolatorTest, TheSameConclusionIsNotRepeatedWithinTheWindow) {
  iso_.OnComponentFlag(1, kR1IrFront, true, t_);
  RaiseSystem(0);
  StepUntil(10.5);
  active_[0] = false;
  StepUntil(11.0);
  RaiseSystem(0);  // r1 again, same flags
  StepUntil(13.0);
  EXPECT_EQ(Conclusions().size(), 1u);
}

// Outages (Advance(t, false)): frames without every vehicle's data stop the evidence clock.
TEST_F(IsolatorTest, AnOutageBetweenTheFlagAndTheAlarmIsNotCountedInTheWindow) {
  iso_.OnComponentFlag(2, kR1IrFront, true, t_);  // vehicle 2: a candidate of r2 only
  StepUntil(10.5);
  for (; t_ < 16.5 - 1e-9; t_ += kT) {  // 6 s without data
    iso_.Advance(t_, false);
    iso_.Step(t_, active_, &events_);
  }
  StepUntil(17.0);
  RaiseSystem(1);  // 7 s after the flag in frame time, 1 s of evidence
  StepUntil(25.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].vehicle, 2);
  EXPECT_EQ(d[0].component, "ir_front") << "the window holds R1 (without the outage: actuator)";
}

TEST_F(IsolatorTest, NothingIsConcludedWhileTheDataIsMissing) {
  RaiseSystem(1);
  StepUntil(10.2);
  for (; t_ < 14.0 - 1e-9; t_ += kT) {
    iso_.Advance(t_, false);
    iso_.Step(t_, active_, &events_);
  }
  EXPECT_TRUE(Conclusions().empty()) << "the decision wait (1.3 s) counts frames with data only";
  StepUntil(15.5);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].component, "actuator");
  EXPECT_NEAR(d[0].t_s, 14.0 + 1.1, 0.02) << "the wait's remaining 1.1 s after the data is back";
  EXPECT_NEAR(d[0].onset_s, 10.0, 1e-9) << "the alarm's own time";
}

TEST_F(IsolatorTest, AnOutageLongerThanItsBoundNoLongerStopsTheClock) {
  RaiseSystem(1);
  for (; t_ < 30.0 - 1e-9; t_ += kT) {
    iso_.Advance(t_, false);
    iso_.Step(t_, active_, &events_);
  }
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u) << "a vehicle silent for good must not freeze the others' decisions";
  EXPECT_NEAR(d[0].t_s, 10.0 + 10.0 + 1.3, 0.02) << "max_outage_s 10, then the wait";
}

TEST_F(IsolatorTest, AnAlarmRaisedAfterWithheldDecisionsCountsItsWindowFromTheirStart) {
  iso_.OnComponentFlag(2, kR1IrFront, true, t_);
  StepUntil(16.0);  // the component level has diagnosed it (settle 1 s)
  const double withheld_from = iso_.evidence_clock() - 2.0;  // withheld since 14 s
  active_[1] = true;
  iso_.OnSystemRaised(1, t_, withheld_from);  // 6 s after the flag, 4 s after the hold began
  StepUntil(20.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u) << "the late system alarm confirms it (without withheld_from: a "
                             "second diagnosis, actuator)";
  EXPECT_EQ(d[0].component, "ir_front");
  EXPECT_EQ(d[0].level, EventLevel::kComponent);
}

// Right encoder reading low (gain 0.5), its onset inside an outage: R2 and R5 rise positive
// after it, R3 (transient: W = 2 s) could not see the step.
TEST_F(IsolatorTest, ATransientResidualBlindOverTheOnsetIsMatchedByDirection) {
  for (int r : {kR3RightIncrement, kR4LeftIncrement}) iso_.OnComponentBlind(2, r, t_);
  iso_.OnComponentFlag(2, kR2WheelGyro, true, t_, +1.07);
  iso_.OnComponentFlag(2, kR5Gps, true, t_, +0.034);
  StepUntil(10.1);
  RaiseSystem(1);
  StepUntil(11.0);
  EXPECT_TRUE(Conclusions().empty()) << "an exact signature may still complete in the wait";
  StepUntil(20.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].vehicle, 2);
  EXPECT_EQ(d[0].component, "encoder_right");
  EXPECT_NEAR(d[0].t_s, 10.1 + 1.3, 0.02)
      << "a decision wait after the alarm: after the first flag only when R3/R4 saw the onset";
}

TEST_F(IsolatorTest, TheLeftEncoderIsToldFromTheRightByR2AgainstR5) {
  for (int r : {kR3RightIncrement, kR4LeftIncrement}) iso_.OnComponentBlind(2, r, t_);
  iso_.OnComponentFlag(2, kR2WheelGyro, true, t_, -1.0);  // ω_L low: R2 = ω_L − ω_R … down
  iso_.OnComponentFlag(2, kR5Gps, true, t_, +0.03);       // v̂ low: R5 = GPS − v̂ up
  RaiseSystem(1);
  StepUntil(20.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].component, "encoder_left");
}

TEST_F(IsolatorTest, WithoutBlindnessAMissingResidualIsNoMatch) {
  iso_.OnComponentFlag(2, kR2WheelGyro, true, t_, +1.0);
  iso_.OnComponentFlag(2, kR5Gps, true, t_, +0.03);
  RaiseSystem(1);
  StepUntil(20.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u);
  // R3 could respond and did not: no encoder's signature; but R2 and R5 rose, so neither
  // encoder is excluded either. The front IR and the accelerometer are (R1, R3/R4 quiet at
  // 0.1 m/s), the gyro and the GPS cannot raise r2, and vehicle 2 (the last) has no rear IR.
  EXPECT_EQ(d[0].component, "undetermined");
  EXPECT_EQ(d[0].candidates,
            (std::vector<std::string>{"encoder_left", "encoder_right", "actuator"}));
  EXPECT_NE(d[0].message.find("still open: encoder_left, encoder_right, actuator"),
            std::string::npos)
      << d[0].message;
}

TEST_F(IsolatorTest, AnAlarmTooSmallToExcludeTheSensorsIsUndeterminedNotActuator) {
  // r1 at 3 mm/s: a front IR bias of 3 mm moves R1 by 1.2 σ_B (with the size margin), under
  // the 2k the sequential test detects, and the accelerometer R3/R4 by 1.6 σ_B: they cannot
  // be excluded. The encoders can, by R2 (0.18 rad/s, 6.5 σ_B), but only after 1.5 s of quiet:
  // still open at the decision wait; nothing is said when they are excluded later.
  level_ = 0.003;
  RaiseSystem(0);
  StepUntil(20.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].type, EventType::kDiagnosis);
  EXPECT_EQ(d[0].vehicle, 1);
  EXPECT_EQ(d[0].component, "undetermined");
  EXPECT_EQ(d[0].candidates,
            (std::vector<std::string>{"ir_front", "ir_rear", "encoder_left", "encoder_right",
                                      "accelerometer", "actuator"}));
}

TEST_F(IsolatorTest, TheSequentialTestCompletesASignatureOnceTheWaitHasPassed) {
  // An encoder gain at the limit: R2 and R3 over their thresholds, R5 only in its CUSUM. The
  // wait counts from the earlier of the alarm and the candidate's first flag: the onset was
  // no later than either.
  for (double alarm_after : {0.0, 0.5}) {
    TwoLevelIsolator iso(3, {1, 2}, {"r1", "r2"}, IsolatorOptions{});
    std::vector<FdiEvent> events;
    double t = 10.0;
    auto step_until = [&](double until) {
      for (; t < until - 1e-9; t += kT) iso.Step(t, {false, t >= 10.0 + alarm_after}, &events);
    };
    iso.OnComponentFlag(2, kR2WheelGyro, true, t, -1.0);
    iso.OnComponentFlag(2, kR3RightIncrement, true, t, +0.03);
    step_until(10.0 + alarm_after);
    iso.OnSystemRaised(1, t);
    step_until(10.5);
    iso.OnSequentialFlag(2, kR5Gps, true, t, -1);
    step_until(20.0);
    std::vector<FdiEvent> d;
    for (const FdiEvent& e : events) {
      if (IsDiagnosis(e.type)) d.push_back(e);
    }
    ASSERT_EQ(d.size(), 1u);
    EXPECT_EQ(d[0].type, EventType::kDiagnosis);
    EXPECT_EQ(d[0].component, "encoder_right");
    EXPECT_NEAR(d[0].t_s, 10.0 + iso.options().decision_wait_s, 0.011) << alarm_after;
  }
}

TEST_F(IsolatorTest, ASequentialFlagOfTheWrongDirectionCompletesNoSignature) {
  // R5 up with R2 down is neither encoder (right: both down; left: R2 up, R5 down... reading
  // high; a reading low flips both).
  iso_.OnComponentFlag(2, kR2WheelGyro, true, t_, -1.0);
  iso_.OnComponentFlag(2, kR3RightIncrement, true, t_, +0.03);
  iso_.OnSequentialFlag(2, kR5Gps, true, t_ + 0.5, +1);
  RaiseSystem(1);
  StepUntil(20.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].component, "undetermined");
}

TEST_F(IsolatorTest, ASequentialFlagStillUpFromBeforeTheWindowCompletesALateAlarm) {
  // A 1.5 cm front IR bias: R1's CUSUM rises in the first block, the system residual crosses
  // its threshold 7 s later (the adaptive threshold after a manoeuvre). The flag still up is
  // the same shift: ir_front, not undetermined.
  level_ = 0.015;
  iso_.OnSequentialFlag(1, kR1IrFront, true, t_, -1);
  StepUntil(t_ + 7.0);
  RaiseSystem(0);
  StepUntil(t_ + 5.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].component, "ir_front");
  EXPECT_EQ(d[0].type, EventType::kDiagnosis);
}

TEST_F(IsolatorTest, ASequentialFlagThatFellBeforeTheWindowDoesNotCount) {
  level_ = 0.003;  // too small to exclude any sensor within the window
  iso_.OnSequentialFlag(1, kR1IrFront, true, t_, -1);
  StepUntil(t_ + 1.0);
  iso_.OnSequentialFlag(1, kR1IrFront, false, t_, 0);
  StepUntil(t_ + 6.0);
  RaiseSystem(0);
  StepUntil(t_ + 5.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].component, "undetermined");
}

TEST_F(IsolatorTest, ALaterSequentialFlagCorrectsAnUndeterminedDiagnosis) {
  level_ = 0.003;
  RaiseSystem(0);
  const double alarm = t_;
  StepUntil(alarm + 2.0);
  iso_.OnSequentialFlag(1, kR1IrFront, true, t_, -1);
  StepUntil(20.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].component, "undetermined");
  EXPECT_EQ(d[1].type, EventType::kDiagnosisCorrected);
  EXPECT_EQ(d[1].component, "ir_front");
  EXPECT_EQ(d[1].corrects_vehicle, 1);
  EXPECT_EQ(d[1].corrects_component, "undetermined");
}

TEST_F(IsolatorTest, AResidualNotWatchedSinceTheAlarmExcludesNothing) {
  // R1's test had an empty block after the alarm (vehicle 1's IR refused): the front IR stays
  // open; with every other sensor excluded the conclusion is undetermined, not actuator.
  RaiseSystem(0);
  StepUntil(t_ + 0.3);
  iso_.OnSequentialGap(1, kR1IrFront, t_);
  StepUntil(20.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].component, "undetermined");
  EXPECT_EQ(d[0].candidates, (std::vector<std::string>{"ir_front", "actuator"}));
}

TEST_F(IsolatorTest, SensorsAreWeighedOverTheAlarmsLatestRaiseOnly) {
  // Raised at 3 mm/s (too small to exclude the IRs), cleared, raised again at 0.1 m/s 3 s
  // later: "undetermined" at the wait; the re-raise excludes every sensor only after a full
  // quiet time of its own (1 s), not at once on the earlier raise's quiet.
  level_ = 0.003;
  RaiseSystem(0);
  const double alarm = t_;
  StepUntil(alarm + 2.0);
  active_[0] = false;
  StepUntil(alarm + 3.0);
  level_ = 0.1;
  active_[0] = true;
  const double again = t_;
  StepUntil(alarm + 4.9);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].component, "undetermined");
  EXPECT_EQ(d[1].type, EventType::kDiagnosisCorrected);
  EXPECT_EQ(d[1].component, "actuator");
  EXPECT_EQ(d[1].corrects_component, "undetermined");
  EXPECT_NEAR(d[1].t_s, again + 1.0, 0.011);
}

TEST_F(IsolatorTest, AnAlarmClearedBeforeTheWaitConcludesNothing) {
  // A manoeuvre's alarm: the adaptive threshold catches up with the residual within 0.4 s.
  RaiseSystem(1);
  StepUntil(t_ + 0.4);
  active_[1] = false;
  StepUntil(20.0);
  EXPECT_TRUE(Conclusions().empty());
}

TEST_F(IsolatorTest, AComponentOnlyGyroAtTheLimitIsCompletedByItsTransientsSequentialFlags) {
  // A gyro bias of 0.1 rad/s: R2 over its threshold; R3 down and R4 up by (d/2)·b = 8 mm/s
  // for W, under their 0.02 m/s threshold but not under their CUSUMs.
  iso_.OnComponentFlag(1, kR2WheelGyro, true, t_, +0.48);
  StepUntil(t_ + 0.5);
  EXPECT_TRUE(Conclusions().empty()) << "R2 alone is no row";
  iso_.OnSequentialFlag(1, kR3RightIncrement, true, t_, -1);
  iso_.OnSequentialFlag(1, kR4LeftIncrement, true, t_, +1);
  const double complete = t_;
  StepUntil(20.0);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].level, EventLevel::kComponent);
  EXPECT_EQ(d[0].component, "gyro");
  EXPECT_NEAR(d[0].t_s, complete + iso_.options().component_settle_s, 0.011);
}

TEST_F(IsolatorTest, AComponentOnlyPartialSignatureIsUndeterminedThenCompleted) {
  // R2 alone (up) on vehicle 1: the left encoder reading high, the right one low, or the gyro.
  iso_.OnComponentFlag(1, kR2WheelGyro, true, t_, +0.6);
  const double rise = t_;
  StepUntil(rise + 5.5);
  auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].level, EventLevel::kComponent);
  EXPECT_EQ(d[0].component, "undetermined");
  EXPECT_EQ(d[0].candidates, (std::vector<std::string>{"encoder_left", "encoder_right", "gyro"}));
  EXPECT_NEAR(d[0].t_s, rise + iso_.options().window_s, 0.011) << "a window without a system alarm";
  // R4 up and R5 down in their CUSUMs: with R2 up, the left encoder reading high.
  iso_.OnSequentialFlag(1, kR4LeftIncrement, true, t_, +1);
  iso_.OnSequentialFlag(1, kR5Gps, true, t_, -1);
  StepUntil(rise + 7.0);
  d = Conclusions();
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[1].type, EventType::kDiagnosisCorrected);
  EXPECT_EQ(d[1].component, "encoder_left");
  EXPECT_EQ(d[1].corrects_component, "undetermined");
}

TEST_F(IsolatorTest, AnOnsetTransientBeforeTheFirstFixedFlagIsPartOfItsEpisode) {
  // A right encoder reading 5 % low: R3's CUSUM flags the onset's transient (down, for W) and
  // falls; R2 crosses its fixed threshold 1.3 s after it. R3's rise, 6.3 s before the
  // conclusion, is within a window of the episode's first flag: the left encoder, which
  // would move R4 and not R3, is no candidate.
  iso_.OnSequentialFlag(1, kR3RightIncrement, true, t_, -1);
  StepUntil(t_ + 1.3);
  iso_.OnComponentFlag(1, kR2WheelGyro, true, t_, +0.31);
  const double rise = t_;
  StepUntil(rise + 2.0);
  iso_.OnSequentialFlag(1, kR3RightIncrement, false, t_, 0);
  StepUntil(rise + 5.5);
  const auto d = Conclusions();
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].component, "undetermined");
  EXPECT_EQ(d[0].candidates, (std::vector<std::string>{"encoder_right", "gyro"}));
}

// Per tick: vehicle 1's residual samples of a fault from `onset` (noise-free): R2 at `r2`, R3
// and R4 moved by `r3`, `r4` for W = 2 s after it, R5 by `r5`.
struct FaultSamples {
  double onset, r2, r3, r4, r5;
  void Feed(TwoLevelIsolator* iso, double t) const {
    const bool on = t >= onset, transient = on && t < onset + 2.0;
    iso->OnResidualSample(1, kR1IrFront, t, 0.0);
    iso->OnResidualSample(1, kR2WheelGyro, t, on ? r2 : 0.0);
    iso->OnResidualSample(1, kR3RightIncrement, t, transient ? r3 : 0.0);
    iso->OnResidualSample(1, kR4LeftIncrement, t, transient ? r4 : 0.0);
    iso->OnResidualSample(1, kR5Gps, t, on ? r5 : 0.0);
    iso->OnResidualSample(1, residual::kR6IrRear, t, 0.0);
  }
};

TEST_F(IsolatorTest, TheLikelihoodTestNamesTheSensorAPartialSignatureLeavesOpen) {
  // The episode above with the residuals' samples: a right encoder 5 % low moves R2 by +0.3 rad/s,
  // R3 by −10 mm/s for W and R5 by +5 mm/s; a gyro of the same R2 moves R3 and R4 by ∓5 mm/s
  // (their mean not) and R5 not. Only R2 (and for the encoder R3's CUSUM) are flagged.
  for (bool encoder : {true, false}) {
    TwoLevelIsolator iso(3, {1, 2}, {"r1", "r2"}, IsolatorOptions{});
    iso.SetLikelihood(CandidateLikelihood(
        3, 0.033, pipeline::EvidenceNoiseFor(sim::NoiseParams{}, model::PlatoonParams{}, kT, 2.0)));
    const FaultSamples fault = encoder ? FaultSamples{12.0, 0.3, -0.010, 0.0, 0.005}
                                       : FaultSamples{12.0, 0.3, -0.005, 0.005, 0.0};
    std::vector<FdiEvent> events;
    for (double t = 5.0; t < 22.0; t += kT) {
      fault.Feed(&iso, t);
      if (encoder && std::abs(t - 12.5) < kT / 2) {
        iso.OnSequentialFlag(1, kR3RightIncrement, true, t, -1);
      }
      if (std::abs(t - 13.3) < kT / 2) iso.OnComponentFlag(1, kR2WheelGyro, true, t, +0.31);
      iso.Step(t, {false, false}, {0.0, 0.0}, &events);
    }
    std::vector<FdiEvent> d;
    for (const FdiEvent& e : events) {
      if (IsDiagnosis(e.type)) d.push_back(e);
    }
    ASSERT_EQ(d.size(), 1u) << (encoder ? "encoder" : "gyro");
    EXPECT_EQ(d[0].type, EventType::kDiagnosis);
    EXPECT_EQ(d[0].level, EventLevel::kComponent);
    EXPECT_EQ(d[0].vehicle, 1);
    EXPECT_EQ(d[0].component, encoder ? "encoder_right" : "gyro");
    EXPECT_NE(d[0].message.find("block means name"), std::string::npos) << d[0].message;
    // Once the signature has held for the settle: within 1.5 s of R2's flag.
    EXPECT_GE(d[0].t_s, 14.3 - 1e-9);
    EXPECT_LE(d[0].t_s, 14.8);
    EXPECT_NEAR(d[0].onset_s, 13.3, 1e-6);
  }
}

TEST_F(IsolatorTest, SequentialFlagsAloneNameNoVehicle) {
  iso_.OnSequentialFlag(1, kR1IrFront, true, t_, +1);
  StepUntil(20.0);
  EXPECT_TRUE(Conclusions().empty());
}

TEST(MatchSignatureAcrossBlindness, OnlyTransientBlindResidualsAreLeftOutAndSignsDecide) {
  using residual::Bit;
  const ResidualMask r2r5 = Bit(kR2WheelGyro) | Bit(kR5Gps);
  const ResidualMask blind34 = Bit(kR3RightIncrement) | Bit(kR4LeftIncrement);
  residual::ResidualDirection same{}, opposite{}, none{};
  same[kR2WheelGyro] = -1, same[kR5Gps] = -1;          // right encoder high
  opposite[kR2WheelGyro] = +1, opposite[kR5Gps] = -1;  // left encoder high
  EXPECT_EQ(MatchSignatureAcrossBlindness(r2r5, blind34, same), sim::Component::kEncoderRight);
  EXPECT_EQ(MatchSignatureAcrossBlindness(r2r5, blind34, opposite), sim::Component::kEncoderLeft);
  EXPECT_FALSE(MatchSignatureAcrossBlindness(r2r5, blind34, none)) << "no signs: left or right";
  EXPECT_FALSE(MatchSignatureAcrossBlindness(r2r5, 0, same)) << "nothing blind";
  EXPECT_EQ(MatchSignatureAcrossBlindness(Bit(kR2WheelGyro), blind34, none), sim::Component::kGyro)
      << "R5 is not transient: only the gyro's row holds R2 with R3/R4 left out";
  EXPECT_FALSE(MatchSignatureAcrossBlindness(Bit(kR3RightIncrement), Bit(kR4LeftIncrement), none))
      << "the accelerometer's R3/R4 last: R4 missing is no match";
  EXPECT_FALSE(MatchSignatureAcrossBlindness(0, blind34, none));
}

}  // namespace
}  // namespace fdi::decision
