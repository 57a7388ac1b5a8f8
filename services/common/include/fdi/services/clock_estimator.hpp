#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fdi::services {

/// One exchange: t1 request sent and t4 reply received on the local clock; t2 request received
/// and t3 reply sent on the reference clock [ns] (NTP's four timestamps, RFC 5905 §8).
struct ClockExchange {
  std::int64_t t1_ns = 0, t2_ns = 0, t3_ns = 0, t4_ns = 0;
};

/// The reference clock as a function of the local one, valid at `at_local_ns`.
struct ClockEstimate {
  /// reference − local at at_local_ns. A double: beyond 2^53 ns (~104 days, e.g. a steady clock
  /// against Unix time, ~1.7e18 ns) it carries only ~256 ns; reference_ns is exact.
  double offset_ns = 0;
  /// d(offset)/d(local) × 1e6
  double drift_ppm = 0;
  /// ± bound of offset_ns: the clock filter's half width (at most half the chosen round trip +
  /// 1 ns) + dispersion grown with time since the last accepted exchange
  double uncertainty_ns = 0;
  /// the round trip (t4−t1)−(t3−t2) of the exchange the estimate rests on: the least of the
  /// exchanges the filter's intersection is made of
  double round_trip_ns = 0;
  std::int64_t at_local_ns = 0;
  // Added to the lead's interface:
  /// ToReference(at_local_ns): at_local_ns + offset, exact to 1 ns
  std::int64_t reference_ns = 0;
  /// drift_ppm comes from a fit (else it is the prior: 0, or the drift kept over a step)
  bool drift_fitted = false;
  /// the fitted drift was beyond max_drift_ppm and is clamped to it
  bool drift_clamped = false;
};

/// The mapping from a local clock to a reference clock, estimated from NTP's four-timestamp
/// request/reply exchanges (RFC 5905 §8, §10, §11). Pure: every time is given, none is read.
///
/// Per exchange (RFC 5905 §8): offset θ = ((t2−t1)+(t3−t4))/2, round trip δ = (t4−t1)−(t3−t2),
/// taken at the local midpoint x = (t1+t4)/2. Whatever the split of δ into the two one-way
/// delays (each ≥ 0), the true offset at x lies in [θ − δ/2, θ + δ/2] (θ − δ/2 = true − reply
/// delay, θ + δ/2 = true + request delay): that interval is what every step below works on.
///
/// - Clock filter (RFC 5905 §10): the last `window` accepted exchanges. Their intervals, carried to
///   the newest one's x with the drift and widened by the dispersion rate (NTP's ε = PHI·age), are
///   intersected: of them, the largest set that agree, by Marzullo's intersection algorithm
///   (RFC 5905 §11.2.1 runs it over servers to drop falsetickers; here it outvotes a lone
///   exchange that disagrees). The estimate is the intersection's midpoint, its uncertainty the
///   half width: never wider than the least-delay exchange's δ/2 + dispersion (NTP's choice),
///   and far narrower under jitter (the error is half the difference of the least one-way delays
///   seen in each direction, not of one exchange's).
/// - Drift (the frequency the discipline of RFC 5905 §11.3 tracks, here by least squares): a fit
///   of θ against x over the last `drift_window` accepted exchanges the intersection agreed with,
///   each weighted 1/b² with b its error bound beyond the least round trip seen, (δ − δmin)/2 +
///   floor; it needs ≥ 3 exchanges spanning ≥ 1 s. Fit and prior (0 ± max_drift/√3 at the
///   start, the kept drift after a step) are combined by inverse variance. The dispersion rate
///   is PHI + min(max_drift, 3σ(drift)).
/// - Outliers and steps: an exchange whose θ departs from the prediction by more than
///   max(step_threshold, δ/2 + uncertainty) is not accepted; `step_confirmations` of them in a
///   row that agree with each other (within their own δ/2 + step_agreement) are a step: the
///   filter restarts from them, the drift kept as the prior. Below the threshold an exchange is
///   accepted and votes: a lone one that disagrees is outvoted (and kept out of the drift fit), a
///   shift that holds half the window wins, and the drift fit restarts from it.
///
/// Not thread-safe: one owner, or a mutex around it.
class ClockEstimator {
 public:
  struct Options {
    /// exchanges in the clock filter (NTP's clock filter keeps 8)
    int window = 8;
    /// a fitted drift beyond it is not believed (clamped, flagged)
    double max_drift_ppm = 1000.0;
    /// a new exchange's offset this far from the prediction (beyond its own ± half round trip
    /// and the prediction's uncertainty) is a step candidate
    double step_threshold_ns = 20e6;
    /// consecutive candidates, mutually consistent, that make a step (a single one is an outlier
    /// and is rejected)
    int step_confirmations = 3;
    /// growth of the uncertainty with time since the last accepted exchange (NTP's PHI); the
    /// drift's own 3σ adds to it
    double dispersion_ppm = 15.0;
    // Added to the lead's interface:
    /// accepted exchanges in the drift fit (≥ 3)
    int drift_window = 64;
    /// slack beyond their half round trips within which step candidates agree [ns]
    double step_agreement_ns = 5e6;
  };

