// HandoverCoordinator: who is responsible for a platoon of a motorway (docs/MOTORWAY.md).
#include "handover_coordinator.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fdi::services {
namespace {

using Action = HandoverCoordinator::Action;
using Clock = HandoverCoordinator::Clock;
// A platoon time long after every peer began to hear: the trigger time is met.
constexpr double kLate = 1e9;

Clock::time_point At(double s) {
  return Clock::time_point{} +
         std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1000.0 + s));
}

CoverageClaim Peer(const std::string& rsu, bool hears_all, double since, bool responsible = false,
                   std::uint64_t term = 0) {
  CoverageClaim c;
  c.rsu = rsu;
  c.hears_all = hears_all;
  c.hearing_since_t_s = since;
  c.responsible = responsible;
  c.term = term;
  return c;
}

TEST(HandoverCoordinator, TheRsuThatHearsThePlatoonClaimsItAfterTheStartupWait) {
  HandoverCoordinator a("rsu_a", {});
  EXPECT_EQ(a.Decide(true, 0.0, kLate, At(0.0)).action, Action::kNone);
  EXPECT_EQ(a.Decide(true, 0.0, kLate, At(0.9)).action, Action::kNone);
  const auto d = a.Decide(true, 0.0, kLate, At(1.1));
  EXPECT_EQ(d.action, Action::kClaim);
  EXPECT_EQ(d.term, 1u);
  a.Claimed(d.term);
  EXPECT_TRUE(a.responsible());
  EXPECT_EQ(a.Decide(true, 0.0, kLate, At(1.2)).action, Action::kNone);
}

TEST(HandoverCoordinator, NoClaimWhileItDoesNotHearEveryVehicleOrAnotherHoldsIt) {
  HandoverCoordinator b("rsu_b", {});
  EXPECT_EQ(b.Decide(false, NAN, kLate, At(5.0)).action, Action::kNone);
  b.OnPeer(Peer("rsu_a", true, 0.0, true, 1), At(5.0));
  EXPECT_EQ(b.Decide(true, 20.0, kLate, At(5.0)).action, Action::kNone);
  EXPECT_EQ(b.Decide(true, 20.0, kLate, At(6.9)).action, Action::kNone);  // rsu_a heard 1.9 s ago
  // Silent for more than its lease (2 s): gone, with its state.
  EXPECT_EQ(b.Decide(true, 20.0, kLate, At(7.1)).action, Action::kClaim);
}

TEST(HandoverCoordinator, TwoHearingAtTheStartTheOneThatBeganLastOrTheLowerNameClaims) {
  HandoverCoordinator a("rsu_a", {}), b("rsu_b", {});
  a.OnPeer(Peer("rsu_b", true, 0.0), At(0.0));
  b.OnPeer(Peer("rsu_a", true, 0.0), At(0.0));
  a.Decide(true, 0.0, kLate, At(0.0));
  b.Decide(true, 0.0, kLate, At(0.0));
  a.OnPeer(Peer("rsu_b", true, 0.0), At(1.1));
  b.OnPeer(Peer("rsu_a", true, 0.0), At(1.1));
  EXPECT_EQ(a.Decide(true, 0.0, kLate, At(1.2)).action, Action::kClaim);
  EXPECT_EQ(b.Decide(true, 0.0, kLate, At(1.2)).action, Action::kNone);
  // rsu_c began later: it is the one.
  HandoverCoordinator c("rsu_c", {});
  c.OnPeer(Peer("rsu_a", true, 0.0), At(0.0));
  c.Decide(true, 0.5, kLate, At(0.0));
  EXPECT_EQ(c.Decide(true, 0.5, kLate, At(1.2)).action, Action::kClaim);
  a.OnPeer(Peer("rsu_c", true, 0.5), At(1.2));
  EXPECT_EQ(a.Decide(true, 0.0, kLate, At(1.3)).action, Action::kNone);
}

// Where a radio fades out, the RSU the platoon left hears it again now and then, each time
// "beginning to hear it" anew: it gets the platoon back only once it has heard every vehicle for
// hand_back_wait_s (2 s) without a break; another RSU that begins to hear it gets it at once.
TEST(HandoverCoordinator, TheRsuThePlatoonWasTakenFromGetsItBackOnlyAfterHearingItFor2s) {
  HandoverCoordinator b("rsu_b", {});
  b.Adopted(2, "rsu_a");
  EXPECT_TRUE(b.responsible());
  // rsu_a fades in and out: each time it hears the platoon again, later than rsu_b began.
  for (double t : {30.0, 31.0, 32.5}) {
    b.OnPeer(Peer("rsu_a", true, t), At(t));
    EXPECT_EQ(b.Decide(true, 20.0, kLate, At(t)).action, Action::kNone) << t;
    b.OnPeer(Peer("rsu_a", true, t), At(t + 0.9));
    EXPECT_EQ(b.Decide(true, 20.0, kLate, At(t + 0.9)).action, Action::kNone) << t;
    b.OnPeer(Peer("rsu_a", false, NAN), At(t + 1.0));
  }
  // Heard without a break for 2 s (the platoon turned back): handed back.
  b.OnPeer(Peer("rsu_a", true, 40.0), At(40.0));
  b.OnPeer(Peer("rsu_a", true, 40.0), At(41.5));
  EXPECT_EQ(b.Decide(true, 20.0, kLate, At(41.5)).action, Action::kNone);
  b.OnPeer(Peer("rsu_a", true, 40.0), At(42.0));
  const auto d = b.Decide(true, 20.0, kLate, At(42.0));
  EXPECT_EQ(d.action, Action::kHandOver);
  EXPECT_EQ(d.to, "rsu_a");
  // rsu_c, which it was not taken from, would have had it at once.
  HandoverCoordinator b2("rsu_b", {});
  b2.Adopted(2, "rsu_a");
  b2.OnPeer(Peer("rsu_c", true, 30.0), At(30.0));
  EXPECT_EQ(b2.Decide(true, 20.0, kLate, At(30.0)).to, "rsu_c");
}

