// GapBridge: a vehicle missing from a frame gets its last sample again (the GPS fix not
// repeated) for at most max_gap_ticks frames, then is absent; a spacing missing because a
// truth (or the roadside scan) is gets its last value likewise; replayed spacings are never
// bridged.
#include "gap_bridge.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fdi::services {
namespace {

// A released frame of 3 vehicles at `tick`: `have` says whose sample (and truth) is there.
PendingFrame Frame(std::int64_t tick, std::vector<char> have) {
  PendingFrame p;
  p.tick = tick;
  p.have = have;
  p.have_truth = have;
  p.samples.resize(3);
  p.position_m.assign(3, 0.0);
  for (int v = 0; v < 3; ++v) {
    p.samples[v].vehicle = v;
    p.samples[v].tick = tick;
    p.samples[v].accel_m_s2 = 0.01 * static_cast<double>(tick) + v;
    p.samples[v].gps_fresh = true;
    p.position_m[v] = 10.0 - 0.75 * v;
  }
  return p;
}

pipeline::MonitorFrame Filled(const PendingFrame& p, double z) {
  pipeline::MonitorFrame f;
  FillSamples(p, 0.01, &f);
  f.roadside_gap_m.assign(2, z);
  for (std::size_t j = 0; j < 2; ++j) {
    if (!p.have_truth[j] || !p.have_truth[j + 1]) f.roadside_gap_m[j] = std::nan("");
  }
  return f;
}

TEST(GapBridge, AShortGapIsBridgedWithTheLastSampleAndALongOneIsAbsent) {
  GapBridge b(3, 2);
  PendingFrame p = Frame(0, {1, 1, 1});
  pipeline::MonitorFrame f = Filled(p, 0.5);
  b.Bridge(p, RoadsidePiece::kVehicleTruth, &f);
  for (int k = 1; k <= 3; ++k) {
    p = Frame(k, {1, 0, 1});
    f = Filled(p, 0.5);
    b.Bridge(p, RoadsidePiece::kVehicleTruth, &f);
    if (k <= 2) {
      EXPECT_FALSE(b.absent(1)) << k;
      EXPECT_DOUBLE_EQ(f.samples[1].accel_m_s2, 1.0) << "the sample of tick 0, held";
      EXPECT_EQ(f.samples[1].tick, k) << "stamped with this frame's tick";
      EXPECT_FALSE(f.samples[1].gps_fresh) << "a fix is never repeated";
      EXPECT_DOUBLE_EQ(f.roadside_gap_m[0], 0.5) << "the spacing beside it, held";
      EXPECT_DOUBLE_EQ(f.roadside_gap_m[1], 0.5);
    } else {
      EXPECT_TRUE(b.absent(1)) << "beyond 2 frames";
      EXPECT_TRUE(std::isnan(f.samples[1].accel_m_s2));
      EXPECT_TRUE(std::isnan(f.roadside_gap_m[0]));
      EXPECT_TRUE(b.absent(0) && b.absent(2)) << "the vehicles beside a missing spacing";
    }
  }
  EXPECT_EQ(b.bridged_samples(), 2u);
  // Back: bridged afresh from the new sample.
  p = Frame(4, {1, 1, 1});
  f = Filled(p, 0.52);
  b.Bridge(p, RoadsidePiece::kVehicleTruth, &f);
  EXPECT_FALSE(b.absent(1));
  EXPECT_DOUBLE_EQ(f.samples[1].accel_m_s2, 1.04);
}

TEST(GapBridge, ReplayedSpacingsAreDataAndNeverBridged) {
  GapBridge b(3, 5);
  PendingFrame p = Frame(0, {1, 1, 1});
  pipeline::MonitorFrame f = Filled(p, 0.5);
  b.Bridge(p, RoadsidePiece::kNone, &f);
  p = Frame(1, {1, 1, 1});
  f = Filled(p, 0.5);
  f.roadside_gap_m[0] = std::nan("");  // a recorded dropout
  b.Bridge(p, RoadsidePiece::kNone, &f);
  EXPECT_TRUE(std::isnan(f.roadside_gap_m[0]));
}

TEST(GapBridge, AVehicleNeverHeardIsAbsentAndZeroHoldBridgesNothing) {
  GapBridge b(3, 0);
  PendingFrame p = Frame(0, {1, 0, 1});
  pipeline::MonitorFrame f = Filled(p, 0.5);
  b.Bridge(p, RoadsidePiece::kVehicleTruth, &f);
  EXPECT_TRUE(b.absent(1));
  EXPECT_EQ(b.bridged_samples(), 0u);
}

// With a roadside scan, a lost scan (or a spacing it did not measure) is a gap of the spacings
// alone: held for max_gap_ticks frames, then absent; the vehicles' samples are not touched.
TEST(GapBridge, ALostRoadsideScanIsBridgedThenItsSpacingsAreAbsent) {
  GapBridge b(3, 2);
  PendingFrame p = Frame(0, {1, 1, 1});
  p.have_scan = true;
  p.scan_gap_m = {0.5, 0.6};
  pipeline::MonitorFrame f;
  FillSamples(p, 0.01, &f);
  f.roadside_gap_m = p.scan_gap_m;
  b.Bridge(p, RoadsidePiece::kScan, &f);
  for (int k = 1; k <= 3; ++k) {
    p = Frame(k, {1, 1, 1});
    p.have_scan = k != 2;  // tick 2's scan lost; ticks 1 and 3 lack spacing 1
    const double z0 = 0.5 + 0.01 * k;
    p.scan_gap_m = {z0, std::nan("")};
    FillSamples(p, 0.01, &f);
    f.roadside_gap_m = {p.have_scan ? z0 : std::nan(""), std::nan("")};
    b.Bridge(p, RoadsidePiece::kScan, &f);
    EXPECT_DOUBLE_EQ(f.roadside_gap_m[0], k == 2 ? 0.51 : z0) << "tick 2: tick 1's, held";
    if (k <= 2) {
      EXPECT_DOUBLE_EQ(f.roadside_gap_m[1], 0.6) << "spacing 1 held at tick " << k;
      EXPECT_FALSE(b.absent(2)) << k;
    } else {
      EXPECT_TRUE(std::isnan(f.roadside_gap_m[1])) << "beyond 2 frames";
      EXPECT_TRUE(b.absent(1) && b.absent(2));
      EXPECT_FALSE(b.absent(0));
    }
  }
  EXPECT_EQ(b.bridged_samples(), 0u);
}

}  // namespace
}  // namespace fdi::services
