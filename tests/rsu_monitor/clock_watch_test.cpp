// ClockWatch: a clock_fault alarm for a vehicle whose host clock steps (cleared kSettleS after
// its last step) or lies beyond kMaxHostOffsetS (cleared once back), nothing for drift or an
// offset that is large but constant.
#include "clock_watch.hpp"

#include <gtest/gtest.h>

#include <chrono>

namespace fdi::services {
namespace {

using decision::EventType;
using Clock = ClockWatch::Clock;

class ClockWatchTest : public ::testing::Test {
 protected:
  // Vehicle `v`'s answer with host offset `offset_s`, heard at `t` s after t0_.
  void Answer(int v, double offset_s, double t, double uncertainty_s = 0.0) {
    PeerClock p;
    p.uncertainty_ns = uncertainty_s * 1e9;
    p.vehicle = v;
    p.stratum = v == 0 ? 0 : 1;
    p.host_offset_ns = offset_s * 1e9;
    p.heard = t0_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t));
    peers_[static_cast<std::size_t>(v)] = p;
    watch_.Observe(peers_, 0.0, p.heard, &changes_);
  }
  int Count(EventType type, int vehicle) const {
    int n = 0;
    for (const auto& e : changes_) n += e.type == type && e.vehicle == vehicle;
    return n;
  }

  Clock::time_point t0_ = Clock::now();
  ClockWatch watch_{3};
  std::vector<PeerClock> peers_ = std::vector<PeerClock>(3);
  std::vector<decision::FdiEvent> changes_;
};

TEST_F(ClockWatchTest, AConstantOffsetAndDriftRaiseNothing) {
  // +1.5 s, drifting 500 ppm, answers every 0.5 s for a minute.
  for (int k = 0; k < 120; ++k) Answer(2, 1.5 + 500e-6 * 0.5 * k, 0.5 * k);
  EXPECT_TRUE(changes_.empty());
  EXPECT_FALSE(watch_.faulty(2));
}

TEST_F(ClockWatchTest, AStepRaisesAndClearsAfterItSettles) {
  double t = 0;
  for (; t < 5; t += 0.5) Answer(1, 0.3, t);
  for (; t < 20; t += 0.5) Answer(1, 1.3, t);  // a 1 s step at t = 5 s
  EXPECT_EQ(Count(EventType::kClockFault, 1), 1);
  EXPECT_EQ(Count(EventType::kClockRestored, 1), 1);
  ASSERT_GE(changes_.size(), 2u);
  EXPECT_EQ(changes_[0].level, decision::EventLevel::kCommunication);
  EXPECT_NE(changes_[0].message.find("stepped by +1.000 s"), std::string::npos)
      << changes_[0].message;
  EXPECT_FALSE(watch_.faulty(1));
}

TEST_F(ClockWatchTest, AnAgentsFirstAnswersConvergeWithoutAnAlarm) {
  // Under load its first estimate was 75 ms off; then it converged.
  Answer(2, 0.075, 0.0);
  for (double t = 0.5; t < 10; t += 0.5) Answer(2, 0.0, t);
  EXPECT_TRUE(changes_.empty());
}

TEST_F(ClockWatchTest, NoStepWithinTheAnswersUncertainties) {
  double t = 0;
  for (; t < 5; t += 0.5) Answer(1, 0.3, t);
  // ±40 ms: a change of 80 ms is within 50 ms + 40 ms; 100 ms more is not.
  Answer(1, 0.38, t, 0.04);
  EXPECT_TRUE(changes_.empty());
  Answer(1, 0.52, t + 0.5, 0.04);
  EXPECT_EQ(Count(EventType::kClockFault, 1), 1);
}

TEST_F(ClockWatchTest, StillRaisedWithinTheSettleTime) {
  for (double t = 0; t < 3; t += 0.5) Answer(1, 0.0, t);
  Answer(1, -0.2, 3.0);
  Answer(1, -0.2, 3.0 + ClockWatch::kSettleS - 1.0);
  EXPECT_TRUE(watch_.faulty(1));
  EXPECT_EQ(Count(EventType::kClockRestored, 1), 0);
}

TEST_F(ClockWatchTest, BeyondTheAllowedOffsetStaysRaisedUntilBack) {
  double t = 0;
  for (; t < 20; t += 0.5) Answer(0, 60.0, t);  // known at 60 s from the first answer
  EXPECT_EQ(Count(EventType::kClockFault, 0), 1);
  EXPECT_TRUE(watch_.faulty(0));
  EXPECT_NE(changes_[0].message.find("+60.000 s off the platoon clock"), std::string::npos)
      << changes_[0].message;
  for (; t < 40; t += 0.5) Answer(0, 0.01, t);  // stepped back in, then settled
  EXPECT_EQ(Count(EventType::kClockRestored, 0), 1);
  EXPECT_FALSE(watch_.faulty(0));
}

TEST_F(ClockWatchTest, TheSameAnswerIsNotAStepAndOthersAreApart) {
  Answer(1, 0.3, 0.0);
  watch_.Observe(peers_, 0.0, t0_ + std::chrono::seconds(1), &changes_);
  Answer(2, -0.3, 1.0);
  EXPECT_TRUE(changes_.empty());
}

}  // namespace
}  // namespace fdi::services