// A peer gets the platoon once it has heard every vehicle for 0.5 s of platoon time, as the
// holder's own frames count it: a reception that flickers up at the edge of a radio's coverage
// does not.
TEST(HandoverCoordinator, APeerGetsThePlatoonOnceItHasHeardItForTheTriggerTime) {
  HandoverCoordinator a("rsu_a", {});
  a.Claimed(1);
  a.OnPeer(Peer("rsu_b", true, 25.0), At(31.0));
  EXPECT_EQ(a.Decide(true, 23.0, 25.2, At(31.0)).action, Action::kNone);
  EXPECT_EQ(a.Decide(true, 23.0, 25.49, At(31.1)).action, Action::kNone);
  EXPECT_EQ(a.Decide(true, 23.0, NAN, At(31.1)).action, Action::kNone) << "nothing heard";
  const auto d = a.Decide(true, 23.0, 25.5, At(31.2));
  EXPECT_EQ(d.action, Action::kHandOver);
  EXPECT_EQ(d.to, "rsu_b");
  // Also after a coverage gap (the holder hearing nobody), and then once the holder has not
  // heard the platoon for 0.5 s either: not at a moment's silence.
  HandoverCoordinator b("rsu_b", {});
  b.Claimed(1);
  b.OnPeer(Peer("rsu_c", true, 60.0), At(61.0));
  EXPECT_EQ(b.Decide(true, 20.0, 60.0, At(60.9)).action, Action::kNone);
  EXPECT_EQ(b.Decide(false, NAN, 60.3, At(61.0)).action, Action::kNone);
  EXPECT_EQ(b.Decide(false, NAN, 60.6, At(61.1)).action, Action::kNone) << "silent 0.3 s";
  EXPECT_EQ(b.Decide(true, 60.65, 60.7, At(61.2)).action, Action::kNone) << "heard again";
  EXPECT_EQ(b.Decide(false, NAN, 60.9, At(61.3)).action, Action::kNone);
  EXPECT_EQ(b.Decide(false, NAN, 61.3, At(61.4)).action, Action::kNone) << "silent 0.4 s";
  EXPECT_EQ(b.Decide(false, NAN, 61.4, At(61.5)).action, Action::kHandOver);
}

TEST(HandoverCoordinator, TheHolderHandsOverToTheRsuThatBeganToHearTheWholePlatoonLater) {
  HandoverCoordinator a("rsu_a", {});
  a.Claimed(1);
  a.OnPeer(Peer("rsu_b", true, 22.0), At(30.0));
  EXPECT_EQ(a.Decide(true, 23.0, kLate, At(30.0)).action, Action::kNone);  // began before rsu_a
  a.OnPeer(Peer("rsu_b", true, 25.0), At(31.0));
  const auto d = a.Decide(true, 23.0, kLate, At(31.0));
  ASSERT_EQ(d.action, Action::kHandOver);
  EXPECT_EQ(d.to, "rsu_b");
  EXPECT_EQ(d.term, 2u);
  a.HandedOver(d.to, d.term);
  EXPECT_TRUE(a.handing_over());
  EXPECT_FALSE(a.responsible());
  EXPECT_TRUE(a.holds()) << "nobody may claim the platoon meanwhile";
  EXPECT_EQ(a.handing_over_to(), "rsu_b");
  EXPECT_EQ(a.handover_term(), 2u);
  // However long rsu_b takes while it lives, rsu_a waits (taking it back could have both
  // publish the same frames).
  a.OnPeer(Peer("rsu_b", true, 25.0), At(34.0));
  EXPECT_EQ(a.Decide(true, 23.0, kLate, At(35.0)).action, Action::kNone);
  // Taken up: rsu_b says it is responsible with the term handed over.
  a.OnPeer(Peer("rsu_b", true, 25.0, true, 2), At(31.1));
  EXPECT_EQ(a.Decide(true, 23.0, kLate, At(31.1)).action, Action::kNone);
  EXPECT_FALSE(a.handing_over());
  EXPECT_FALSE(a.responsible());
  // Idle now: it does not claim while rsu_b holds it.
  a.OnPeer(Peer("rsu_b", true, 25.0, true, 2), At(39.5));
  EXPECT_EQ(a.Decide(true, 23.0, kLate, At(40.0)).action, Action::kNone);
}

