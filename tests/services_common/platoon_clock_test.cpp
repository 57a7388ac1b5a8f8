// PlatoonClock: kept, it is this process's steady clock plus the realtime − steady of the moment
// it began keeping it (ToSteady its exact inverse, the host's offset ≈ 0); followed, it is the
// estimator's mapping of the exchanges of one server, restarted when the server changes.
#include "fdi/services/platoon_clock.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>

namespace fdi::services {
namespace {

using Steady = PlatoonClock::Steady;

std::int64_t SteadyNs(Steady::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

std::int64_t RealtimeNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// An exchange with a server whose platoon clock is `offset_ns` ahead of this steady clock,
// `one_way_ns` each way, sent at steady time `t1`.
ClockExchange Exchange(std::int64_t t1, std::int64_t offset_ns, std::int64_t one_way_ns) {
  const std::int64_t t2 = t1 + one_way_ns + offset_ns;
  return {t1, t2, t2 + 10000, t1 + 2 * one_way_ns + 10000};
}

TEST(PlatoonClock, UnknownUntilKeptOrFollowed) {
  PlatoonClock c;
  EXPECT_FALSE(c.synced());
  EXPECT_EQ(c.stratum(), -1);
  EXPECT_EQ(c.server(), -1);
  EXPECT_TRUE(std::isnan(c.uncertainty_ns()));
  // Not known: the host's realtime clock stands in.
  EXPECT_NEAR(static_cast<double>(c.NowMsOrRealtime()), 1e-6 * static_cast<double>(RealtimeNs()),
              50.0);
}

TEST(PlatoonClock, KeptItIsTheHostsClockAtTheStartCarriedByTheSteadyClock) {
  PlatoonClock c;
  c.Keep();
  EXPECT_TRUE(c.synced());
  EXPECT_TRUE(c.keeper());
  EXPECT_EQ(c.stratum(), 0);
  EXPECT_EQ(c.uncertainty_ns(), 0.0);
  EXPECT_LT(std::abs(c.HostOffsetNs()), 5e6);  // this host's own clock, read back to back
  const Steady::time_point t = Steady::now() + std::chrono::seconds(3);
  EXPECT_EQ(c.ToSteady(c.At(t)), t);  // exact inverse
  EXPECT_EQ(c.At(t) - c.At(t - std::chrono::seconds(1)), 1000000000);
  // A follower's exchange changes nothing of a keeper's clock.
  EXPECT_EQ(c.Add(Exchange(SteadyNs(Steady::now()), 5'000'000'000, 1000), 3, 0, 0.0),
            ClockEstimator::Outcome::kInvalid);
  EXPECT_TRUE(c.keeper());
}

TEST(PlatoonClock, FollowedItIsTheServersTimeWithinHalfTheRoundTrip) {
  PlatoonClock c;
  const std::int64_t offset = 1'700'000'000'000'000'000;  // the server's clock: Unix ns
  std::int64_t t1 = SteadyNs(Steady::now());
  for (int k = 0; k < 4; ++k, t1 += 500'000'000) {
    c.Add(Exchange(t1, offset, 200'000), 0, 0, 0.0);
  }
  ASSERT_TRUE(c.synced());
  EXPECT_EQ(c.stratum(), 1);
  EXPECT_EQ(c.server(), 0);
  const Steady::time_point t{std::chrono::nanoseconds(t1)};
  EXPECT_NEAR(static_cast<double>(c.At(t) - t1), static_cast<double>(offset), 1e3);
  // Half the round trip, grown by the dispersion over the time since the exchanges.
  EXPECT_LE(c.uncertainty_ns(), 0.5 * c.round_trip_ns() + 1e5);
  EXPECT_NEAR(static_cast<double>(SteadyNs(c.ToSteady(c.At(t)))), static_cast<double>(t1), 1.0);
}

TEST(PlatoonClock, AnotherServerRestartsTheEstimateAndAddsItsOwnUncertainty) {
  PlatoonClock c;
  std::int64_t t1 = SteadyNs(Steady::now());
  for (int k = 0; k < 4; ++k, t1 += 500'000'000) c.Add(Exchange(t1, 1'000'000'000, 1000), 0, 0, 0);
  // Vehicle 2's agent (stratum 1, ±0.5 ms itself) serves a clock 3 ms apart: followed at once.
  c.Add(Exchange(t1, 1'003'000'000, 1000), 2, 1, 500'000.0);
  EXPECT_EQ(c.server(), 2);
  EXPECT_EQ(c.stratum(), 2);
  const Steady::time_point t{std::chrono::nanoseconds(t1)};
  EXPECT_NEAR(static_cast<double>(c.At(t) - t1), 1'003'000'000.0, 1e4);
  EXPECT_GE(c.uncertainty_ns(), 500'000.0);
}

TEST(PlatoonClock, AnotherServersRefusedExchangeLeavesTheClockKnown) {
  PlatoonClock c;
  std::int64_t t1 = SteadyNs(Steady::now());
  for (int k = 0; k < 4; ++k, t1 += 500'000'000) c.Add(Exchange(t1, 1'000'000'000, 1000), 0, 0, 0);
  // Vehicle 1's first exchange is broken (t4 before t1): refused, vehicle 0 still followed.
  ClockExchange broken = Exchange(t1, 1'000'000'000, 1000);
  broken.t4_ns = broken.t1_ns - 1'000'000;
  EXPECT_EQ(c.Add(broken, 1, 1, 0.0), ClockEstimator::Outcome::kInvalid);
  ASSERT_TRUE(c.synced());
  EXPECT_EQ(c.server(), 0);
  const Steady::time_point t{std::chrono::nanoseconds(t1)};
  EXPECT_NEAR(static_cast<double>(c.At(t) - t1), 1'000'000'000.0, 1e4);
}

TEST(ClockView, OfAKeptClockIsExactAndOfAnUnknownOneNaN) {
  PlatoonClock unknown;
  const ClockView none = ViewOf(unknown, {});
  EXPECT_TRUE(std::isnan(none.host_offset_ns));
  EXPECT_TRUE(std::isnan(none.uncertainty_ns));
  PlatoonClock kept;
  kept.Keep();
  PeerClock p;
  p.vehicle = 1;
  const ClockView v = ViewOf(kept, {p});
  EXPECT_EQ(v.uncertainty_ns, 0.0);
  EXPECT_LT(std::abs(v.host_offset_ns), 5e6);
  ASSERT_EQ(v.peers.size(), 1u);
  EXPECT_EQ(v.peers[0].vehicle, 1);
}

}  // namespace
}  // namespace fdi::services
