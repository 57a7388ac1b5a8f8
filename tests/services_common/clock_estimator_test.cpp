// ClockEstimator against a simulated true clock (tests/support/clock_simulator.hpp): NTP's
// offset and round trip per exchange, constant offsets up to int64's ends, drift tracked between
// exchanges, steps confirmed, lone outliers and malformed exchanges ignored, asymmetric delay
// covered by the uncertainty, jitter filtered, and ToReference/ToLocal inverse.
#include "fdi/services/clock_estimator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "clock_simulator.hpp"
#include "fdi/common/error.hpp"

namespace fdi::services {
namespace {

using clock_simulator::ClockSimulator;
using clock_simulator::Config;
using Outcome = ClockEstimator::Outcome;

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kSecond = 1'000'000'000;

// The estimate's error at local `t` against the truth [ns] (exact: int64 against int64).
double ErrorAt(const ClockEstimator& estimator, const ClockSimulator& sim, std::int64_t t) {
  return static_cast<double>(estimator.ToReference(t) - sim.TrueReference(t));
}

// What a run saw at its probes: from each reply to the next request, every period/10.
struct RunStats {
  double max_abs_error_ns = 0;
  int probes = 0;
  int uncovered = 0;  // probes with |error| beyond the reported uncertainty
  std::vector<double> abs_errors_ns;
  std::vector<Outcome> outcomes;
};

// `count` exchanges every `period` from `first_t1`; probes skipped for the first `warmup`
// exchanges (the estimate is probed after each exchange until the next one is sent).
RunStats Exchanges(ClockEstimator& estimator, ClockSimulator& sim, std::int64_t first_t1, int count,
                   std::int64_t period, int warmup = 0) {
  RunStats stats;
  for (int k = 0; k < count; ++k) {
    const std::int64_t t1 = first_t1 + k * period;
    const ClockExchange e = sim.Exchange(t1);
    stats.outcomes.push_back(estimator.Add(e));
    if (k < warmup || !estimator.synced()) continue;
    for (std::int64_t t = e.t4_ns; t < t1 + period; t += period / 10) {
      const double error = ErrorAt(estimator, sim, t);
      stats.max_abs_error_ns = std::max(stats.max_abs_error_ns, std::fabs(error));
      stats.abs_errors_ns.push_back(std::fabs(error));
      // 1 ns: the rounding of ToReference and of the simulated timestamps.
      if (std::fabs(error) > estimator.Estimate(t).uncertainty_ns + 1) ++stats.uncovered;
      ++stats.probes;
    }
  }
  return stats;
}

// The q-quantile (0 … 1) of `values`.
double Quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  return values.at(static_cast<std::size_t>(q * static_cast<double>(values.size() - 1)));
}

Config Symmetric(long double offset_ns, double drift_ppm, double one_way_ns, double jitter_ns = 0,
                 unsigned seed = 1) {
  Config c;
  c.offset_ns = offset_ns;
  c.drift_ppm = drift_ppm;
  c.request_delay_ns = c.reply_delay_ns = one_way_ns;
  c.jitter_ns = jitter_ns;
  c.seed = seed;
  return c;
}

TEST(ClockEstimator, OneExchangeGivesNtpsOffsetAndRoundTrip) {
  ClockEstimator estimator;
  EXPECT_FALSE(estimator.synced());
  // θ = ((t2−t1)+(t3−t4))/2 = (4000 + 3800)/2, δ = (t4−t1)−(t3−t2) = 300 − 100.
  ASSERT_EQ(estimator.Add({1000, 5000, 5100, 1300}), Outcome::kAccepted);
  ASSERT_TRUE(estimator.synced());
  const ClockEstimate e = estimator.Estimate(1150);  // the exchange's local midpoint
  EXPECT_DOUBLE_EQ(e.offset_ns, 3900);
  EXPECT_DOUBLE_EQ(e.round_trip_ns, 200);
  EXPECT_DOUBLE_EQ(e.uncertainty_ns, 101);  // δ/2 + the timestamps' 1 ns
  EXPECT_EQ(e.at_local_ns, 1150);
  EXPECT_EQ(e.reference_ns, 1150 + 3900);
  EXPECT_FALSE(e.drift_fitted);
  EXPECT_DOUBLE_EQ(e.drift_ppm, 0);
  // Away from it the drift is unknown within ±max_drift: the uncertainty grows at
  // PHI + max_drift (15 + 1000 ppm), 1.015 ms after 1 s.
  EXPECT_NEAR(estimator.Estimate(1150 + kSecond).uncertainty_ns, 101 + 1.015e6, 1e-3);
}

TEST(ClockEstimator, AnyConstantOffsetIsFoundToTheNanosecondWithSymmetricDelays) {
  // Up to ±10 s and far beyond: a Unix epoch against a steady clock, and close to int64's end.
  for (const long double offset :
       {0.0L, 0.3e9L, -0.3e9L, 10e9L, -10e9L, 1.7e18L, -1.7e18L, 9e18L}) {
    SCOPED_TRACE(static_cast<double>(offset));
    ClockSimulator sim(Symmetric(offset, 0, 2e6));
    ClockEstimator estimator;
    const RunStats stats = Exchanges(estimator, sim, sim.config().local_start_ns, 20, kSecond);
    EXPECT_LE(stats.max_abs_error_ns, 1);
    EXPECT_EQ(stats.uncovered, 0);
    const std::int64_t t = sim.config().local_start_ns + 19 * kSecond + 500 * kMs;
    const ClockEstimate e = estimator.Estimate(t);
    EXPECT_NEAR(e.offset_ns, static_cast<double>(offset), 1 + 1e-15 * std::fabs(double(offset)));
    EXPECT_EQ(e.reference_ns, sim.TrueReference(t));
    // The least round trip (4 ms + the 50 µs service time is not part of it) halved, plus the
    // dispersion since the last exchange.
    EXPECT_NEAR(e.round_trip_ns, 4e6, 1);
    EXPECT_LE(e.uncertainty_ns, 2e6 + 20e3);
    EXPECT_TRUE(e.drift_fitted);
    EXPECT_NEAR(e.drift_ppm, 0, 1e-3);
  }
}

TEST(ClockEstimator, DriftUpTo500PpmIsTrackedWithinAMillisecondBetweenExchangesAt1Hz) {
  for (const double drift : {-500.0, -200.0, 200.0, 500.0}) {
    SCOPED_TRACE(drift);
    ClockSimulator sim(Symmetric(0.3e9L, drift, 100e3, 10e3));
    ClockEstimator estimator;
    const RunStats stats = Exchanges(estimator, sim, sim.config().local_start_ns, 120, kSecond);
    // From the very first exchange: before the fit (3 exchanges over ≥ 1 s) the offset moves by
    // at most 0.5 ms in the second between two exchanges, beyond the 0.1 ms of half a round trip
    // (the uncertainty grows at max_drift until the drift is known).
    EXPECT_LT(stats.max_abs_error_ns, 1e6);
    EXPECT_EQ(stats.uncovered, 0);
    EXPECT_EQ(std::count(stats.outcomes.begin(), stats.outcomes.end(), Outcome::kAccepted), 120);
    const ClockEstimate e = estimator.Estimate(sim.config().local_start_ns + 120 * kSecond);
    EXPECT_TRUE(e.drift_fitted);
    EXPECT_FALSE(e.drift_clamped);
    EXPECT_NEAR(e.drift_ppm, drift, 1.0);
  }
}

TEST(ClockEstimator, ADriftBeyondTheBelievableIsClampedAndFlagged) {
  ClockSimulator sim(Symmetric(0, 2000, 1e6));
  ClockEstimator estimator;  // max_drift_ppm 1000
  Exchanges(estimator, sim, sim.config().local_start_ns, 10, kSecond);
  const ClockEstimate e = estimator.Estimate(sim.config().local_start_ns + 10 * kSecond);
  EXPECT_TRUE(e.drift_clamped);
  EXPECT_DOUBLE_EQ(e.drift_ppm, 1000);
}

TEST(ClockEstimator, AOneSecondStepIsConfirmedAndReconvergedWithinStepConfirmations) {
  for (const double step : {1e9, -1e9, 30e9}) {
    SCOPED_TRACE(step);
    Config c = Symmetric(0.3e9L, 100, 2e6);
    c.step_ns = step;
    c.step_at_local_ns = c.local_start_ns + 30 * kSecond + 500 * kMs;
    ClockSimulator sim(c);
    ClockEstimator estimator;
    Exchanges(estimator, sim, c.local_start_ns, 31, kSecond);  // exchanges at 0 … 30 s
    ASSERT_EQ(estimator.steps(), 0);
    ASSERT_FALSE(estimator.last_step());
    // The first two after the step depart: an outlier, then a candidate agreeing with it.
    const RunStats during = Exchanges(estimator, sim, c.local_start_ns + 31 * kSecond, 3, kSecond);
    EXPECT_EQ(during.outcomes,
              (std::vector<Outcome>{Outcome::kOutlier, Outcome::kStepCandidate, Outcome::kStep}));
    EXPECT_EQ(estimator.steps(), 1);
    ASSERT_TRUE(estimator.last_step());
    EXPECT_NEAR(estimator.last_step()->first, step, 1e6);
    const std::int64_t confirmed_at = estimator.last_step()->second;
    EXPECT_EQ(confirmed_at,
              sim.ExchangeWithDelays(c.local_start_ns + 33 * kSecond, 2e6, 2e6).t4_ns);
    // Right after the step: the drift kept, the new offset found.
    EXPECT_NEAR(estimator.Estimate(confirmed_at).drift_ppm, 100, 0.1);
    EXPECT_LE(std::fabs(ErrorAt(estimator, sim, confirmed_at)), 1e3);
    const RunStats after = Exchanges(estimator, sim, c.local_start_ns + 34 * kSecond, 30, kSecond);
    EXPECT_LE(after.max_abs_error_ns, 1e3);
    EXPECT_EQ(after.uncovered, 0);
    EXPECT_EQ(estimator.steps(), 1);
  }
}

TEST(ClockEstimator, ALongRoundTripAmongShortOnesBarelyMovesTheEstimate) {
  ClockSimulator sim(Symmetric(0.3e9L, 200, 1e6));
  ClockEstimator estimator;
  const std::int64_t start = sim.config().local_start_ns;
  Exchanges(estimator, sim, start, 20, kSecond);
  const std::int64_t probe = start + 20 * kSecond + 500 * kMs;
  const std::int64_t before = estimator.ToReference(probe);
  // 500 ms round trip: 499 ms on the way out. Its θ is 249 ms off, within its own ±250 ms: it
  // agrees with the estimate and is accepted, but the estimate does not rest on it (its
  // interval is the widest) and the drift fit weighs it 1/249 ms². What it moves is the
  // estimated spread of the drift (its θ is off by its whole bound, the others by nothing),
  // hence the dispersion rate: tens of µs, against its 249 ms.
  EXPECT_EQ(estimator.Add(sim.ExchangeWithDelays(start + 20 * kSecond, 499e6, 1e6)),
            Outcome::kAccepted);
  EXPECT_LE(std::abs(estimator.ToReference(probe) - before), 50e3);
  EXPECT_NEAR(estimator.Estimate(probe).round_trip_ns, 2e6, 100);  // 1 ms each way
  EXPECT_NEAR(estimator.Estimate(probe).drift_ppm, 200, 0.1);
  const RunStats after = Exchanges(estimator, sim, start + 21 * kSecond, 20, kSecond);
  EXPECT_LE(after.max_abs_error_ns, 50e3);
  EXPECT_EQ(after.uncovered, 0);
}

TEST(ClockEstimator, AGarbageReplyIsALoneOutlierAndChangesNothing) {
  ClockSimulator sim(Symmetric(10e9L, -300, 1e6));
  ClockEstimator estimator;
  const std::int64_t start = sim.config().local_start_ns;
  Exchanges(estimator, sim, start, 20, kSecond);
  const std::int64_t probe = start + 21 * kSecond;
  const ClockEstimate before = estimator.Estimate(probe);

  ClockExchange garbage = sim.Exchange(start + 20 * kSecond);
  garbage.t2_ns += 5 * kSecond;  // a reference clock's glitch: 5 s off
  garbage.t3_ns += 5 * kSecond;
  EXPECT_EQ(estimator.Add(garbage), Outcome::kOutlier);
  ClockExchange absurd = sim.Exchange(start + 20 * kSecond + 300 * kMs);
  absurd.t2_ns = absurd.t3_ns = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(estimator.Add(absurd), Outcome::kOutlier);  // disagrees with the first: a new run
  const ClockEstimate after = estimator.Estimate(probe);
  EXPECT_EQ(after.reference_ns, before.reference_ns);
  EXPECT_DOUBLE_EQ(after.uncertainty_ns, before.uncertainty_ns);
  EXPECT_DOUBLE_EQ(after.drift_ppm, before.drift_ppm);

  const RunStats rest = Exchanges(estimator, sim, start + 21 * kSecond, 20, kSecond);
  EXPECT_EQ(rest.outcomes.front(), Outcome::kAccepted);
  EXPECT_LE(rest.max_abs_error_ns, 1e3);
  EXPECT_EQ(estimator.steps(), 0);
  EXPECT_EQ(estimator.outliers(), 2);
}

TEST(ClockEstimator, ALoneGlitchBelowTheStepThresholdIsOutvoted) {
  ClockSimulator sim(Symmetric(0.3e9L, 100, 1e6));
  ClockEstimator estimator;
  const std::int64_t start = sim.config().local_start_ns;
  Exchanges(estimator, sim, start, 20, kSecond);
  const std::int64_t probe = start + 20 * kSecond + 500 * kMs;
  const std::int64_t before = estimator.ToReference(probe);
  ClockExchange glitch = sim.Exchange(start + 20 * kSecond);
  glitch.t2_ns += 10 * kMs;  // 10 ms off: within the step threshold, beyond its ± 1 ms
  glitch.t3_ns += 10 * kMs;
  EXPECT_EQ(estimator.Add(glitch), Outcome::kAccepted);
  EXPECT_LE(std::abs(estimator.ToReference(probe) - before), 100);
  const RunStats after = Exchanges(estimator, sim, start + 21 * kSecond, 20, kSecond);

  EXPECT_LE(after.max_abs_error_ns, 1e3);
  EXPECT_EQ(after.uncovered, 0);
}

TEST(ClockEstimator, ASmallStepIsFollowedOnceItHoldsHalfTheWindow) {
  Config c = Symmetric(0.3e9L, 100, 1e6);
  c.step_ns = 10e6;  // below the step threshold
  c.step_at_local_ns = c.local_start_ns + 20 * kSecond + 500 * kMs;
  ClockSimulator sim(c);
  ClockEstimator estimator;
  Exchanges(estimator, sim, c.local_start_ns, 21, kSecond);
  for (int k = 21; k < 60; ++k) {
    const std::int64_t t1 = c.local_start_ns + k * kSecond;
    EXPECT_EQ(estimator.Add(sim.Exchange(t1)), Outcome::kAccepted);
    const double error = ErrorAt(estimator, sim, t1 + 500 * kMs);
    if (k < 24) {
      EXPECT_NEAR(error, -10e6, 1e4) << k;  // outvoted by the exchanges before the step
    } else {
      EXPECT_LE(std::fabs(error), 1e3) << k;  // 4 of 8: a tie goes to the newest
    }
  }
  EXPECT_EQ(estimator.steps(), 0);
}

TEST(ClockEstimator, OutliersThatDisagreeWithEachOtherMakeNoStep) {
  ClockSimulator sim(Symmetric(0, 0, 1e6));
  ClockEstimator estimator;
  const std::int64_t start = sim.config().local_start_ns;
  Exchanges(estimator, sim, start, 10, kSecond);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> glitch(-100 * kSecond, 100 * kSecond);
  for (int k = 10; k < 20; ++k) {
    ClockExchange e = sim.Exchange(start + k * kSecond);
    const std::int64_t off = glitch(rng);
    e.t2_ns += off;
    e.t3_ns += off;
    EXPECT_EQ(estimator.Add(e), Outcome::kOutlier) << k;
  }
  EXPECT_EQ(estimator.steps(), 0);
  EXPECT_LE(std::fabs(ErrorAt(estimator, sim, start + 20 * kSecond)), 1);
}

TEST(ClockEstimator, AGarbageFirstExchangeIsStepAwayFrom) {
  ClockSimulator sim(Symmetric(0.3e9L, 0, 1e6));
  ClockEstimator estimator;
  const std::int64_t start = sim.config().local_start_ns;
  ClockExchange garbage = sim.Exchange(start);
  garbage.t2_ns -= 7 * kSecond;
  garbage.t3_ns -= 7 * kSecond;
  ASSERT_EQ(estimator.Add(garbage), Outcome::kAccepted);  // nothing to compare it with
  const RunStats stats = Exchanges(estimator, sim, start + kSecond, 10, kSecond);
  EXPECT_EQ(stats.outcomes[2], Outcome::kStep);
  EXPECT_EQ(estimator.steps(), 1);
  EXPECT_LE(std::fabs(ErrorAt(estimator, sim, start + 11 * kSecond)), 1);
}

TEST(ClockEstimator, AsymmetricDelayIsCoveredByTheUncertainty) {
  for (const double jitter : {0.0, 1e6}) {
    SCOPED_TRACE(jitter);
    Config c = Symmetric(-0.3e9L, 200, 0, jitter);
    c.request_delay_ns = 30e6;  // the request is slower than the reply
    c.reply_delay_ns = 2e6;
    ClockSimulator sim(c);
    ClockEstimator estimator;
    const RunStats stats = Exchanges(estimator, sim, c.local_start_ns, 60, kSecond);
    EXPECT_EQ(stats.uncovered, 0);
    // The error is real (θ is off by (30 − 2)/2 ms) and within the reported ± δ/2.
    EXPECT_GT(stats.max_abs_error_ns, 13e6);
    EXPECT_LE(stats.max_abs_error_ns, 16e6);
    const ClockEstimate e = estimator.Estimate(c.local_start_ns + 60 * kSecond);
    EXPECT_LE(e.uncertainty_ns, 16.1e6);
    EXPECT_NEAR(e.drift_ppm, 200, 5);
  }
}

// Each one-way delay uniform in [15, 25] ms: a single exchange's θ is off by up to ±5 ms. The
// filter's intersection is off by (least request delay − least reply delay)/2 over its window:
// with NTP's 8 exchanges that exceeds 2 ms now and then, with 16 it stays within (5 seeds × 120
// exchanges at 1 Hz, probed once the window is full).
TEST(ClockEstimator, OneWayJitterOf20Plus5MsKeepsTheOffsetWithin2Ms) {
  for (const int window : {8, 16}) {
    for (unsigned seed = 1; seed <= 5; ++seed) {
      for (const double drift : {0.0, 500.0}) {
        SCOPED_TRACE(testing::Message()
                     << "window " << window << ", seed " << seed << ", drift " << drift);
        ClockSimulator sim(Symmetric(10e9L, drift, 20e6, 5e6, seed));
        ClockEstimator::Options o;
        o.window = window;
        ClockEstimator estimator(o);
        const RunStats stats =
            Exchanges(estimator, sim, sim.config().local_start_ns, 120, kSecond, window);
        if (window == 8) {
          EXPECT_LE(Quantile(stats.abs_errors_ns, 0.95), 2.5e6);
          EXPECT_LE(stats.max_abs_error_ns, 3e6);
        } else {
          EXPECT_LE(stats.max_abs_error_ns, 2e6);
        }
        EXPECT_LE(Quantile(stats.abs_errors_ns, 0.5), 0.6e6);
        EXPECT_EQ(stats.uncovered, 0);
        EXPECT_EQ(estimator.steps(), 0);
        EXPECT_NEAR(estimator.Estimate(sim.config().local_start_ns).drift_ppm, drift, 20);
      }
    }
  }
}

TEST(ClockEstimator, MalformedDuplicatedOrOutOfOrderExchangesAreInvalidAndChangeNothing) {
  ClockSimulator sim(Symmetric(0.3e9L, 50, 1e6));
  ClockEstimator estimator;
  const std::int64_t start = sim.config().local_start_ns;
  Exchanges(estimator, sim, start, 10, kSecond);
  const ClockExchange last = sim.Exchange(start + 9 * kSecond);
  const std::int64_t probe = start + 10 * kSecond;
  const ClockEstimate before = estimator.Estimate(probe);

  const ClockExchange next = sim.Exchange(start + 10 * kSecond);
  ClockExchange reply_before_request = next;
  reply_before_request.t4_ns = next.t1_ns - 1;
  ClockExchange sent_before_received = next;
  sent_before_received.t3_ns = next.t2_ns - 1;
  // The reference took 1.002 µs longer than the round trip: one-way delays of −501 ns.
  const ClockExchange negative_round_trip =
      sim.ExchangeWithDelays(start + 10 * kSecond, -501, -501);
  ClockExchange garbage_t2 = next;
  garbage_t2.t2_ns = std::numeric_limits<std::int64_t>::min();
  ClockExchange out_of_order = sim.Exchange(start + 8 * kSecond + 500 * kMs);
  for (const ClockExchange& e : {reply_before_request, sent_before_received, negative_round_trip,
                                 garbage_t2, last, out_of_order}) {
    EXPECT_EQ(estimator.Add(e), Outcome::kInvalid) << e.t1_ns << " " << e.t2_ns;
  }
  const ClockEstimate after = estimator.Estimate(probe);
  EXPECT_EQ(after.reference_ns, before.reference_ns);
  EXPECT_DOUBLE_EQ(after.uncertainty_ns, before.uncertainty_ns);
  EXPECT_DOUBLE_EQ(after.drift_ppm, before.drift_ppm);
  EXPECT_EQ(estimator.outliers(), 0);

  // Within the clocks' 1 µs granularity a round trip may come out slightly negative.
  const ClockExchange granular = sim.ExchangeWithDelays(start + 10 * kSecond, -499, -499);
  EXPECT_EQ(estimator.Add(granular), Outcome::kAccepted);
  EXPECT_LT(estimator.Estimate(probe).round_trip_ns, -990);
  EXPECT_LE(std::fabs(ErrorAt(estimator, sim, probe)), 1e3);
}

TEST(ClockEstimator, ToReferenceAndToLocalAreInverseWithinANanosecond) {
  std::mt19937_64 rng(3);
  for (const long double offset : {0.0L, 10e9L, 1.7e18L, -5e17L}) {
    for (const double drift : {-500.0, 0.0, 500.0}) {
      SCOPED_TRACE(testing::Message() << static_cast<double>(offset) << " ns, " << drift << " ppm");
      ClockSimulator sim(Symmetric(offset, drift, 3e6, 1e6));
      ClockEstimator estimator;
      const std::int64_t start = sim.config().local_start_ns;
      Exchanges(estimator, sim, start, 30, kSecond);
      std::uniform_int_distribution<std::int64_t> day(start - 86'400 * kSecond,
                                                      start + 86'400 * kSecond);
      for (int i = 0; i < 2000; ++i) {
        const std::int64_t local = day(rng);
        const std::int64_t reference = estimator.ToReference(local);
        ASSERT_LE(std::abs(estimator.ToLocal(reference) - local), 1) << local;
        ASSERT_LE(std::abs(estimator.ToReference(estimator.ToLocal(reference)) - reference), 1);
        const ClockEstimate e = estimator.Estimate(local);
        ASSERT_EQ(e.reference_ns, reference);
        ASSERT_NEAR(static_cast<long double>(local) + e.offset_ns, reference,
                    1 + 1e-15 * std::fabs(static_cast<double>(offset)));
      }
    }
  }
}

TEST(ClockEstimator, ResultsBeyondInt64SaturateInsteadOfOverflowing) {
  ClockEstimator estimator;
  ASSERT_EQ(estimator.Add({0, 9'000'000'000'000'000'000, 9'000'000'000'000'000'000, 0}),
            Outcome::kAccepted);
  EXPECT_EQ(estimator.ToReference(1'000'000'000'000'000'000),
            std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(estimator.ToReference(0), 9'000'000'000'000'000'000);
  EXPECT_EQ(estimator.ToLocal(9'000'000'000'000'000'000), 0);
}

TEST(ClockEstimator, ResetForgetsEverything) {
  Config c = Symmetric(0.3e9L, 100, 1e6);
  c.step_ns = 1e9;
  c.step_at_local_ns = c.local_start_ns + 10 * kSecond + 500 * kMs;
  ClockSimulator sim(c);
  ClockEstimator estimator;
  Exchanges(estimator, sim, c.local_start_ns, 20, kSecond);
  ASSERT_EQ(estimator.steps(), 1);
  estimator.Reset();
  EXPECT_FALSE(estimator.synced());
  EXPECT_EQ(estimator.steps(), 0);
  EXPECT_FALSE(estimator.last_step());
  // t1 need not follow the exchanges before the reset.
  EXPECT_EQ(estimator.Add(sim.Exchange(c.local_start_ns)), Outcome::kAccepted);
  EXPECT_FALSE(estimator.Estimate(c.local_start_ns).drift_fitted);
}

TEST(ClockEstimator, AnEstimateBeforeAnyExchangeIsRefused) {
  const ClockEstimator estimator;
  EXPECT_THROW(estimator.Estimate(0), InvalidArgument);
  EXPECT_THROW(estimator.ToReference(0), InvalidArgument);
  EXPECT_THROW(estimator.ToLocal(0), InvalidArgument);
}

TEST(ClockEstimator, OptionsOutOfTheirDomainAreRefusedByName) {
  const auto refused = [](auto set, const char* name) {
    ClockEstimator::Options o;
    set(o);
    try {
      ClockEstimator estimator(o);
      ADD_FAILURE() << name << " accepted";
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  refused([](auto& o) { o.window = 0; }, "window");
  refused([](auto& o) { o.drift_window = 2; }, "drift window");
  refused([](auto& o) { o.max_drift_ppm = 0; }, "max drift");
  refused([](auto& o) { o.max_drift_ppm = NAN; }, "max drift");
  refused([](auto& o) { o.step_threshold_ns = -1; }, "step threshold");
  refused([](auto& o) { o.step_confirmations = 0; }, "step confirmations");
  refused([](auto& o) { o.dispersion_ppm = INFINITY; }, "dispersion");
  refused([](auto& o) { o.step_agreement_ns = -1; }, "step agreement");
  EXPECT_FALSE(ClockEstimator::WhyNotUsable(ClockEstimator::Options{}));
}

TEST(ClockEstimator, OutcomesHaveDistinctNames) {
  EXPECT_EQ(OutcomeName(Outcome::kAccepted), "accepted");
  EXPECT_EQ(OutcomeName(Outcome::kInvalid), "invalid");
  EXPECT_EQ(OutcomeName(Outcome::kOutlier), "outlier");
  EXPECT_EQ(OutcomeName(Outcome::kStepCandidate), "step candidate");
  EXPECT_EQ(OutcomeName(Outcome::kStep), "step");
}

}  // namespace
}  // namespace fdi::services