TEST(HandoverCoordinator, AfterACoverageGapTheHolderHandsOverToTheFirstThatHearsThePlatoon) {
  HandoverCoordinator b("rsu_b", {});
  b.Claimed(2);
  EXPECT_EQ(b.Decide(false, NAN, 60.0, At(60.0)).action,
            Action::kNone);  // nobody hears it: keeps it
  b.OnPeer(Peer("rsu_c", true, 61.0), At(64.0));
  const auto d = b.Decide(false, NAN, 64.0, At(64.0));
  ASSERT_EQ(d.action, Action::kHandOver);
  EXPECT_EQ(d.to, "rsu_c");
  EXPECT_EQ(d.term, 3u);
}

TEST(HandoverCoordinator, AHandoverIsTakenBackIfRefusedOrIfTheReceiverIsGone) {
  HandoverCoordinator a("rsu_a", {});
  a.Claimed(1);
  a.OnPeer(Peer("rsu_b", true, 5.0), At(10.0));
  a.HandedOver("rsu_b", 2);
  CoverageClaim refused = Peer("rsu_b", true, 5.0);
  refused.refused_term = 2;
  a.OnPeer(refused, At(10.5));
  EXPECT_EQ(a.Decide(true, 0.0, kLate, At(10.5)).action, Action::kResume);
  a.Resumed();
  EXPECT_TRUE(a.responsible());
  // The next attempt has the next term (the refused one is spent).
  a.OnPeer(Peer("rsu_b", true, 5.0), At(11.0));
  const auto d = a.Decide(true, 0.0, kLate, At(11.0));
  ASSERT_EQ(d.action, Action::kHandOver);
  EXPECT_EQ(d.term, 3u);
  a.HandedOver("rsu_b", 3);
  EXPECT_EQ(a.Decide(true, 0.0, kLate, At(12.9)).action, Action::kNone);
  EXPECT_EQ(a.Decide(true, 0.0, kLate, At(13.1)).action, Action::kResume);  // rsu_b silent for 2 s
}

TEST(HandoverCoordinator, AHolderThatFellSilentIsReplacedByANewClaimOfAHigherTerm) {
  HandoverCoordinator b("rsu_b", {});
  b.Decide(true, 30.0, kLate, At(9.0));  // it hears the platoon, rsu_a holds it
  b.OnPeer(Peer("rsu_a", false, NAN, true, 4), At(10.0));
  EXPECT_EQ(b.Decide(true, 30.0, kLate, At(10.5)).action, Action::kNone);
  EXPECT_EQ(b.Decide(true, 30.0, kLate, At(12.0)).action, Action::kNone);  // rsu_a's lease: 2 s
  const auto d = b.Decide(true, 30.0, kLate, At(12.2));
  ASSERT_EQ(d.action, Action::kClaim);
  EXPECT_EQ(d.term, 5u);
}

TEST(HandoverCoordinator, TwoResponsibleAtOnceTheHigherTermOrTheLowerNameStays) {
  HandoverCoordinator a("rsu_a", {}), b("rsu_b", {});
  a.Claimed(3);
  b.Claimed(3);
  a.OnPeer(Peer("rsu_b", true, 0.0, true, 3), At(1.0));
  b.OnPeer(Peer("rsu_a", true, 0.0, true, 3), At(1.0));
  EXPECT_EQ(a.Decide(true, 0.0, kLate, At(1.0)).action, Action::kNone);
  EXPECT_EQ(b.Decide(true, 0.0, kLate, At(1.0)).action, Action::kYield);
  a.OnPeer(Peer("rsu_b", true, 0.0, true, 4), At(1.1));
  EXPECT_EQ(a.Decide(true, 0.0, kLate, At(1.1)).action, Action::kYield);
}

TEST(HandoverCoordinator, AHandoverIsAdoptedOnlyForATermAboveEveryOneKnown) {
  HandoverCoordinator b("rsu_b", {});
  b.OnPeer(Peer("rsu_a", true, 0.0, true, 2), At(1.0));
  EXPECT_FALSE(b.ShouldAdopt(2));
  EXPECT_TRUE(b.ShouldAdopt(3));
  b.Adopted(3, "rsu_a");
  EXPECT_TRUE(b.responsible());
  EXPECT_EQ(b.term(), 3u);
  EXPECT_FALSE(b.ShouldAdopt(3));
  // Its own messages are not a peer's.
  b.OnPeer(Peer("rsu_b", true, 0.0, true, 9), At(1.1));
  EXPECT_EQ(b.Decide(true, 0.0, kLate, At(1.1)).action, Action::kNone);
}

}  // namespace
}  // namespace fdi::services
