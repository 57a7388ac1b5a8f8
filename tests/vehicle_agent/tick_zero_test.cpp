#include "tick_zero.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace fdi::services {
namespace {

using Kind = StartVerdict::Kind;

// Paper C's run: 6000 ticks of 0.01 s at time-scale 10 → 6 s of wall clock.
const LocalRun kRun{10.0, 6000, 0.01};
constexpr std::int64_t kNow = 1'800'000'000'000;

// A fresh announcement by vehicle 0 of a tick 0 one second ahead, stamped and received now.
StartAnnouncement Fresh() {
  StartAnnouncement a;
  a.vehicle = 0;
  a.epoch_unix_ms = kNow + 1000;
  a.time_scale = 10.0;
  a.ticks = 6000;
  a.source_unix_ms = kNow - 2;
  a.received_unix_ms = kNow;
  return a;
}

TEST(TickZeroTest, RunWallMsIsTicksTimesPeriodOverTimeScale) {
  EXPECT_EQ(RunWallMs(kRun), 6000);
  EXPECT_EQ(RunWallMs({1.0, 100, 0.01}), 1000);
}

TEST(TickZeroTest, AFreshAnnouncementOfTheSameRunIsAdoptedSilently) {
  const StartVerdict v = CheckStart(Fresh(), kRun, kNow);
  EXPECT_EQ(v.kind, Kind::kAdopt);
  EXPECT_EQ(v.message, "");
}

TEST(TickZeroTest, AnotherTimeScaleIsRefusedNamingBoth) {
  StartAnnouncement a = Fresh();
  a.time_scale = 5.0;
  const StartVerdict v = CheckStart(a, kRun, kNow);
  EXPECT_EQ(v.kind, Kind::kRefuse);
  EXPECT_NE(v.message.find("time-scale 5, this agent at 10"), std::string::npos) << v.message;
}

TEST(TickZeroTest, ATickZeroFarAheadIsRefusedAsClocksApart) {
  StartAnnouncement a = Fresh();
  a.epoch_unix_ms = kNow + static_cast<std::int64_t>(kMaxStartLeadS * 1000) + 1;
  EXPECT_EQ(CheckStart(a, kRun, kNow).kind, Kind::kRefuse);
  a.epoch_unix_ms = kNow + static_cast<std::int64_t>(kMaxStartLeadS * 1000);
  EXPECT_NE(CheckStart(a, kRun, kNow).kind, Kind::kRefuse);
}

TEST(TickZeroTest, ARunAlreadyOverIsRefused) {
  StartAnnouncement a = Fresh();
  a.epoch_unix_ms = kNow - RunWallMs(kRun) - 1;
  const StartVerdict v = CheckStart(a, kRun, kNow);
  EXPECT_EQ(v.kind, Kind::kRefuse);
  EXPECT_NE(v.message.find("it is over"), std::string::npos) << v.message;
}

TEST(TickZeroTest, ALateJoinerAdoptsAndIsToldHowManyTicksItCatchesUp) {
  StartAnnouncement a = Fresh();
  a.epoch_unix_ms = kNow - 2500;  // 2.5 s of wall clock = 2500 ticks of 1 ms at time-scale 10
  const StartVerdict v = CheckStart(a, kRun, kNow);
  EXPECT_EQ(v.kind, Kind::kAdoptWithWarning);
  EXPECT_NE(v.message.find("catching up 2500 ticks"), std::string::npos) << v.message;
}

TEST(TickZeroTest, AnOffsetBetweenStampAndReceptionAboveTheBoundIsWarnedOf) {
  StartAnnouncement a = Fresh();
  a.source_unix_ms = kNow - kClockWarnMs;  // at the bound: no warning
  EXPECT_EQ(CheckStart(a, kRun, kNow).kind, Kind::kAdopt);
  a.source_unix_ms = kNow + 300;  // stamped 300 ms "after" it arrived: the clocks are apart
  const StartVerdict v = CheckStart(a, kRun, kNow);
  EXPECT_EQ(v.kind, Kind::kAdoptWithWarning);
  EXPECT_NE(v.message.find("300 ms later"), std::string::npos) << v.message;
}

TEST(TickZeroTest, ALateJoinersStoredAnnouncementIsNotTakenForAClockOffset) {
  StartAnnouncement a = Fresh();
  a.epoch_unix_ms = kNow - 1000;
  a.source_unix_ms = kNow - 2000;  // written by vehicle 0 1 s before its tick 0, kept for us
  const StartVerdict v = CheckStart(a, kRun, kNow);
  EXPECT_EQ(v.message.find("stamped"), std::string::npos) << v.message;
  EXPECT_NE(v.message.find("catching up"), std::string::npos) << v.message;
}

TEST(TickZeroTest, AnotherRunLengthIsWarnedOfNotRefused) {
  StartAnnouncement a = Fresh();
  a.ticks = 3000;
  const StartVerdict v = CheckStart(a, kRun, kNow);
  EXPECT_EQ(v.kind, Kind::kAdoptWithWarning);
  EXPECT_NE(v.message.find("3000 ticks, this agent 6000"), std::string::npos) << v.message;
}

// cdr_fuzzer: an announced tick 0 near −2^63 overflowed CheckStart's difference with now (UBSan).
TEST(TickZeroTest, AnAnnouncedTickZeroOutsideTwoThousandToThreeThousandIsRefused) {
  for (std::int64_t epoch : {std::numeric_limits<std::int64_t>::min(), std::int64_t{-1700000000000},
                             std::numeric_limits<std::int64_t>::max(), kNow / 1000}) {
    StartAnnouncement a = Fresh();
    a.epoch_unix_ms = epoch;
    const StartVerdict v = CheckStart(a, kRun, kNow);
    EXPECT_EQ(v.kind, Kind::kRefuse) << epoch;
    EXPECT_NE(v.message.find("not a time between 2000 and 3000"), std::string::npos) << v.message;
  }
}

// --epoch: a value that cannot be this run's tick 0 is refused before the agent
// makes its participant, with what is wrong; one that makes it wait or catch up is said.
TEST(TickZeroTest, AnEpochOutsideTwoThousandToThreeThousandIsRefused) {
  for (std::int64_t epoch :
       {std::int64_t{0}, std::int64_t{-5}, kNow / 1000, std::int64_t{9'223'372'036'854'775'807}}) {
    const StartVerdict v = CheckEpochOption(epoch, kRun, kNow);
    EXPECT_EQ(v.kind, Kind::kRefuse) << epoch;
    EXPECT_NE(v.message.find("between 2000 and 3000 in Unix milliseconds"), std::string::npos)
        << v.message;
  }
}

TEST(TickZeroTest, AnEpochWhoseRunIsOverIsRefused) {
  const StartVerdict v = CheckEpochOption(kNow - RunWallMs(kRun) - 1, kRun, kNow);
  EXPECT_EQ(v.kind, Kind::kRefuse);
  EXPECT_NE(v.message.find("it is over"), std::string::npos) << v.message;
  EXPECT_NE(CheckEpochOption(kNow - RunWallMs(kRun), kRun, kNow).kind, Kind::kRefuse);
}

TEST(TickZeroTest, AnEpochMoreThanADayAheadIsRefusedLessIsWaitedFor) {
  const auto day_ms = static_cast<std::int64_t>(kMaxEpochLeadS * 1000);
  EXPECT_EQ(CheckEpochOption(kNow + day_ms + 1, kRun, kNow).kind, Kind::kRefuse);
  const StartVerdict wait = CheckEpochOption(kNow + day_ms, kRun, kNow);
  EXPECT_EQ(wait.kind, Kind::kAdoptWithWarning);
  EXPECT_NE(wait.message.find("waiting for tick 0"), std::string::npos) << wait.message;
  EXPECT_EQ(CheckEpochOption(kNow + 3000, kRun, kNow).kind, Kind::kAdopt);
}

TEST(TickZeroTest, AnEpochJustPastIsAdoptedWithTheTicksToCatchUp) {
  const StartVerdict v = CheckEpochOption(kNow - 1000, kRun, kNow);
  EXPECT_EQ(v.kind, Kind::kAdoptWithWarning);
  EXPECT_NE(v.message.find("catching up 1000 ticks"), std::string::npos) << v.message;
}

TEST(WhyHostClockRefused, WithinTenSecondsNothingBeyondTheFigureAndTheHost) {
  EXPECT_FALSE(WhyHostClockRefused(9.999e9, 1e5, 0).has_value());
  EXPECT_FALSE(WhyHostClockRefused(-10e9, 1e5, 0).has_value());
  const auto ahead = WhyHostClockRefused(60e9, 1e5, 0);
  ASSERT_TRUE(ahead.has_value());
  EXPECT_NE(ahead->find("is 60.000 s ahead of the platoon clock (as vehicle 0's agent gives it, "
                        "±0.1 ms)"),
            std::string::npos)
      << *ahead;
  EXPECT_NE(ahead->find("the clock of host "), std::string::npos) << *ahead;
  const auto behind = WhyHostClockRefused(-11.5e9, 2e6, 2);
  ASSERT_TRUE(behind.has_value());
  EXPECT_NE(behind->find("is 11.500 s behind the platoon clock (as vehicle 2's agent gives it"),
            std::string::npos)
      << *behind;
}

}  // namespace
}  // namespace fdi::services
