// FrameAssembler: a frame is released once complete (or its missing pieces overtaken by newer
// ones of the same vehicle) or after the frame wait, in tick order;
// late and duplicate samples are refused; a silent vehicle is not waited for; truth counts
// towards completeness only in simulation, a roadside scan only when the spacings come from one.
#include "frame_assembler.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fdi::services {
namespace {

using namespace std::chrono_literals;
using Clock = FrameAssembler::Clock;
using Added = FrameAssembler::Added;

sim::SensorSample Sample(int vehicle, std::int64_t tick) {
  sim::SensorSample s;
  s.vehicle = vehicle;
  s.tick = tick;
  s.t_s = 0.01 * static_cast<double>(tick);
  s.accel_m_s2 = 0.1 * vehicle;
  return s;
}

const auto kNobodySilent = [](int) { return false; };

TEST(FrameAssembler, ACompleteFrameIsReleasedAtOnce) {
  FrameAssembler a(3, RoadsidePiece::kNone, 100ms);
  const auto t0 = Clock::now();
  PendingFrame f;
  for (int v = 0; v < 3; ++v) {
    EXPECT_FALSE(a.PopReady(t0, kNobodySilent, &f)) << "released before vehicle " << v;
    EXPECT_EQ(a.AddSample(Sample(v, 7), 100 + v, t0), Added::kAccepted);
  }
  ASSERT_TRUE(a.PopReady(t0, kNobodySilent, &f));
  EXPECT_EQ(f.tick, 7);
  EXPECT_EQ(f.newest_stamp_ns, 102);
  EXPECT_EQ(f.MissingList(), "");
  EXPECT_EQ(a.last_released(), 7);
}

// DDS delivers one writer's samples in order: once vehicle 1's tick 2 came, its tick 1 never
// will, and frame 1 goes at once (not after the frame wait) without it.
TEST(FrameAssembler, AVehiclesNewerSampleMeansItsMissingOlderOneIsNotWaitedFor) {
  FrameAssembler a(3, RoadsidePiece::kNone, 100ms);
  const auto t0 = Clock::now();
  for (int v : {0, 2}) a.AddSample(Sample(v, 1), 0, t0);
  PendingFrame f;
  EXPECT_FALSE(a.PopReady(t0 + 1ms, kNobodySilent, &f));
  a.AddSample(Sample(1, 2), 0, t0 + 2ms);
  ASSERT_TRUE(a.PopReady(t0 + 2ms, kNobodySilent, &f));
  EXPECT_EQ(f.tick, 1);
  EXPECT_EQ(f.MissingList(), " 1");
  // Frame 2 still waits for vehicles 0 and 2, whose newest is tick 1.
  EXPECT_FALSE(a.PopReady(t0 + 3ms, kNobodySilent, &f));
}

// With a roadside sensor of its own (fdi/roadside_scan) a frame waits for the one scan of its
// tick, not for any truth; a newer scan means the older will never come.
TEST(FrameAssembler, WithARoadsideScanAFrameWaitsForTheScanOfItsTick) {
  FrameAssembler a(3, RoadsidePiece::kScan, 100ms);
  const auto t0 = Clock::now();
  for (int v = 0; v < 3; ++v) a.AddSample(Sample(v, 1), 0, t0);
  PendingFrame f;
  EXPECT_FALSE(a.PopReady(t0 + 1ms, kNobodySilent, &f)) << "every sample, no scan yet";
  EXPECT_TRUE(a.AddScan(1, {0.5, 0.6}, t0 + 2ms));
  EXPECT_FALSE(a.AddScan(1, {9.0, 9.0}, t0 + 2ms)) << "a second scan of the tick";
  ASSERT_TRUE(a.PopReady(t0 + 2ms, kNobodySilent, &f));
  EXPECT_EQ(f.tick, 1);
  ASSERT_TRUE(f.have_scan);
  EXPECT_EQ(f.scan_gap_m, (std::vector<double>{0.5, 0.6}));
  EXPECT_FALSE(a.AddScan(1, {0.5, 0.6}, t0 + 3ms)) << "tick 1 is released";
  // Tick 2: the scan was lost, tick 3's came: frame 2 goes without waiting for the frame wait.
  for (int v = 0; v < 3; ++v) a.AddSample(Sample(v, 2), 0, t0 + 4ms);
  EXPECT_FALSE(a.PopReady(t0 + 4ms, kNobodySilent, &f));
  a.AddScan(3, {0.5, 0.6}, t0 + 5ms);
  ASSERT_TRUE(a.PopReady(t0 + 5ms, kNobodySilent, &f));
  EXPECT_EQ(f.tick, 2);
  EXPECT_FALSE(f.have_scan);
  EXPECT_TRUE(std::isnan(f.scan_gap_m[0]) && std::isnan(f.scan_gap_m[1]));
  // Tick 3 has its scan but no sample: released after the frame wait.
  EXPECT_FALSE(a.PopReady(t0 + 50ms, kNobodySilent, &f));
  ASSERT_TRUE(a.PopReady(t0 + 106ms, kNobodySilent, &f));
  EXPECT_EQ(f.tick, 3);
  EXPECT_EQ(f.MissingList(), " 0 1 2");
}

TEST(FrameAssembler, InSimulationANewerTruthSettlesOnlyTheTruth) {
  FrameAssembler a(2, RoadsidePiece::kVehicleTruth, 100ms);
  const auto t0 = Clock::now();
  for (int v : {0, 1}) {
    a.AddSample(Sample(v, 1), 0, t0);
    a.AddTruth(v, 1, 10.0 * v, t0);
  }
  a.AddSample(Sample(0, 2), 0, t0);
  a.AddTruth(0, 2, 0.0, t0);
  a.AddTruth(1, 3, 10.0, t0);  // vehicle 1's truth of tick 2 will never come; its sample may
  PendingFrame f;
  ASSERT_TRUE(a.PopReady(t0, kNobodySilent, &f));
  EXPECT_EQ(f.tick, 1);
  EXPECT_FALSE(a.PopReady(t0 + 1ms, kNobodySilent, &f)) << "vehicle 1's sample of tick 2 may come";
  a.AddSample(Sample(1, 2), 0, t0 + 2ms);
  ASSERT_TRUE(a.PopReady(t0 + 2ms, kNobodySilent, &f));
  EXPECT_EQ(f.tick, 2);
  EXPECT_EQ(f.MissingList(), "");
  EXPECT_FALSE(f.have_truth[1]);
}

TEST(FrameAssembler, AnIncompleteFrameWaitsForTheFrameWaitThenGoesWithoutTheMissing) {
  FrameAssembler a(3, RoadsidePiece::kNone, 100ms);
  const auto t0 = Clock::now();
  a.AddSample(Sample(0, 1), 0, t0);
  a.AddSample(Sample(2, 1), 0, t0 + 10ms);
  PendingFrame f;
  // The monitor sleeps until the frame wait of the oldest pending frame ends (no polling).
  ASSERT_TRUE(a.NextDeadline().has_value());
  EXPECT_EQ(*a.NextDeadline(), t0 + 100ms);
  EXPECT_FALSE(a.PopReady(t0 + 99ms, kNobodySilent, &f));
  ASSERT_TRUE(a.PopReady(t0 + 100ms, kNobodySilent, &f));
  EXPECT_EQ(f.MissingList(), " 1");
  EXPECT_FALSE(a.NextDeadline().has_value()) << "nothing pending, nothing due";
  pipeline::MonitorFrame m;
  EXPECT_FALSE(FillSamples(f, 0.01, &m));
  ASSERT_EQ(m.samples.size(), 3u);
  EXPECT_TRUE(std::isnan(m.samples[1].accel_m_s2));
  EXPECT_EQ(m.samples[1].vehicle, 1);
  EXPECT_EQ(m.samples[1].tick, 1);
  EXPECT_DOUBLE_EQ(m.samples[2].accel_m_s2, 0.2);
  EXPECT_DOUBLE_EQ(m.t_s, 0.01);
}

// One writer's samples come in order (DDS), but vehicles run apart: vehicle 0's ticks 1 and 2
// arrive before vehicle 1's tick 1. Frames still go in tick order, each once complete.
TEST(FrameAssembler, VehiclesRunningApartAreReleasedInTickOrderAndLateOnesRefused) {
  FrameAssembler a(2, RoadsidePiece::kNone, 100ms);
  const auto t0 = Clock::now();
  a.AddSample(Sample(0, 1), 0, t0);
  a.AddSample(Sample(0, 2), 0, t0);
  PendingFrame f;
  EXPECT_FALSE(a.PopReady(t0, kNobodySilent, &f)) << "tick 1 waits for vehicle 1";
  a.AddSample(Sample(1, 1), 0, t0 + 5ms);
  ASSERT_TRUE(a.PopReady(t0 + 5ms, kNobodySilent, &f));
  EXPECT_EQ(f.tick, 1);
  EXPECT_EQ(f.MissingList(), "");
  EXPECT_FALSE(a.PopReady(t0 + 5ms, kNobodySilent, &f)) << "tick 2 waits for vehicle 1";
  a.AddSample(Sample(1, 2), 0, t0 + 6ms);
  ASSERT_TRUE(a.PopReady(t0 + 6ms, kNobodySilent, &f));
  EXPECT_EQ(f.tick, 2);
  EXPECT_EQ(a.AddSample(Sample(0, 2), 0, t0 + 7ms), Added::kLate);
  EXPECT_EQ(a.AddSample(Sample(0, 1), 0, t0 + 7ms), Added::kLate);
  EXPECT_FALSE(a.AddTruth(0, 2, 1.0, t0 + 7ms));
}

TEST(FrameAssembler, ASecondSampleOfOneVehicleAndTickIsADuplicate) {
  FrameAssembler a(2, RoadsidePiece::kNone, 100ms);
  const auto t0 = Clock::now();
  EXPECT_EQ(a.AddSample(Sample(0, 3), 0, t0), Added::kAccepted);
  sim::SensorSample other = Sample(0, 3);
  other.accel_m_s2 = 99.0;
  EXPECT_EQ(a.AddSample(other, 0, t0), Added::kDuplicate);
  a.AddSample(Sample(1, 3), 0, t0);
  PendingFrame f;
  ASSERT_TRUE(a.PopReady(t0, kNobodySilent, &f));
  EXPECT_DOUBLE_EQ(f.samples[0].accel_m_s2, 0.0) << "the first sample is kept";
}

TEST(FrameAssembler, ASilentVehicleIsNotWaitedFor) {
  FrameAssembler a(3, RoadsidePiece::kNone, 100ms);
  const auto t0 = Clock::now();
  a.AddSample(Sample(0, 4), 0, t0);
  a.AddSample(Sample(1, 4), 0, t0);
  PendingFrame f;
  EXPECT_FALSE(a.PopReady(t0, kNobodySilent, &f));
  ASSERT_TRUE(a.PopReady(
      t0, [](int v) { return v == 2; }, &f));
  EXPECT_EQ(f.MissingList(), " 2");
}

TEST(FrameAssembler, InSimulationAFrameWaitsForEveryTruthToo) {
  FrameAssembler a(2, RoadsidePiece::kVehicleTruth, 100ms);
  const auto t0 = Clock::now();
  a.AddSample(Sample(0, 5), 0, t0);
  a.AddSample(Sample(1, 5), 0, t0);
  a.AddTruth(0, 5, 10.0, t0);
  PendingFrame f;
  EXPECT_FALSE(a.PopReady(t0, kNobodySilent, &f)) << "vehicle 1's truth is missing";
  EXPECT_TRUE(a.AddTruth(1, 5, 9.25, t0));
  ASSERT_TRUE(a.PopReady(t0, kNobodySilent, &f));
  EXPECT_DOUBLE_EQ(f.position_m[1], 9.25);
  EXPECT_TRUE(f.have_truth[0] && f.have_truth[1]);
}

TEST(FrameAssembler, TheFrameWaitAdaptsToLatePiecesWithinItsBounds) {
  FrameAssembler a(2, RoadsidePiece::kNone, 100ms, 1000ms);
  EXPECT_EQ(a.frame_wait(), 100ms);
  auto t = Clock::now();
  PendingFrame f;
  // Vehicle 1's samples come 200 ms after vehicle 0's: the first frame goes without it...
  a.AddSample(Sample(0, 1), 0, t);
  ASSERT_TRUE(a.PopReady(t + 100ms, kNobodySilent, &f));
  EXPECT_EQ(f.MissingList(), " 1");
  EXPECT_EQ(a.AddSample(Sample(1, 1), 0, t + 200ms), Added::kLate);
  // ... and the wait is now 1.5 × 200 ms: the next frame waits for it.
  EXPECT_NEAR(std::chrono::duration<double>(a.frame_wait()).count(), 0.3, 1e-6);
  t += 10ms;
  a.AddSample(Sample(0, 2), 0, t);
  EXPECT_FALSE(a.PopReady(t + 250ms, kNobodySilent, &f));
  a.AddSample(Sample(1, 2), 0, t + 200ms);
  ASSERT_TRUE(a.PopReady(t + 200ms, kNobodySilent, &f));
  EXPECT_EQ(f.MissingList(), "") << "complete with the adapted wait";
  // Never above the most: a piece 5 s late gives 1 s.
  a.AddSample(Sample(0, 3), 0, t);
  a.AddSample(Sample(1, 3), 0, t + 5000ms);
  EXPECT_EQ(a.frame_wait(), 1000ms);
  // Once the lags are small again for a whole window, back to the least.
  for (int k = 4; k < 4 + FrameAssembler::kLagWindow; ++k) {
    a.AddSample(Sample(0, k), 0, t);
    a.AddSample(Sample(1, k), 0, t);
    a.PopReady(t, kNobodySilent, &f);
  }
  EXPECT_EQ(a.frame_wait(), 100ms);
}

// Ticks of which nothing at all arrived are still ticks (336 ticks skipped with no
// alarm): released empty, in order, once the next tick with pieces is ready.
TEST(FrameAssembler, TicksOfWhichNothingArrivedAreReleasedEmptyInOrder) {
  FrameAssembler a(2, RoadsidePiece::kNone, 100ms);
  const auto t0 = Clock::now();
  PendingFrame f;
  for (int v = 0; v < 2; ++v) a.AddSample(Sample(v, 10), 0, t0);
  ASSERT_TRUE(a.PopReady(t0, kNobodySilent, &f));
  EXPECT_EQ(f.tick, 10);
  EXPECT_FALSE(f.nothing_arrived);
  // Ticks 11..13 lost for both vehicles; 14 arrives from vehicle 0 only.
  a.AddSample(Sample(0, 14), 0, t0);
  EXPECT_FALSE(a.PopReady(t0 + 50ms, kNobodySilent, &f)) << "14 is not ready: neither are 11..13";
  for (std::int64_t tick = 11; tick <= 13; ++tick) {
    ASSERT_TRUE(a.PopReady(t0 + 100ms, kNobodySilent, &f));
    EXPECT_EQ(f.tick, tick);
    EXPECT_TRUE(f.nothing_arrived);
    EXPECT_EQ(f.MissingList(), " 0 1");
    pipeline::MonitorFrame m;
    EXPECT_FALSE(FillSamples(f, 0.01, &m));
    EXPECT_TRUE(std::isnan(m.samples[0].accel_m_s2));
  }
  ASSERT_TRUE(a.PopReady(t0 + 100ms, kNobodySilent, &f));
  EXPECT_EQ(f.tick, 14);
  EXPECT_FALSE(f.nothing_arrived);
  EXPECT_EQ(f.MissingList(), " 1");
  EXPECT_EQ(a.filled_ticks(), 3u);
  EXPECT_EQ(a.skipped_ticks(), 0u);
  EXPECT_EQ(a.AddSample(Sample(1, 12), 0, t0 + 110ms), Added::kLate);
}

TEST(FrameAssembler, TheFirstFrameIsNotPrecededByEmptyOnesNorIsAGapBeyondTheBound) {
  FrameAssembler a(1, RoadsidePiece::kNone, 100ms);
  const auto t0 = Clock::now();
  PendingFrame f;
  a.AddSample(Sample(0, 4500), 0, t0);  // a monitor started mid-run
  ASSERT_TRUE(a.PopReady(t0, kNobodySilent, &f));
  EXPECT_EQ(f.tick, 4500);
  const std::int64_t far = 4500 + FrameAssembler::kMaxFilledTicks + 2;
  a.AddSample(Sample(0, far), 0, t0);
  ASSERT_TRUE(a.PopReady(t0, kNobodySilent, &f));
  EXPECT_EQ(f.tick, far);
  EXPECT_EQ(a.filled_ticks(), 0u);
  EXPECT_EQ(a.skipped_ticks(), static_cast<std::uint64_t>(FrameAssembler::kMaxFilledTicks + 1));
}

TEST(FrameAssembler, WithoutAMostTheWaitStaysPut) {
  FrameAssembler a(2, RoadsidePiece::kNone, 100ms);
  const auto t = Clock::now();
  a.AddSample(Sample(0, 1), 0, t);
  a.AddSample(Sample(1, 1), 0, t + 900ms);
  EXPECT_EQ(a.frame_wait(), 100ms);
}

}  // namespace
}  // namespace fdi::services
