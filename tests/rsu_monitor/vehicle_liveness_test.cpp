// VehicleLiveness: a vehicle that goes silent while the others go on is lost (one
// communication_lost), heard again it is restored; a global stall is no loss; a vehicle never
// heard is lost after the startup grace; duplicate sources and unknown ids are alarms.
#include "vehicle_liveness.hpp"

#include <gtest/gtest.h>

namespace fdi::services {
namespace {

using namespace std::chrono_literals;
using decision::EventType;
using Clock = VehicleLiveness::Clock;

class VehicleLivenessTest : public ::testing::Test {
 protected:
  // Every vehicle but `silent` publishes ticks at 100 Hz from `from` for `duration`.
  void Run(int silent, Clock::duration duration) {
    const auto end = now_ + duration;
    for (; now_ < end; now_ += 10ms, ++tick_) {
      for (int v = 0; v < 3; ++v) {
        if (v != silent) l_.Heard(v, tick_, now_, &changes_);
      }
      l_.Check(now_, &changes_);
    }
  }
  std::vector<EventType> Types() const {
    std::vector<EventType> t;
    for (const auto& e : changes_) t.push_back(e.type);
    return t;
  }
  VehicleLiveness l_{3, LivenessOptions{}};
  Clock::time_point now_ = Clock::now();
  std::int64_t tick_ = 0;
  std::vector<decision::FdiEvent> changes_;
};

TEST_F(VehicleLivenessTest, AVehicleSilentWhileTheOthersGoOnIsLostOnceAndRestoredOnReturn) {
  Run(-1, 2s);
  EXPECT_TRUE(changes_.empty());
  Run(1, 250ms);
  EXPECT_TRUE(changes_.empty()) << "lost before the 0.3 s silence timeout";
  Run(1, 200ms);
  ASSERT_EQ(changes_.size(), 1u);
  EXPECT_EQ(changes_[0].type, EventType::kCommunicationLost);
  EXPECT_EQ(changes_[0].vehicle, 1);
  EXPECT_EQ(changes_[0].level, decision::EventLevel::kCommunication);
  EXPECT_TRUE(l_.stale(1));
  EXPECT_FALSE(l_.stale(0));
  Run(1, 2s);
  EXPECT_EQ(changes_.size(), 1u) << "lost only once";
  Run(-1, 20ms);
  ASSERT_EQ(changes_.size(), 2u);
  EXPECT_EQ(changes_[1].type, EventType::kCommunicationRestored);
  EXPECT_EQ(changes_[1].vehicle, 1);
  EXPECT_FALSE(l_.stale(1));
}

// The sample that ends a silence says why it was silent (alarms under CPU load with
// no fault): the restoration names the cause, and the silences are counted by cause.
TEST_F(VehicleLivenessTest, TheRestorationSaysWhatTheSampleThatEndsTheSilenceShows) {
  Run(-1, 1s);
  const std::int64_t last = tick_ - 1;
  Run(1, 500ms);
  ASSERT_EQ(Types(), std::vector<EventType>{EventType::kCommunicationLost});
  // Its agent was stalled: the tick after its last one comes now, written 0.5 s late.
  SampleDelivery late;
  late.written_late_s = 0.5;
  late.latency_s = 0.001;
  l_.Heard(1, last + 1, now_, &changes_, late);
  ASSERT_EQ(changes_.size(), 2u);
  EXPECT_EQ(changes_[1].type, EventType::kCommunicationRestored);
  const std::string& m = changes_[1].message;
  EXPECT_NE(m.find("heard from again at tick " + std::to_string(last + 1) + " after 0.5"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("its agent was behind its schedule"), std::string::npos) << m;
  EXPECT_EQ(l_.silences(SilenceCause::kAgentBehind), 1u);
  // Silent again; this time its writer's numbers skipped: lost on the way.
  Run(-1, 1s);
  Run(1, 500ms);
  SampleDelivery lost;
  lost.written_late_s = 0.002;
  lost.lost = 50;
  l_.Heard(1, tick_, now_, &changes_, lost);
  EXPECT_NE(changes_.back().message.find("50 sample(s) its agent wrote meanwhile never arrived"),
            std::string::npos)
      << changes_.back().message;
  EXPECT_EQ(l_.silences(SilenceCause::kLostInDelivery), 1u);
  EXPECT_EQ(l_.silences(SilenceCause::kAgentBehind), 1u);
  // An ordinary sample of a heard vehicle is no silence's end, whatever it shows.
  l_.Heard(0, tick_, now_, &changes_, late);
  EXPECT_EQ(l_.silences(SilenceCause::kAgentBehind), 1u);
}

// The monitor sleeps until the next thing Check may find (no polling): a heard vehicle's
// silence timeout; at that deadline (the others gone on) the silent one is lost.
TEST_F(VehicleLivenessTest, TheNextDeadlineIsTheEarliestSilenceTimeout) {
  EXPECT_FALSE(l_.NextDeadline(now_).has_value()) << "no traffic yet";
  Run(-1, 1s);
  const auto last = now_ - 10ms;  // every vehicle's latest sample
  ASSERT_TRUE(l_.NextDeadline(now_).has_value());
  EXPECT_EQ(*l_.NextDeadline(now_), last + 300ms);
  Run(1, 150ms);  // vehicle 1 silent since `last`; the others go on
  EXPECT_EQ(*l_.NextDeadline(now_), last + 300ms);
  Run(1, 160ms);
  EXPECT_TRUE(l_.stale(1)) << "lost at its deadline";
  // The others' timeouts remain (0.3 s after their latest sample).
  EXPECT_EQ(*l_.NextDeadline(now_), now_ - 10ms + 300ms);
}

TEST_F(VehicleLivenessTest, AStallOfTheWholeMachineIsNoVehicleLoss) {
  Run(-1, 2s);
  // Nobody publishes for 1 s (< 4 timeouts): nobody went on, so nobody is lost.
  for (int k = 0; k < 100; ++k) {
    now_ += 10ms;
    l_.Check(now_, &changes_);
  }
  EXPECT_TRUE(changes_.empty());
  // Silent for more than four timeouts after that: lost, every one.
  now_ += 300ms;
  l_.Check(now_, &changes_);
  EXPECT_EQ(changes_.size(), 3u);
}

TEST_F(VehicleLivenessTest, AVehicleNeverHeardIsLostAfterTheStartupGrace) {
  Run(2, 4900ms);
  EXPECT_TRUE(changes_.empty());
  Run(2, 200ms);
  ASSERT_EQ(changes_.size(), 1u);
  EXPECT_EQ(changes_[0].vehicle, 2);
  EXPECT_NE(changes_[0].message.find("never heard"), std::string::npos) << changes_[0].message;
}

// A vehicle lost at the startup grace has no silence of its own: heard at last, it is restored
// saying so, and no cause is counted.
TEST_F(VehicleLivenessTest, AVehicleHeardOnlyAfterTheStartupGraceIsRestoredWithoutACause) {
  Run(2, 5200ms);
  ASSERT_EQ(Types(), std::vector<EventType>{EventType::kCommunicationLost});
  l_.Heard(2, tick_, now_, &changes_);
  ASSERT_EQ(changes_.size(), 2u);
  EXPECT_EQ(changes_[1].type, EventType::kCommunicationRestored);
  EXPECT_NE(changes_[1].message.find("heard from at last, at tick " + std::to_string(tick_)),
            std::string::npos)
      << changes_[1].message;
  for (int c = 0; c < kSilenceCauses; ++c) {
    EXPECT_EQ(l_.silences(static_cast<SilenceCause>(c)), 0u);
  }
}

TEST_F(VehicleLivenessTest, ASecondWriterIsADuplicateSourceUntilItStops) {
  Run(-1, 100ms);
  EXPECT_TRUE(l_.ForeignWriter(0, now_)) << "a new claim, to be logged";
  EXPECT_FALSE(l_.ForeignWriter(0, now_ + 10ms)) << "the same claim";
  EXPECT_TRUE(changes_.empty()) << "not before the owner is heard beside it";
  Run(-1, 10ms);  // the owner talks on: two writers at once
  ASSERT_EQ(Types(), std::vector<EventType>{EventType::kDuplicateSource});
  Run(-1, 900ms);
  EXPECT_EQ(changes_.size(), 1u) << "cleared before 1 s without the second writer";
  Run(-1, 200ms);
  EXPECT_EQ(Types(), (std::vector<EventType>{EventType::kDuplicateSource,
                                             EventType::kDuplicateSourceCleared}));
}

// A restarted agent heard before its old writer's liveliness lease ran out: the owner is silent,
// so the new writer is no duplicate source (its communication alarm says what happened).
TEST_F(VehicleLivenessTest, AnotherWriterOfASilentVehicleIsNoDuplicateSource) {
  Run(-1, 1s);
  Run(1, 500ms);
  ASSERT_EQ(Types(), std::vector<EventType>{EventType::kCommunicationLost});
  EXPECT_FALSE(l_.ForeignWriter(1, now_));
  Run(1, 100ms);
  EXPECT_EQ(Types(), std::vector<EventType>{EventType::kCommunicationLost});
  Run(-1, 10ms);  // its owner back: a second writer now is a duplicate source
  EXPECT_TRUE(l_.ForeignWriter(1, now_));
  Run(-1, 10ms);
  EXPECT_EQ(Types(), (std::vector<EventType>{EventType::kCommunicationLost,
                                             EventType::kCommunicationRestored,
                                             EventType::kDuplicateSource}));
}

// An agent restarted faster than the silence timeout (seen in agent_rejoin: its first
// sample 0.19 s after the kill): the new writer speaks while the dead owner is not yet called
// silent. The owner is never heard again, so no duplicate source; the vehicle is lost as it is.
TEST_F(VehicleLivenessTest, AWriterThatSpeaksAfterTheOwnerFellSilentIsNoDuplicateSource) {
  Run(-1, 1s);
  Run(1, 200ms);  // the owner killed: 0.2 s of silence, inside the 0.3 s timeout
  EXPECT_TRUE(changes_.empty());
  for (int i = 0; i < 30; ++i) {
    EXPECT_EQ(l_.ForeignWriter(1, now_), i == 0);
    Run(1, 10ms);
  }
  EXPECT_EQ(Types(), std::vector<EventType>{EventType::kCommunicationLost});
  // The new writer takes the vehicle over (its old writer's liveliness lost): it is the owner
  // heard now, right after its own claim — still no duplicate source (seen in agent_rejoin).
  Run(-1, 1s);
  EXPECT_EQ(Types(), (std::vector<EventType>{EventType::kCommunicationLost,
                                             EventType::kCommunicationRestored}));
}

TEST_F(VehicleLivenessTest, AClaimThatEndsWithoutTheOwnerRaisesNothing) {
  Run(-1, 1s);
  Run(1, 200ms);
  l_.ForeignWriter(1, now_);
  Run(1, 2s);
  EXPECT_EQ(Types(), std::vector<EventType>{EventType::kCommunicationLost});
}

TEST_F(VehicleLivenessTest, UnknownVehicleIdsRaiseOneAlarmAndAreEachReportedOnce) {
  EXPECT_TRUE(l_.UnknownVehicle(7, &changes_));
  EXPECT_FALSE(l_.UnknownVehicle(7, &changes_));
  EXPECT_TRUE(l_.UnknownVehicle(8, &changes_));
  ASSERT_EQ(changes_.size(), 1u);
  EXPECT_EQ(changes_[0].type, EventType::kUnknownVehicle);
}

}  // namespace
}  // namespace fdi::services
