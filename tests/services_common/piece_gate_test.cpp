// PieceGate: a piece of one stream is used only from a writer in the stream's partition, on the
// platoon's schedule, and owning the stream; each refusal is worded for the log.
#include "fdi/services/piece_gate.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "discovery_fakes.hpp"

namespace fdi::services {
namespace {

using discovery_fakes::Announce;
using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;
using Verdict = PieceGate::Verdict;
using namespace std::chrono_literals;

constexpr double kPeriodS = 0.01;
constexpr std::int64_t kEpochUnixMs = 1'700'000'000'000;

// A writer GUID made up from one number: participant `participant`, writer `entity`.
GUID_t Guid(std::uint8_t participant, std::uint8_t entity = 1) {
  return discovery_fakes::WriterGuid(participant, entity);
}

struct PieceGateTest : ::testing::Test {
  DiscoveredWriters writers;
  PlatoonSchedule schedule{kPeriodS};
  PieceGate gate{2, "samples", "p0_veh_2", writers, schedule, 5s};
  PieceGate::Clock::time_point t0 = PieceGate::Clock::now();
  // 10 s after tick 0 at time-scale 1: tick 1000 is due.
  std::int64_t now_unix_ms = kEpochUnixMs + 10'000;

  PieceGateTest() {
    Announce(&writers, Guid(1), {"p0_veh_2"});  // vehicle 2's agent
    Announce(&writers, Guid(2), {"p0_veh_2"});  // a second process in vehicle 2's partition
    Announce(&writers, Guid(3), {"p0_veh_1"});  // vehicle 1's agent
    schedule.Follow(kEpochUnixMs, 1.0);
  }
  Verdict Admit(const GUID_t& writer, std::int64_t tick, PieceGate::Clock::duration after = 0s) {
    return gate.Admit(writer, tick, now_unix_ms, t0 + after);
  }
};

TEST_F(PieceGateTest, TheFirstWriterInThePartitionOwnsTheStream) {
  EXPECT_EQ(Admit(Guid(1), 1000), Verdict::kUse);
  EXPECT_EQ(Admit(Guid(1), 1001, 1s), Verdict::kUse);
  EXPECT_TRUE(PieceGate::Usable(Verdict::kUse));
  EXPECT_TRUE(gate.ownership().Owns(Guid(1)));
  EXPECT_EQ(gate.Message(Verdict::kUse, Guid(1), 1000, now_unix_ms), "");
}

TEST_F(PieceGateTest, AWriterOutsideThePartitionNeverSpeaksForTheVehicle) {
  EXPECT_EQ(Admit(Guid(3), 1000), Verdict::kOutsidePartition);
  EXPECT_EQ(Admit(Guid(9), 1000), Verdict::kOutsidePartition);  // never discovered
  EXPECT_FALSE(PieceGate::Usable(Verdict::kOutsidePartition));
  EXPECT_FALSE(gate.ownership().has_owner());
  EXPECT_EQ(gate.Message(Verdict::kOutsidePartition, Guid(3), 1000, now_unix_ms),
            "a writer in the partition p0_veh_1 claims vehicle 2 (partition p0_veh_2): its "
            "samples are ignored");
}

TEST_F(PieceGateTest, TheOwnerIsNotLookedUpAgain) {
  ASSERT_EQ(Admit(Guid(1), 1000), Verdict::kUse);
  // Forgotten by discovery (removed, then its samples still arrive): it passed when it became
  // the owner.
  Announce(&writers, Guid(1), {}, WriterDiscoveryInfo::REMOVED_WRITER);
  EXPECT_EQ(Admit(Guid(1), 1001), Verdict::kUse);
}

TEST_F(PieceGateTest, NothingIsUsedBeforeTickZeroIsKnown) {
  PlatoonSchedule unknown(kPeriodS);
  PieceGate early(2, "samples", "p0_veh_2", writers, unknown);
  EXPECT_EQ(early.Admit(Guid(1), 0, now_unix_ms, t0), Verdict::kUnscheduled);
  EXPECT_FALSE(early.ownership().has_owner());  // it did not take the vehicle either
  const std::string line = early.Message(Verdict::kUnscheduled, Guid(1), 0, now_unix_ms);
  EXPECT_NE(line.find("samples of vehicle 2 arrive before any tick 0 is announced on "
                      "fdi/platoon_start"),
            std::string::npos)
      << line;
}

TEST_F(PieceGateTest, AWriterAheadOfTheScheduleIsDisqualifiedOnceAndNeverOwns) {
  // Tick 1000 is due; 1 s of skew allows up to tick 1100.
  EXPECT_EQ(Admit(Guid(1), 1100), Verdict::kUse);
  EXPECT_EQ(Admit(Guid(2), 5000), Verdict::kDisqualified);  // said once
  EXPECT_EQ(Admit(Guid(2), 5001), Verdict::kAhead);         // not again
  // On the schedule now, and the owner silent past the takeover: still never the owner.
  EXPECT_EQ(Admit(Guid(2), 1000, 10s), Verdict::kForeign);
  EXPECT_TRUE(gate.ownership().Owns(Guid(1)));
  const std::string line = gate.Message(Verdict::kDisqualified, Guid(2), 5000, now_unix_ms);
  EXPECT_NE(line.find("a writer of vehicle 2's samples wrote tick 5000 while the platoon's "
                      "schedule is at tick 1000"),
            std::string::npos)
      << line;
}

TEST_F(PieceGateTest, TheOwnerDisqualifiedLeavesTheStreamToTheNextWriter) {
  ASSERT_EQ(Admit(Guid(1), 1000), Verdict::kUse);
  EXPECT_EQ(Admit(Guid(1), 9000), Verdict::kDisqualified);
  EXPECT_FALSE(gate.ownership().has_owner());
  EXPECT_EQ(Admit(Guid(2), 1001), Verdict::kUse);
}

TEST_F(PieceGateTest, ASecondWriterIsRefusedWhileTheOwnerTalksAndTakesOverAfterItsSilence) {
  ASSERT_EQ(Admit(Guid(1), 1000), Verdict::kUse);
  EXPECT_EQ(Admit(Guid(2), 1000, 1s), Verdict::kForeign);
  EXPECT_EQ(gate.Message(Verdict::kForeign, Guid(2), 1000, now_unix_ms),
            "a second writer claims vehicle 2: its samples are ignored");
  EXPECT_EQ(Admit(Guid(2), 1000, 7s), Verdict::kTakenOver);  // the owner silent for 7 s > 5 s
  EXPECT_TRUE(PieceGate::Usable(Verdict::kTakenOver));
  EXPECT_EQ(gate.Message(Verdict::kTakenOver, Guid(2), 1000, now_unix_ms),
            "a new writer took over vehicle 2's samples at tick 1000 (the old one went silent or "
            "lost its liveliness)");
}

TEST_F(PieceGateTest, AWriterOfAGoneParticipantIsTakenOverAtOnce) {
  ASSERT_EQ(Admit(Guid(1), 1000), Verdict::kUse);
  EXPECT_FALSE(gate.ReleaseParticipantOf(Guid(2)));    // another participant
  EXPECT_TRUE(gate.ReleaseParticipantOf(Guid(1, 7)));  // any writer of the owner's
  EXPECT_EQ(Admit(Guid(2), 1001, 1s), Verdict::kTakenOver);
}

TEST_F(PieceGateTest, TheRoadsideStreamIsNamedSo) {
  Announce(&writers, Guid(4), {"p0_rsu"});
  PieceGate scans(-1, "roadside scans", "p0_rsu", writers, schedule);
  EXPECT_EQ(scans.Admit(Guid(4), 1000, now_unix_ms, t0), Verdict::kUse);
  EXPECT_EQ(scans.Admit(Guid(1), 1000, now_unix_ms, t0), Verdict::kOutsidePartition);
  EXPECT_EQ(scans.Message(Verdict::kForeign, Guid(5), 1000, now_unix_ms),
            "a second writer claims the roadside: its roadside scans are ignored");
  EXPECT_NE(scans.Message(Verdict::kAhead, Guid(5), 5000, now_unix_ms).find("the roadside's"),
            std::string::npos);
}

}  // namespace
}  // namespace fdi::services
