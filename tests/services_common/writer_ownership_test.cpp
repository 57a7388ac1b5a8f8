// WriterOwnership: the first writer owns a vehicle's stream; another one is refused while the
// owner talks and takes over only after the owner was silent for the takeover time.
#include "fdi/services/writer_ownership.hpp"

#include <gtest/gtest.h>

namespace fdi::services {
namespace {

using Verdict = WriterOwnership::Verdict;
using namespace std::chrono_literals;

WriterOwnership::Handle MakeHandle(unsigned char id) {
  WriterOwnership::Handle h;
  h.value[0] = id;
  h.value[15] = 1;
  return h;
}

TEST(WriterOwnership, TheFirstWriterOwnsTheStream) {
  WriterOwnership o(5s);
  const auto t0 = WriterOwnership::Clock::now();
  EXPECT_FALSE(o.has_owner());
  EXPECT_EQ(o.Accept(MakeHandle(1), t0), Verdict::kOwner);
  EXPECT_TRUE(o.has_owner());
  EXPECT_EQ(o.Accept(MakeHandle(1), t0 + 10s), Verdict::kOwner);
}

TEST(WriterOwnership, ASecondWriterIsRefusedWhileTheOwnerTalks) {
  WriterOwnership o(5s);
  const auto t0 = WriterOwnership::Clock::now();
  o.Accept(MakeHandle(1), t0);
  // A flood from another writer, for longer than the takeover time: the owner keeps talking.
  for (int k = 1; k <= 100; ++k) {
    const auto t = t0 + k * 100ms;
    EXPECT_EQ(o.Accept(MakeHandle(2), t), Verdict::kForeign) << k;
    EXPECT_EQ(o.Accept(MakeHandle(1), t), Verdict::kOwner) << k;
  }
}

TEST(WriterOwnership, AnotherWriterTakesOverOnlyAfterTheOwnerWasSilent) {
  WriterOwnership o(5s);
  const auto t0 = WriterOwnership::Clock::now();
  o.Accept(MakeHandle(1), t0);
  EXPECT_EQ(o.Accept(MakeHandle(2), t0 + 4900ms), Verdict::kForeign);
  EXPECT_EQ(o.Accept(MakeHandle(2), t0 + 5100ms), Verdict::kTakenOver);
  // The new owner now holds it; the old one is the foreign writer.
  EXPECT_EQ(o.Accept(MakeHandle(2), t0 + 5200ms), Verdict::kOwner);
  EXPECT_EQ(o.Accept(MakeHandle(1), t0 + 5300ms), Verdict::kForeign);
}

}  // namespace
}  // namespace fdi::services

