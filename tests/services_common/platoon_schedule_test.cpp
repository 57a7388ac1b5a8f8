// PlatoonSchedule: tick k is written at epoch + k · period / time_scale; a tick more than
// kScheduleSkewS of wall clock ahead of that is refused (no agent of the run wrote it).
#include "fdi/services/platoon_schedule.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fdi/common/error.hpp"

namespace fdi::services {
namespace {

constexpr std::int64_t kEpoch = 1'800'000'000'000;  // 2027-01-15, Unix ms

TEST(PlatoonSchedule, TheTickDueFollowsTheEpochAndTheTimeScale) {
  PlatoonSchedule s(0.01);
  EXPECT_FALSE(s.known());
  s.Follow(kEpoch, 1.0);
  ASSERT_TRUE(s.known());
  EXPECT_EQ(s.DueTick(kEpoch), 0);
  EXPECT_EQ(s.DueTick(kEpoch + 1000), 100);  // 1 s of 0.01 s ticks
  EXPECT_EQ(s.DueTick(kEpoch + 1005), 100);  // between ticks: the last one due
  EXPECT_EQ(s.DueTick(kEpoch - 1000), -100);
  s.Follow(kEpoch, 5.0);
  EXPECT_EQ(s.DueTick(kEpoch + 1000), 500);
}

TEST(PlatoonSchedule, ATickIsAheadOnlyBeyondTheClockSkewAllowance) {
  PlatoonSchedule s(0.01);
  s.Follow(kEpoch, 2.0);
  const std::int64_t now = kEpoch + 10'000;  // tick 2000 due
  const auto allowance = static_cast<std::int64_t>(kScheduleSkewS * 2.0 / 0.01);
  EXPECT_EQ(s.LatestPossibleTick(now), 2000 + allowance);
  EXPECT_FALSE(s.Ahead(0, now));
  EXPECT_FALSE(s.Ahead(2000, now));
  EXPECT_FALSE(s.Ahead(2000 + allowance, now));
  EXPECT_TRUE(s.Ahead(2000 + allowance + 1, now));
  EXPECT_TRUE(s.Ahead(std::int64_t{1} << 60, now));
}

// A tick written after it was due is late by the difference, on the schedule's time scale.
TEST(PlatoonSchedule, HowLateATickWasWrittenIsMeasuredFromItsDueTime) {
  PlatoonSchedule s(0.01);
  s.Follow(kEpoch, 2.0);  // tick k due at epoch + k · 5 ms
  const std::int64_t epoch_ns = kEpoch * 1'000'000;
  EXPECT_NEAR(s.WrittenLateS(200, epoch_ns + 1'000'000'000), 0.0, 1e-9);  // tick 200 due at 1 s
  EXPECT_NEAR(s.WrittenLateS(200, epoch_ns + 1'512'000'000), 0.512, 1e-9);
  EXPECT_NEAR(s.WrittenLateS(200, epoch_ns + 900'000'000), -0.1, 1e-9);
}

TEST(PlatoonSchedule, BeforeTickZeroEveryTickOfTheRunIsAhead) {
  // A rogue publisher started before the agents writes ticks 0, 1, 2, …: the schedule, known
  // 3 s ahead of tick 0, refuses all of them.
  PlatoonSchedule s(0.01);
  s.Follow(kEpoch, 1.0);
  const std::int64_t now = kEpoch - 3000;
  EXPECT_TRUE(s.Ahead(0, now));
  EXPECT_LT(s.LatestPossibleTick(now), 0);
  EXPECT_FALSE(s.Ahead(s.LatestPossibleTick(now), now));
}

TEST(PlatoonSchedule, AnUnfollowableAnnouncementIsRefusedWithItsReason) {
  const auto nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(PlatoonSchedule::WhyNotFollowable(kEpoch, 1.0));
  const auto seconds = PlatoonSchedule::WhyNotFollowable(kEpoch / 1000, 1.0);
  ASSERT_TRUE(seconds);
  EXPECT_NE(seconds->find("not a time between 2000 and 3000"), std::string::npos) << *seconds;
  EXPECT_TRUE(PlatoonSchedule::WhyNotFollowable(std::numeric_limits<std::int64_t>::min(), 1.0));
  EXPECT_TRUE(PlatoonSchedule::WhyNotFollowable(kMaxEpochUnixMs + 1, 1.0));
  for (double scale : {0.0, -1.0, nan, std::numeric_limits<double>::infinity()}) {
    const auto why = PlatoonSchedule::WhyNotFollowable(kEpoch, scale);
    ASSERT_TRUE(why) << scale;
    EXPECT_NE(why->find("time scale"), std::string::npos) << *why;
  }
  PlatoonSchedule s(0.01);
  EXPECT_THROW(s.Follow(kEpoch, nan), InvalidArgument);
  EXPECT_FALSE(s.known());
  EXPECT_THROW(PlatoonSchedule(0.0), InvalidArgument);
  EXPECT_THROW(PlatoonSchedule(std::nan("")), InvalidArgument);
}

TEST(PlatoonSchedule, AHugeTimeScaleSaturatesInsteadOfOverflowing) {
  PlatoonSchedule s(1e-9);
  s.Follow(kMinEpochUnixMs, 1e300);
  EXPECT_EQ(s.LatestPossibleTick(kMaxEpochUnixMs), std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(s.DueTick(kMinEpochUnixMs - 1000), std::numeric_limits<std::int64_t>::min());
  EXPECT_FALSE(s.Ahead(std::numeric_limits<std::int64_t>::max(), kMaxEpochUnixMs));
}

TEST(PlatoonSchedule, TheAheadMessageNamesTheVehicleTheTickAndTheSchedule) {
  PlatoonSchedule s(0.01);
  s.Follow(kEpoch, 1.0);
  const std::string m = s.AheadMessage(1, "samples", 9999, kEpoch + 2000);
  EXPECT_NE(m.find("vehicle 1's samples wrote tick 9999"), std::string::npos) << m;
  EXPECT_NE(m.find("schedule is at tick 200"), std::string::npos) << m;
}

}  // namespace
}  // namespace fdi::services
