// clock_estimator_table: ClockEstimator's error against a simulated true clock
// (tests/support/clock_simulator.hpp), as a table over set offset × one-way delay jitter × drift.
// Each run: exchanges at --rate-hz for --seconds; after every exchange the estimate is read every
// 50 ms of local time until the next one (the prediction the services would use), and |error| =
// |ToReference(t) − true reference(t)| is summed up as median, p95 and max, with the share of
// reads whose |error| lies within the reported uncertainty. A one-way delay is 1 ms + U[0,
// 2·jitter] (so jitter J is ±J about its mean) in each direction independently.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "clock_simulator.hpp"
#include "fdi/services/clock_estimator.hpp"

namespace {

using fdi::services::ClockEstimator;
using fdi::services::clock_simulator::ClockSimulator;
using fdi::services::clock_simulator::Config;

struct Row {
  std::string label;
  Config config;
};

struct Result {
  double median_ns = 0, p95_ns = 0, max_ns = 0, max_after_10s_ns = 0, covered = 0;
  int steps = 0;
};

Result Run(const Config& config, const ClockEstimator::Options& options, double seconds,
           double rate_hz) {
  ClockSimulator sim(config);
  ClockEstimator estimator(options);
  const auto period_ns = static_cast<std::int64_t>(1e9 / rate_hz);
  const auto read_ns = std::min<std::int64_t>(50'000'000, period_ns);
  const auto count = static_cast<int>(seconds * rate_hz);
  std::vector<double> errors;
  double max_after_10s = 0;
  int covered = 0;
  for (int k = 0; k < count; ++k) {
    const std::int64_t t1 = config.local_start_ns + k * period_ns;
    const auto exchange = sim.Exchange(t1);
    estimator.Add(exchange);
    if (!estimator.synced()) continue;
    for (std::int64_t t = exchange.t4_ns; t < t1 + period_ns; t += read_ns) {
      const double error =
          std::fabs(static_cast<double>(estimator.ToReference(t) - sim.TrueReference(t)));
      errors.push_back(error);
      if (error <= estimator.Estimate(t).uncertainty_ns + 1) ++covered;
      if (t - config.local_start_ns >= 10'000'000'000)
        max_after_10s = std::max(max_after_10s, error);
    }
  }
  Result r;
  if (errors.empty()) return r;
  r.covered = 100.0 * covered / static_cast<double>(errors.size());
  std::sort(errors.begin(), errors.end());
  r.median_ns = errors[errors.size() / 2];
  r.p95_ns = errors[static_cast<std::size_t>(0.95 * static_cast<double>(errors.size() - 1))];
  r.max_ns = errors.back();
  r.max_after_10s_ns = max_after_10s;
  r.steps = estimator.steps();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ClockEstimator's |error| against a simulated clock: offset × jitter × drift."};
  double seconds = 60, rate_hz = 2;
  unsigned seed = 1;
  ClockEstimator::Options options;
  app.add_option("--window", options.window, "the clock filter's window [exchanges]")
      ->check(CLI::PositiveNumber);
  app.add_option("--seconds", seconds, "simulated run length [s]")->check(CLI::PositiveNumber);
  app.add_option("--rate-hz", rate_hz, "exchanges per second")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "jitter seed");
  CLI11_PARSE(app, argc, argv);

  std::vector<Row> rows;
  for (const double offset_s : {0.0, 0.3, 10.0}) {
    for (const double jitter_ms : {0.0, 5.0, 20.0}) {
      for (const double drift_ppm : {0.0, 200.0, 500.0}) {
        Config c;
        c.offset_ns = offset_s * 1e9L;
        c.drift_ppm = drift_ppm;
        c.jitter_ns = jitter_ms * 1e6;
        c.request_delay_ns = c.reply_delay_ns = 1e6 + c.jitter_ns;
        c.seed = seed;
        char label[64];
        std::snprintf(label, sizeof label, "%5.1f s  %4.0f ms  %4.0f ppm", offset_s, jitter_ms,
                      drift_ppm);
        rows.push_back({label, c});
      }
    }
  }
  // Beyond the grid: a Unix-epoch offset, asymmetric delays, a 1 s step.
  Config epoch;
  epoch.offset_ns = 1.7e18L;
  epoch.drift_ppm = -500;
  epoch.jitter_ns = 5e6;
  epoch.request_delay_ns = epoch.reply_delay_ns = 6e6;
  epoch.seed = seed;
  rows.push_back({"1.7e18 ns, 5 ms, -500 ppm", epoch});
  Config asymmetric;
  asymmetric.offset_ns = 0.3e9L;
  asymmetric.request_delay_ns = 30e6;
  asymmetric.reply_delay_ns = 2e6;
  asymmetric.seed = seed;
  rows.push_back({"asym. 30/2 ms, 0 ppm", asymmetric});
  Config step;
  step.offset_ns = 0.3e9L;
  step.drift_ppm = 200;
  step.step_ns = 1e9;
  step.step_at_local_ns = step.local_start_ns + 30'000'000'000;
  step.seed = seed;
  rows.push_back({"1 s step at 30 s, 200 ppm", step});

  std::printf("%d exchanges at %.3g Hz over %.3g s, window %d, seed %u; |error| in ms\n",
              static_cast<int>(seconds * rate_hz), rate_hz, seconds, options.window, seed);
  std::printf("%-27s %9s %9s %9s %11s %9s %5s\n", "offset  jitter  drift", "median", "p95", "max",
              "max >10 s", "covered", "steps");
  for (const auto& row : rows) {
    const auto r = Run(row.config, options, seconds, rate_hz);
    std::printf("%-27s %9.4f %9.4f %9.4f %11.4f %8.1f%% %5d\n", row.label.c_str(),
                r.median_ns / 1e6, r.p95_ns / 1e6, r.max_ns / 1e6, r.max_after_10s_ns / 1e6,
                r.covered, r.steps);
  }
  return 0;
}