namespace fdi::services {
namespace {

using Verdict = WriterOwnership::Verdict;
using namespace std::chrono_literals;

// A writer of participant `participant` (the GUID prefix) with entity `entity`.
WriterOwnership::Handle WriterOf(unsigned char participant, unsigned char entity) {
  WriterOwnership::Handle h;
  h.value[0] = participant;
  h.value[15] = entity;
  return h;
}

// An agent killed and restarted at once: its sample writer's liveliness was lost, so its new
// participant's writer takes the vehicle over without waiting out the takeover delay.
TEST(WriterOwnership, ALostParticipantsStreamIsTakenOverAtOnce) {
  WriterOwnership o;
  const auto t0 = WriterOwnership::Clock::time_point{};
  EXPECT_EQ(o.Accept(WriterOf(1, 3), t0), Verdict::kOwner);
  EXPECT_FALSE(o.ReleaseParticipantOf(WriterOf(2, 3)));  // another participant: nothing
  EXPECT_EQ(o.Accept(WriterOf(2, 3), t0 + 1s), Verdict::kForeign);
  // Its truth writer (another entity of the same participant) stands for it too.
  EXPECT_TRUE(o.ReleaseParticipantOf(WriterOf(1, 7)));
  EXPECT_EQ(o.Accept(WriterOf(2, 3), t0 + 1500ms), Verdict::kTakenOver);
  EXPECT_EQ(o.Accept(WriterOf(1, 3), t0 + 1600ms), Verdict::kForeign);  // the old one is out
}

// Owns: the writer a reader need not check again (it passed the partition check on becoming
// the owner); nobody before the first writer, the new one after a takeover.
TEST(WriterOwnership, OwnsNamesTheCurrentOwnerOnly) {
  WriterOwnership o;
  const auto t0 = WriterOwnership::Clock::time_point{};
  EXPECT_FALSE(o.Owns(WriterOf(1, 3)));
  o.Accept(WriterOf(1, 3), t0);
  EXPECT_TRUE(o.Owns(WriterOf(1, 3)));
  EXPECT_FALSE(o.Owns(WriterOf(2, 3)));
  EXPECT_EQ(o.Accept(WriterOf(2, 3), t0 + 6s), Verdict::kTakenOver);
  EXPECT_TRUE(o.Owns(WriterOf(2, 3)));
  EXPECT_FALSE(o.Owns(WriterOf(1, 3)));
}

// A stopped process that resumes (its liveliness lost, then its samples again) keeps its
// stream; a writer arriving after that is foreign again.
TEST(WriterOwnership, AReleasedOwnerThatSpeaksAgainKeepsItsStream) {
  WriterOwnership o;
  const auto t0 = WriterOwnership::Clock::time_point{};
  o.Accept(WriterOf(1, 3), t0);
  EXPECT_TRUE(o.ReleaseParticipantOf(WriterOf(1, 3)));
  EXPECT_EQ(o.Accept(WriterOf(1, 3), t0 + 2s), Verdict::kOwner);
  EXPECT_EQ(o.Accept(WriterOf(2, 3), t0 + 2100ms), Verdict::kForeign);
}

// A writer ahead of the platoon's schedule (PlatoonSchedule) is disqualified: a rogue publisher
// that took the vehicle before the agents started loses it at once to the real agent, and
// never gets it back, silent owner or not.
TEST(WriterOwnership, ADisqualifiedOwnerLosesTheStreamAtOnceAndForGood) {
  WriterOwnership o(5s);
  const auto t0 = WriterOwnership::Clock::time_point{};
  EXPECT_EQ(o.Accept(MakeHandle(9), t0), Verdict::kOwner);
  EXPECT_TRUE(o.Disqualify(MakeHandle(9)));
  EXPECT_FALSE(o.Disqualify(MakeHandle(9)));  // said once
  EXPECT_FALSE(o.has_owner());
  EXPECT_EQ(o.Accept(MakeHandle(1), t0 + 10ms), Verdict::kOwner);
  EXPECT_EQ(o.Accept(MakeHandle(9), t0 + 20ms), Verdict::kForeign);
  EXPECT_EQ(o.Accept(MakeHandle(9), t0 + 60s), Verdict::kForeign);  // the owner silent 60 s
  EXPECT_TRUE(o.Owns(MakeHandle(1)));
}

TEST(WriterOwnership, ADisqualifiedWriterNeverBecomesTheFirstOwner) {
  WriterOwnership o(5s);
  const auto t0 = WriterOwnership::Clock::time_point{};
  EXPECT_TRUE(o.Disqualify(MakeHandle(9)));
  EXPECT_FALSE(o.has_owner());
  EXPECT_EQ(o.Accept(MakeHandle(9), t0), Verdict::kForeign);
  EXPECT_FALSE(o.has_owner());
  EXPECT_EQ(o.Accept(MakeHandle(1), t0 + 1ms), Verdict::kOwner);
}

TEST(WriterOwnership, DisqualifyingAnotherWriterLeavesTheOwnerAlone) {
  WriterOwnership o(5s);
  const auto t0 = WriterOwnership::Clock::time_point{};
  o.Accept(MakeHandle(1), t0);
  EXPECT_TRUE(o.Disqualify(MakeHandle(2)));
  EXPECT_TRUE(o.Owns(MakeHandle(1)));
  EXPECT_EQ(o.Accept(MakeHandle(1), t0 + 10ms), Verdict::kOwner);
}

TEST(WriterOwnership, OnlyTheNewestDisqualifiedWritersAreRemembered) {
  WriterOwnership o(5s);
  for (int k = 0; k < static_cast<int>(WriterOwnership::kMaxDisqualified) + 1; ++k) {
    EXPECT_TRUE(o.Disqualify(MakeHandle(static_cast<unsigned char>(k))));
  }
  EXPECT_FALSE(o.IsDisqualified(MakeHandle(0)));  // the oldest, forgotten
  EXPECT_TRUE(o.IsDisqualified(MakeHandle(1)));
  EXPECT_TRUE(
      o.IsDisqualified(MakeHandle(static_cast<unsigned char>(WriterOwnership::kMaxDisqualified))));
}

}  // namespace
}  // namespace fdi::services
