// NetworkStats: loss from the writer's sequence numbers (gaps, a restarted numbering, a new
// writer), latency percentiles, the sliding window, late/duplicate per vehicle, frames.
#include "network_stats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace fdi::services {
namespace {

using Clock = NetworkStats::Clock;
using std::chrono::milliseconds;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(NetworkStats, NothingHeardIsNoFigureNotZero) {
  NetworkStats n(2);
  const LinkStats s = n.Link(1, Clock::time_point{} + milliseconds(5));
  EXPECT_TRUE(std::isnan(s.loss_pct));
  EXPECT_TRUE(std::isnan(s.latency_p50_ms));
  EXPECT_TRUE(std::isnan(s.latency_p99_ms));
  EXPECT_EQ(s.samples, 0u);
}

TEST(NetworkStats, GapsInTheNumberingAreLoss) {
  NetworkStats n(3);
  Clock::time_point t{};
  // 100 numbers 0..99 of which every 10th (10, 20, ..., 90) never arrives: 9 of 100.
  std::uint64_t revealed = 0;
  for (std::uint64_t seq = 0; seq < 100; ++seq) {
    t += milliseconds(10);
    if (seq % 10 == 0 && seq != 0) continue;
    revealed += n.Received(1, seq, 0.002, false, t);
  }
  EXPECT_EQ(revealed, 9u);
  const LinkStats s = n.Link(1, t);
  EXPECT_EQ(s.window_samples, 91u);
  EXPECT_EQ(s.window_lost, 9u);
  EXPECT_EQ(s.lost, 9u);
  EXPECT_EQ(s.samples, 91u);
  EXPECT_DOUBLE_EQ(s.loss_pct, 9.0);
  EXPECT_EQ(s.restarts, 0u);
  // Other vehicles are untouched.
  EXPECT_EQ(n.Link(0, t).samples, 0u);
}

TEST(NetworkStats, AMonitorStartedLateCountsNoLossBeforeTheFirstSample) {
  NetworkStats n(1);
  Clock::time_point t{};
  for (std::uint64_t seq = 5000; seq < 5100; ++seq) {
    t += milliseconds(10);
    n.Received(0, seq, 0.001, false, t);
  }
  const LinkStats s = n.Link(0, t);
  EXPECT_EQ(s.lost, 0u);
  EXPECT_DOUBLE_EQ(s.loss_pct, 0.0);
}

TEST(NetworkStats, ARestartedNumberingIsNotLoss) {
  NetworkStats n(1);
  Clock::time_point t{};
  for (std::uint64_t seq = 0; seq < 500; ++seq)
    n.Received(0, seq, 0.001, false, t += milliseconds(10));
  // The agent restarts: its numbering starts again at 0 (its writer took the vehicle over).
  EXPECT_EQ(n.Received(0, 0, 0.001, true, t += milliseconds(10)), 0u);
  for (std::uint64_t seq = 1; seq < 100; ++seq)
    n.Received(0, seq, 0.001, false, t += milliseconds(10));
  LinkStats s = n.Link(0, t);
  EXPECT_EQ(s.restarts, 1u);
  EXPECT_EQ(s.lost, 0u);
  EXPECT_DOUBLE_EQ(s.loss_pct, 0.0);
  // A numbering that goes back without a new writer (a replay started again) is a restart too,
  // and so is an impossible jump forward; a gap after it is loss again.
  EXPECT_EQ(n.Received(0, 3, 0.001, false, t += milliseconds(10)), 0u);
  EXPECT_EQ(n.Received(0, 3 + NetworkStats::kMaxGap + 2, 0.001, false, t += milliseconds(10)), 0u);
  EXPECT_EQ(n.Received(0, 3 + NetworkStats::kMaxGap + 5, 0.001, false, t += milliseconds(10)), 2u);
  s = n.Link(0, t);
  EXPECT_EQ(s.restarts, 3u);
  EXPECT_EQ(s.lost, 2u);
  // A new writer whose numbering goes on upwards is a restart too, not a gap.
  EXPECT_EQ(n.Received(0, 3 + NetworkStats::kMaxGap + 100, 0.001, true, t += milliseconds(10)), 0u);
  EXPECT_EQ(n.Link(0, t).restarts, 4u);
}

TEST(NetworkStats, TheSameNumberAgainIsNeitherLossNorARestart) {
  NetworkStats n(1);
  Clock::time_point t{};
  n.Received(0, 7, 0.001, false, t += milliseconds(10));
  EXPECT_EQ(n.Received(0, 7, 0.001, false, t += milliseconds(10)), 0u);
  n.Duplicate(0);
  const LinkStats s = n.Link(0, t);
  EXPECT_EQ(s.restarts, 0u);
  EXPECT_EQ(s.lost, 0u);
  EXPECT_EQ(s.duplicate, 1u);
  EXPECT_EQ(s.samples, 2u);
}

TEST(NetworkStats, LossAndLatencyCoverOnlyTheWindow) {
  NetworkStats n(1, std::chrono::seconds(10));
  Clock::time_point t{};
  std::uint64_t seq = 0;
  // 10 s with half the samples lost and 50 ms latency, then 10 s clean at 2 ms.
  for (int k = 0; k < 500; ++k) {
    n.Received(0, seq, 0.050, false, t += milliseconds(20));
    seq += 2;
  }
  LinkStats s = n.Link(0, t);
  EXPECT_NEAR(s.loss_pct, 50.0, 0.2);
  EXPECT_DOUBLE_EQ(s.latency_p50_ms, 50.0);
  seq -= 1;  // the next number after the last one received (998)
  for (int k = 0; k < 1000; ++k) n.Received(0, seq++, 0.002, false, t += milliseconds(10));
  s = n.Link(0, t);
  EXPECT_DOUBLE_EQ(s.loss_pct, 0.0);
  EXPECT_DOUBLE_EQ(s.latency_p50_ms, 2.0);
  EXPECT_DOUBLE_EQ(s.latency_p99_ms, 2.0);
  EXPECT_EQ(s.window_samples, 1000u);  // the first phase's last arrival, 10 s old, has left
  // The run keeps everything.
  EXPECT_EQ(s.lost, 499u);
  EXPECT_EQ(s.samples, 1500u);
  // Silence: the window empties, the figures are gone (not 0 % loss).
  s = n.Link(0, t + std::chrono::seconds(11));
  EXPECT_EQ(s.window_samples, 0u);
  EXPECT_TRUE(std::isnan(s.loss_pct));
  EXPECT_TRUE(std::isnan(s.latency_p99_ms));
}

TEST(NetworkStats, LatencyPercentilesAreNearestRank) {
  NetworkStats n(1);
  Clock::time_point t{};
  // Latencies 1..200 ms, shuffled: p50 = 100 ms, p99 = 198 ms (rank ceil(0.99·200) = 198).
  std::vector<double> ms;
  for (int k = 1; k <= 200; ++k) ms.push_back(k);
  std::mt19937 rng(11);
  std::shuffle(ms.begin(), ms.end(), rng);
  std::uint64_t seq = 0;
  for (double x : ms) n.Received(0, seq++, x / 1000.0, false, t += milliseconds(1));
  // An unknown latency counts for the loss, not for the percentiles.
  n.Received(0, seq++, kNaN, false, t += milliseconds(1));
  const LinkStats s = n.Link(0, t);
  EXPECT_NEAR(s.latency_p50_ms, 100.0, 1e-9);
  EXPECT_NEAR(s.latency_p99_ms, 198.0, 1e-9);
  EXPECT_EQ(s.window_samples, 201u);
}

TEST(NetworkStats, ClockSkewShowsAsItIs) {
  // Across hosts the latency is only as good as the clock sync: a writer's clock 5 ms ahead
  // gives negative latencies, which are reported, not hidden.
  NetworkStats n(1);
  Clock::time_point t{};
  for (std::uint64_t seq = 0; seq < 10; ++seq)
    n.Received(0, seq, -0.004, false, t += milliseconds(10));
  EXPECT_DOUBLE_EQ(n.Link(0, t).latency_p50_ms, -4.0);
}

TEST(NetworkStats, LateAndDuplicatePerVehicle) {
  NetworkStats n(3);
  n.Late(2);
  n.Late(2);
  n.Duplicate(1);
  const Clock::time_point t{};
  EXPECT_EQ(n.Link(2, t).late, 2u);
  EXPECT_EQ(n.Link(1, t).duplicate, 1u);
  EXPECT_EQ(n.Link(0, t).late + n.Link(0, t).duplicate, 0u);
}

TEST(NetworkStats, IncompleteFramesInTheWindow) {
  NetworkStats n(2, std::chrono::seconds(1));
  Clock::time_point t{};
  for (int k = 0; k < 100; ++k) n.Frame(k % 4 != 0, t += milliseconds(10));
  FrameWindow w = n.Frames(t);
  EXPECT_EQ(w.frames, 100u);
  EXPECT_EQ(w.incomplete, 25u);
  w = n.Frames(t + milliseconds(500));
  EXPECT_EQ(w.frames, 50u);
  EXPECT_EQ(w.incomplete, 12u);
}

TEST(NetworkStats, RefusesAVehicleOutsideTheRosterAndABadWindow) {
  NetworkStats n(2);
  EXPECT_THROW(n.Received(2, 0, 0.0, false, Clock::time_point{}), std::out_of_range);
  EXPECT_THROW(n.Late(-1), std::out_of_range);
  EXPECT_THROW(NetworkStats(2, Clock::duration::zero()), std::invalid_argument);
}

TEST(NetworkStats, TheWindowIsBoundedInSamples) {
  NetworkStats n(1);
  Clock::time_point t{};
  const std::uint64_t total = NetworkStats::kMaxWindowSamples + 100;
  for (std::uint64_t seq = 0; seq < total; ++seq)
    n.Received(0, seq, 0.001, false, t += std::chrono::microseconds(100));
  EXPECT_EQ(n.Link(0, t).window_samples, NetworkStats::kMaxWindowSamples);
  EXPECT_EQ(n.Link(0, t).samples, total);
}

}  // namespace
}  // namespace fdi::services
