#pragma once

// A true pair of clocks and the network between them, for ClockEstimator's tests and
// deploy/tools/clock_estimator_table: the reference clock as an exact function of the local one
// (offset, drift, an optional step), one-way delays per direction with uniform jitter, and the
// four timestamps an exchange would carry. Deterministic for a given seed.

#include <cmath>
#include <cstdint>
#include <random>

#include "fdi/services/clock_estimator.hpp"

namespace fdi::services::clock_simulator {

struct Config {
  std::int64_t local_start_ns = 1'000'000'000'000;  ///< the local (steady) clock at the start
  long double offset_ns = 0;                        ///< reference − local at local_start_ns
  double drift_ppm = 0;                             ///< d(reference − local)/d(local) × 1e6
  double step_ns = 0;                               ///< a step of the reference clock …
  std::int64_t step_at_local_ns = INT64_MAX;        ///< … from this local time on
  double request_delay_ns = 1e6;                    ///< one-way, local → reference (mean)
  double reply_delay_ns = 1e6;                      ///< one-way, reference → local (mean)
  double jitter_ns = 0;                             ///< each one-way delay ± this, uniform
  double service_ns = 50e3;                         ///< between t2 and t3 (local time)
  unsigned seed = 1;
};

class ClockSimulator {
 public:
  explicit ClockSimulator(Config config) : config_(config), rng_(config.seed) {}

  /// reference − local at `local_ns`, exactly (long double).
  long double TrueOffset(long double local_ns) const {
    long double offset = config_.offset_ns + static_cast<long double>(config_.drift_ppm) * 1e-6L *
                                                 (local_ns - config_.local_start_ns);
    if (local_ns >= config_.step_at_local_ns) offset += config_.step_ns;
    return offset;
  }
  /// The reference clock at `local_ns`, rounded to its ns.
  std::int64_t TrueReference(std::int64_t local_ns) const {
    const long double local = static_cast<long double>(local_ns);
    return std::llroundl(local + TrueOffset(local));
  }

  /// An exchange whose request leaves at local `t1_ns`, each one-way delay drawn with jitter.
  ClockExchange Exchange(std::int64_t t1_ns) {
    return ExchangeWithDelays(t1_ns, Draw(config_.request_delay_ns), Draw(config_.reply_delay_ns));
  }
  /// An exchange with the given one-way delays [ns] (no jitter drawn).
  ClockExchange ExchangeWithDelays(std::int64_t t1_ns, double request_ns, double reply_ns) const {
    const long double received = t1_ns + static_cast<long double>(request_ns);
    const long double sent = received + static_cast<long double>(config_.service_ns);
    ClockExchange e;
    e.t1_ns = t1_ns;
    e.t2_ns = std::llroundl(received + TrueOffset(received));
    e.t3_ns = std::llroundl(sent + TrueOffset(sent));
    e.t4_ns = std::llroundl(sent + static_cast<long double>(reply_ns));
    return e;
  }

  const Config& config() const { return config_; }

 private:
  double Draw(double mean_ns) {
    if (config_.jitter_ns <= 0) return mean_ns;
    return std::uniform_real_distribution<double>(mean_ns - config_.jitter_ns,
                                                  mean_ns + config_.jitter_ns)(rng_);
  }

  Config config_;
  std::mt19937_64 rng_;
};

}  // namespace fdi::services::clock_simulator
