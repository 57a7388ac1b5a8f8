#include "gilbert_elliott.hpp"

#include <cmath>
#include <cstdio>

#include "fdi/common/error.hpp"

namespace fdi::lab {
namespace {

std::string Number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", x);
  return buffer;
}

// [min, max] %, or (min, max) with `open`; NaN fails every comparison, so it is refused too.
void CheckPercent(const char* what, double pct, double min, double max, bool open,
                  const char* why = "") {
  const bool ok = open ? (pct > min && pct < max) : (pct >= min && pct <= max);
  if (!ok) {
    throw InvalidArgument(std::string(what) + " must be a percentage in " + (open ? "(" : "[") +
                          Number(min) + ", " + Number(max) + (open ? ")" : "]") + why + " (got " +
                          Number(pct) + ")");
  }
}

}  // namespace

GilbertElliottParams PerPacketChain(double p_pct, double r_pct, double bad_loss_pct,
                                    double good_loss_pct) {
  CheckPercent("Gilbert-Elliott p (good to bad)", p_pct, 0, 100, false);
  CheckPercent("Gilbert-Elliott r (bad to good)", r_pct, 0, 100, false);
  if (r_pct == 0) {
    throw InvalidArgument(
        "Gilbert-Elliott r (bad to good) must be > 0: with r = 0 the bad state is never left");
  }
  CheckPercent("bad-state loss", bad_loss_pct, 0, 100, false);
  CheckPercent("good-state loss", good_loss_pct, 0, 100, false);
  GilbertElliottParams g;
  g.p = p_pct / 100;
  g.r = r_pct / 100;
  g.bad_loss = bad_loss_pct / 100;
  g.good_loss = good_loss_pct / 100;
  return g;
}

GilbertElliottParams BurstPacketsChain(double loss_pct, double burst_packets) {
  CheckPercent("mean loss", loss_pct, 0, 100, true);
  if (!(burst_packets >= 1) || !std::isfinite(burst_packets)) {
    throw InvalidArgument("mean burst length must be a finite number of packets >= 1 (got " +
                          Number(burst_packets) + ")");
  }
  // Simple Gilbert: π_bad = p/(p+r) = L with r = 1/N gives p = r·L/(1−L).
  const double l = loss_pct / 100;
  GilbertElliottParams g;
  g.r = 1 / burst_packets;
  g.p = g.r * l / (1 - l);
  if (g.p > 1) {
    throw InvalidArgument("mean loss " + Number(loss_pct) + " % in bursts of " +
                          Number(burst_packets) +
                          " packets needs P(good to bad) > 1: give longer bursts or less loss");
  }
  return g;
}

GilbertElliottParams BurstSecondsChain(double loss_pct, double burst_s) {
  CheckPercent("mean loss", loss_pct, 0, 100, true);
  if (!(burst_s > 0) || !std::isfinite(burst_s)) {
    throw InvalidArgument("mean burst duration must be a finite number of seconds > 0 (got " +
                          Number(burst_s) + ")");
  }
  const double l = loss_pct / 100;
  GilbertElliottParams g;
  g.timed = true;
  g.mean_bad_s = burst_s;
  g.mean_good_s = burst_s * (1 - l) / l;  // π_bad = B/(B+G) = L
  return g;
}

namespace {

double StationaryBad(const GilbertElliottParams& g) {
  if (g.timed) return g.mean_bad_s / (g.mean_bad_s + g.mean_good_s);
  return g.p / (g.p + g.r);
}

}  // namespace

double MeanLoss(const GilbertElliottParams& g) {
  const double pi_bad = StationaryBad(g);
  return pi_bad * g.bad_loss + (1 - pi_bad) * g.good_loss;
}

std::string Describe(const GilbertElliottParams& g) {
  if (g.timed) {
    return "loss " + Number(100 * MeanLoss(g)) + "% in bursts of " + Number(1e3 * g.mean_bad_s) +
           " ms";
  }
  return "p " + Number(100 * g.p) + "%, r " + Number(100 * g.r) + "%, bad-state loss " +
         Number(100 * g.bad_loss) + "%, good-state loss " + Number(100 * g.good_loss) +
         "% (mean loss " + Number(100 * MeanLoss(g)) + "%, bad periods of " + Number(1 / g.r) +
         " packets)";
}

GilbertElliott::GilbertElliott(const GilbertElliottParams& params, std::uint64_t seed)
    : params_(params), rng_(seed) {}

bool GilbertElliott::NextState(double t_s) {
  const double u = uniform_(rng_);
  if (!started_) {  // the stationary distribution
    started_ = true;
    last_t_s_ = t_s;
    return u < StationaryBad(params_);
  }
  if (!params_.timed) return bad_ ? u >= params_.r : u < params_.p;
  // The continuous-time chain's transition over dt (header comment).
  const double dt = t_s > last_t_s_ ? t_s - last_t_s_ : 0.0;
  if (t_s > last_t_s_) last_t_s_ = t_s;
  const double a = 1 / params_.mean_good_s, b = 1 / params_.mean_bad_s;
  const double pi_bad = StationaryBad(params_);  // a/(a+b)
  const double decay = std::exp(-(a + b) * dt);
  const double p_bad = bad_ ? pi_bad + (1 - pi_bad) * decay : pi_bad * (1 - decay);
  return u < p_bad;
}

bool GilbertElliott::Lose(double t_s) {
  bad_ = NextState(t_s);
  const double loss = bad_ ? params_.bad_loss : params_.good_loss;
  // Drawn even when the loss is 0 or 1, so that the sequence depends on the seed only.
  const bool lost = uniform_(rng_) < loss;
  ++counts_.packets;
  if (lost) {
    ++counts_.dropped;
    if (!last_lost_) ++counts_.bursts;
  }
  last_lost_ = lost;
  return lost;
}

}  // namespace fdi::lab
