#pragma once
// Bursty packet loss of the lab's channel stage (deploy/netlab.sh impair --burst/--burst-packets/
// --ge, docs/NETWORK.md "Bursty loss (Gilbert–Elliott)"): a two-state Markov chain, Good and Bad,
// with a loss probability in each state (Gilbert 1960, "Capacity of a burst-noise channel";
// Elliott 1963, "Estimates of error rates for codes on burst-noise channels").
//
// Two chains:
//  - per packet (netem's `loss gemodel p r 1-h 1-k`): before each packet the chain steps once,
//    Good→Bad with probability p, Bad→Good with probability r; the packet is then lost with the
//    loss probability of the state it finds. Stationary P(Bad) = p/(p+r); a Bad period lasts
//    1/r packets on average (geometric).
//  - in time: a continuous-time chain with mean Good sojourn G and mean Bad sojourn B seconds
//    (rates a = 1/G out of Good, b = 1/B out of Bad), sampled exactly at each packet's time from
//    the time dt since the previous packet (the two-state chain's transition function):
//      π_bad = a/(a+b),
//      P(Bad | was Bad)  = π_bad + (1−π_bad)·e^{−(a+b)·dt},
//      P(Bad | was Good) = π_bad·(1 − e^{−(a+b)·dt}).
//    A fade then lasts B seconds on average whatever the packet rate.
// Both start in their stationary distribution, so that the first packets already see the mean
// loss. Seeded std::mt19937_64: the same seed gives the same losses for the same packet times.
#include <cstdint>
#include <random>
#include <string>

namespace fdi::lab {

/// A Gilbert–Elliott channel's parameters. Probabilities are fractions in [0, 1].
struct GilbertElliottParams {
  bool timed = false;      // false: the per-packet chain (p, r); true: the chain in time (G, B)
  double p = 0;            // per packet: P(Good→Bad)
  double r = 1;            // per packet: P(Bad→Good)
  double mean_good_s = 0;  // timed: mean Good sojourn G [s]
  double mean_bad_s = 0;   // timed: mean Bad sojourn B [s]
  double bad_loss = 1;     // loss probability in Bad (netem's 1-h)
  double good_loss = 0;    // loss probability in Good (netem's 1-k)
};

// The factories check their input and throw fdi::InvalidArgument naming the bad value.

/// netem's parameterisation, in percent: p = P(Good→Bad), r = P(Bad→Good) per packet, the loss
/// in the Bad state (netem's "1-h") and in the Good state (netem's "1-k"). p in [0, 100],
/// r in (0, 100] (r = 0 never leaves Bad), the losses in [0, 100].
GilbertElliottParams PerPacketChain(double p_pct, double r_pct, double bad_loss_pct = 100,
                                    double good_loss_pct = 0);

/// Simple Gilbert (no loss in Good, all lost in Bad) from the mean loss L in (0, 100) % and the
/// mean burst length N ≥ 1 packets: r = 1/N, p = r·L/(1−L).
GilbertElliottParams BurstPacketsChain(double loss_pct, double burst_packets);

/// Simple Gilbert in time from the mean loss L in (0, 100) % and the mean burst (Bad sojourn)
/// B > 0 seconds, finite: G = B·(1−L)/L, so that π_bad = B/(B+G) = L.
GilbertElliottParams BurstSecondsChain(double loss_pct, double burst_s);

/// The stationary loss probability of `params`: π_bad·bad_loss + (1−π_bad)·good_loss.
double MeanLoss(const GilbertElliottParams& params);

/// "loss 20% in bursts of 500 ms" / "loss 9.09% in bursts of 10 packets" /
/// "p 1%, r 10%, bad-state loss 100%, good-state loss 0%" — for logs.
std::string Describe(const GilbertElliottParams& params);

/// What a channel has done so far. A burst is a run of consecutive lost packets.
struct LossCounts {
  std::uint64_t packets = 0;
  std::uint64_t dropped = 0;
  std::uint64_t bursts = 0;
};

class GilbertElliott {
 public:
  GilbertElliott(const GilbertElliottParams& params, std::uint64_t seed);

  /// Whether the packet arriving at `t_s` (seconds on any monotonic clock; used by the timed
  /// chain only, a time before the previous packet's counts as the same time) is lost.
  bool Lose(double t_s);

  bool bad() const { return bad_; }
  const LossCounts& counts() const { return counts_; }
  const GilbertElliottParams& params() const { return params_; }

 private:
  bool NextState(double t_s);

  GilbertElliottParams params_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  bool started_ = false;
  bool bad_ = false;
  bool last_lost_ = false;
  double last_t_s_ = 0;
  LossCounts counts_;
};

}  // namespace fdi::lab