  /// kAccepted: into the filter. kInvalid: malformed, ignored. kOutlier: departs from the
  /// prediction, not accepted; it starts a run of step candidates. kStepCandidate: departs and
  /// agrees with the run before it (fewer than step_confirmations yet). kStep: the run is
  /// confirmed, the filter restarted from it.
  enum class Outcome { kAccepted, kInvalid, kOutlier, kStepCandidate, kStep };

  ClockEstimator();  // default Options
  /// @throws fdi::InvalidArgument naming the option out of its domain.
  explicit ClockEstimator(Options options);

  /// Adds one exchange; kInvalid (t4 < t1, t3 < t2, a negative round trip beyond 1 µs of clock
  /// granularity, non-monotonic t1 vs the last) with no change of state.
  Outcome Add(const ClockExchange& e);
  /// at least one accepted exchange
  bool synced() const { return !window_.empty(); }
  /// requires synced() (@throws fdi::InvalidArgument before)
  ClockEstimate Estimate(std::int64_t local_ns) const;
  /// local + offset(local) (rounded, saturated at the int64 ends), requires synced()
  std::int64_t ToReference(std::int64_t local_ns) const;
  /// the inverse (within 1 ns), requires synced()
  std::int64_t ToLocal(std::int64_t reference_ns) const;
  /// The last step detected: its size [ns] (new offset − predicted) and the local time it was
  /// confirmed (the confirming exchange's t4); nothing before any.
  std::optional<std::pair<double, std::int64_t>> last_step() const { return last_step_; }
  int steps() const { return steps_; }  ///< steps detected so far
  /// Exchanges that departed from the prediction and were dropped without making a step.
  int outliers() const { return outliers_; }
  const Options& options() const { return options_; }
  void Reset();

  /// Why `options` cannot be used (the option and its value), or nothing.
  static std::optional<std::string> WhyNotUsable(const Options& options);

 private:
  // One exchange reduced to its interval (long double: exact for int64 ns sums, see the .cpp).
  struct Sample {
    long double x = 0;      // local midpoint (t1+t4)/2 [ns]
    long double theta = 0;  // offset θ [ns]
    double delay = 0;       // round trip δ [ns]
    std::int64_t t4 = 0;
    bool fitted = false;  // in history_ (the drift fit)
  };
  // The filter's output: offset `offset` ± `half` at local `x`.
  struct Anchor {
    long double x = 0;
    long double offset = 0;
    double half = 0;
    double round_trip = 0;
  };

  static Sample ToSample(const ClockExchange& e);
  double Rate() const;  // dispersion rate, fraction per unit time
  long double OffsetAt(long double x) const;
  double UncertaintyAt(long double x) const;
  bool Agree(const Sample& a, const Sample& b) const;
  void FitDrift();
  // Which of window_ make up the intersection.
  std::vector<bool> UpdateAnchor();
  void Accept(Sample s);
  void Restart(std::vector<Sample> samples);

  Options options_;
  std::deque<Sample> window_;
  std::deque<Sample> history_;
  std::vector<Sample> candidates_;
  std::optional<std::int64_t> last_t1_;
  double prior_drift_ = 0, prior_var_ = 0;  // fraction, fraction²
  double drift_ = 0, drift_var_ = 0;
  bool drift_fitted_ = false, drift_clamped_ = false;
  Anchor anchor_;
  std::optional<std::pair<double, std::int64_t>> last_step_;
  int steps_ = 0;
  int outliers_ = 0;
};

std::string_view OutcomeName(ClockEstimator::Outcome o);

}  // namespace fdi::services
