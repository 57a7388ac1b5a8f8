// The Gilbert–Elliott channel of the lab's channel stage: over many simulated packets its mean
// loss and its mean burst length (in packets, and in seconds for the chain in time) are what
// was set, within ±10 %; the same seed gives the same losses; bad input is refused by name.
#include "gilbert_elliott.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "fdi/common/error.hpp"

namespace fdi::lab {
namespace {

struct Measured {
  double loss = 0;           // fraction of the packets lost
  double burst_packets = 0;  // mean run of consecutive losses
  double burst_s = 0;        // mean run duration: its packets × the packet spacing
  std::uint64_t bursts = 0;
};

// `count` packets at `rate_hz` (evenly spaced) through a channel of `params`.
Measured Simulate(const GilbertElliottParams& params, std::uint64_t seed, int count,
                  double rate_hz) {
  GilbertElliott channel(params, seed);
  std::uint64_t lost = 0, runs = 0;
  bool previous = false;
  for (int k = 0; k < count; ++k) {
    const bool l = channel.Lose(k / rate_hz);
    if (l) ++lost;
    if (l && !previous) ++runs;
    previous = l;
  }
  // The channel's own counts are the same.
  EXPECT_EQ(channel.counts().packets, static_cast<std::uint64_t>(count));
  EXPECT_EQ(channel.counts().dropped, lost);
  EXPECT_EQ(channel.counts().bursts, runs);
  Measured m;
  m.loss = static_cast<double>(lost) / count;
  m.bursts = runs;
  m.burst_packets = runs > 0 ? static_cast<double>(lost) / runs : 0;
  m.burst_s = m.burst_packets / rate_hz;
  return m;
}

void ExpectWithin10Percent(double measured, double set, const std::string& what) {
  EXPECT_NEAR(measured, set, 0.1 * set) << what << ": measured " << measured << ", set " << set;
}

TEST(GilbertElliott, BurstPacketsGiveTheirLossAndBurstLength) {
  // {L %, N packets}; 10^6 packets give thousands of bursts (standard error of the mean burst
  // about 1 %, of the mean loss about 1 %).
  for (const auto& [loss, n] : std::vector<std::pair<double, double>>{{30, 3}, {10, 5}, {2, 2}}) {
    const Measured m = Simulate(BurstPacketsChain(loss, n), 11, 1000000, 1000);
    ExpectWithin10Percent(m.loss, loss / 100, "mean loss");
    ExpectWithin10Percent(m.burst_packets, n, "mean burst [packets]");
    EXPECT_GT(m.bursts, 5000u);
  }
}

TEST(GilbertElliott, NetemParametersGiveTheirLossAndBadPeriod) {
  // p 1 %, r 10 %, all lost in Bad: L = p/(p+r) = 1/11, bursts of 1/r = 10 packets.
  const Measured m = Simulate(PerPacketChain(1, 10), 3, 1000000, 1000);
  ExpectWithin10Percent(m.loss, 1.0 / 11, "mean loss");
  ExpectWithin10Percent(m.burst_packets, 10, "mean burst [packets]");
  // A Bad state that loses half and a Good one that loses 1 %: L = π·0.5 + (1−π)·0.01.
  const GilbertElliottParams g = PerPacketChain(5, 20, 50, 1);
  EXPECT_NEAR(MeanLoss(g), 0.2 * 0.5 + 0.8 * 0.01, 1e-12);
  ExpectWithin10Percent(Simulate(g, 4, 1000000, 1000).loss, MeanLoss(g), "mean loss, partial");
  // No loss in either state: nothing lost, whatever the chain does.
  EXPECT_EQ(Simulate(PerPacketChain(50, 50, 0, 0), 5, 10000, 1000).loss, 0.0);
}

TEST(GilbertElliott, BurstSecondsGiveTheirLossAndBurstDuration) {
  // {L %, B s, packets/s}: fades of 0.05 .. 2 s. Packet spacing Δ: a run of n packets is n·Δ;
  // the sampled chain's runs are longer than B by about (a+b)·Δ/2 (≤ 1.3 % here).
  struct Case {
    double loss, burst_s, rate_hz;
    int count;
  };
  for (const Case& c : {Case{20, 0.05, 1000, 2000000}, Case{5, 0.2, 200, 4000000},
                        Case{50, 1, 100, 1000000}, Case{30, 2, 100, 2000000}}) {
    const GilbertElliottParams g = BurstSecondsChain(c.loss, c.burst_s);
    EXPECT_NEAR(MeanLoss(g), c.loss / 100, 1e-12);
    const Measured m = Simulate(g, 7, c.count, c.rate_hz);
    const std::string what = std::to_string(c.loss) + " % in " + std::to_string(c.burst_s) + " s";
    ExpectWithin10Percent(m.loss, c.loss / 100, "mean loss, " + what);
    ExpectWithin10Percent(m.burst_s, c.burst_s, "mean burst [s], " + what);
    ExpectWithin10Percent(m.burst_packets, c.burst_s * c.rate_hz, "mean burst [packets], " + what);
    EXPECT_GT(m.bursts, 2000u) << what;
  }
}

TEST(GilbertElliott, TimedChainIsSampledExactlyFromTheElapsedTime) {
  // 20 % in 20 ms bursts at 1000 packets/s: the sampled chain stays Bad from one packet to the
  // next with π + (1−π)·e^{−(a+b)Δ}, so its runs last 1/((1−π)(1−e^{−(a+b)Δ})) = 20.63 packets
  // (a first-order step, 1 − bΔ, would give 20.0).
  const double a = 1 / (0.02 * 0.8 / 0.2), b = 1 / 0.02, pi = a / (a + b);
  const double expected = 1 / ((1 - pi) * (1 - std::exp(-(a + b) * 1e-3)));
  const Measured m = Simulate(BurstSecondsChain(20, 0.02), 9, 4000000, 1000);
  EXPECT_NEAR(m.burst_packets, expected, 0.02 * expected);
  // Packets far apart (100 s ≫ B + G) see independent states: runs of 1/(1−L) packets.
  const Measured apart = Simulate(BurstSecondsChain(20, 0.02), 9, 200000, 0.01);
  EXPECT_NEAR(apart.loss, 0.2, 0.01);
  EXPECT_NEAR(apart.burst_packets, 1 / 0.8, 0.03);
  // Packets at the same time share the state: all lost or none of them, per instant.
  GilbertElliott same(BurstSecondsChain(50, 1), 2);
  const bool first = same.Lose(5);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(same.Lose(5), first);
  // A time going back counts as the same time.
  EXPECT_EQ(same.Lose(4), first);
}

TEST(GilbertElliott, SameSeedSameLosses) {
  auto sequence = [](const GilbertElliottParams& g, std::uint64_t seed) {
    GilbertElliott c(g, seed);
    std::vector<bool> lost;
    for (int k = 0; k < 20000; ++k) lost.push_back(c.Lose(k * 1e-3));
    return lost;
  };
  for (const GilbertElliottParams& g :
       {PerPacketChain(2, 30, 90, 1), BurstPacketsChain(20, 4), BurstSecondsChain(20, 0.05)}) {
    EXPECT_EQ(sequence(g, 7), sequence(g, 7));
    EXPECT_NE(sequence(g, 7), sequence(g, 8));
  }
}

// `make` throws fdi::InvalidArgument whose message contains `part`.
template <typename F>
void ExpectRefused(F make, const std::string& part) {
  try {
    make();
    ADD_FAILURE() << "accepted; expected a refusal saying '" << part << "'";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(GilbertElliott, BadInputIsRefusedWithItsReason) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (double l : {0.0, 100.0, -5.0, 120.0, nan}) {
    ExpectRefused([&] { BurstPacketsChain(l, 3); }, "mean loss must be a percentage in (0, 100)");
    ExpectRefused([&] { BurstSecondsChain(l, 0.5); }, "mean loss must be a percentage in (0, 100)");
  }
  for (double n : {0.0, 0.5, -1.0, nan, inf}) {
    ExpectRefused([&] { BurstPacketsChain(20, n); },
                  "mean burst length must be a finite number of packets >= 1");
  }
  ExpectRefused([] { BurstPacketsChain(80, 1); }, "needs P(good to bad) > 1");
  for (double s : {0.0, -0.1, nan, inf}) {
    ExpectRefused([&] { BurstSecondsChain(20, s); },
                  "mean burst duration must be a finite number of seconds > 0");
  }
  ExpectRefused([] { PerPacketChain(-1, 10); }, "p (good to bad) must be a percentage in [0, 100]");
  ExpectRefused([] { PerPacketChain(nan, 10); }, "(got nan)");
  ExpectRefused([] { PerPacketChain(1, 101); }, "r (bad to good) must be a percentage in [0, 100]");
  ExpectRefused([] { PerPacketChain(1, 0); }, "the bad state is never left");
  ExpectRefused([] { PerPacketChain(1, 10, 101); }, "bad-state loss must be a percentage");
  ExpectRefused([] { PerPacketChain(1, 10, 100, nan); }, "good-state loss must be a percentage");
}

TEST(GilbertElliott, DescribesItselfForTheLogs) {
  EXPECT_EQ(Describe(BurstSecondsChain(20, 0.5)), "loss 20% in bursts of 500 ms");
  EXPECT_EQ(Describe(PerPacketChain(1, 10)),
            "p 1%, r 10%, bad-state loss 100%, good-state loss 0% (mean loss 9.09091%, bad "
            "periods of 10 packets)");
}

}  // namespace
}  // namespace fdi::lab
