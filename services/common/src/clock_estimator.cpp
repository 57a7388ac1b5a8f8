#include "fdi/services/clock_estimator.hpp"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "fdi/common/error.hpp"

namespace fdi::services {

// Timestamps are int64 ns; a reference clock in Unix time against a steady clock differs by
// ~1.7e18 ns, and garbage may reach the type's ends. With a 64-bit significand every int64, every
// difference or sum of two (|·| ≤ 2^64) and their halves are exact, and at 1.7e18 the spacing of
// representable values is 0.125 ns: sub-ns arithmetic without splitting int64 by hand.
static_assert(std::numeric_limits<long double>::digits >= 64,
              "ClockEstimator needs a long double with a 64-bit significand (x86-64, AArch64)");

namespace {

// A round trip this far below 0 is beyond the granularity of the clocks: the exchange is broken.
constexpr double kGranularityNs = 1e3;
// The timestamps' own resolution: every bound is at least this wide.
constexpr double kResolutionNs = 1.0;
// Exchanges spanning less than this give no believable drift (the fit waits).
constexpr long double kMinFitSpanNs = 1e9;
constexpr double kPpm = 1e-6;

std::int64_t RoundSaturated(long double v) {
  constexpr long double kMax = 9223372036854775807.0L;  // 2^63 − 1, exact in 64 bits
  if (std::isnan(v)) return 0;
  if (v >= kMax) return std::numeric_limits<std::int64_t>::max();
  if (v <= -kMax) return std::numeric_limits<std::int64_t>::min();
  return std::llroundl(v);
}

}  // namespace

std::string_view OutcomeName(ClockEstimator::Outcome o) {
  switch (o) {
    case ClockEstimator::Outcome::kAccepted:
      return "accepted";
    case ClockEstimator::Outcome::kInvalid:
      return "invalid";
    case ClockEstimator::Outcome::kOutlier:
      return "outlier";
    case ClockEstimator::Outcome::kStepCandidate:
      return "step candidate";
    case ClockEstimator::Outcome::kStep:
      return "step";
  }
  return "unknown";
}

std::optional<std::string> ClockEstimator::WhyNotUsable(const Options& o) {
  const auto finite_at_least = [](double v, double min) { return std::isfinite(v) && v >= min; };
  if (o.window < 1) return fmt::format("clock filter window must be >= 1 (got {})", o.window);
  if (o.drift_window < 3) return fmt::format("drift window must be >= 3 (got {})", o.drift_window);
  if (!finite_at_least(o.max_drift_ppm, 0) || o.max_drift_ppm <= 0 || o.max_drift_ppm >= 1e6) {
    return fmt::format("max drift must be in (0, 1e6) ppm (got {})", o.max_drift_ppm);
  }
  if (!finite_at_least(o.step_threshold_ns, 0) || o.step_threshold_ns <= 0) {
    return fmt::format("step threshold must be finite and > 0 ns (got {})", o.step_threshold_ns);
  }
  if (o.step_confirmations < 1) {
    return fmt::format("step confirmations must be >= 1 (got {})", o.step_confirmations);
  }
  if (!finite_at_least(o.dispersion_ppm, 0)) {
    return fmt::format("dispersion must be finite and >= 0 ppm (got {})", o.dispersion_ppm);
  }
  if (!finite_at_least(o.step_agreement_ns, 0)) {
    return fmt::format("step agreement must be finite and >= 0 ns (got {})", o.step_agreement_ns);
  }
  return std::nullopt;
}

ClockEstimator::ClockEstimator() : ClockEstimator(Options{}) {}

ClockEstimator::ClockEstimator(Options options) : options_(options) {
  if (const auto why = WhyNotUsable(options_)) throw InvalidArgument("ClockEstimator: " + *why);
  Reset();
}

void ClockEstimator::Reset() {
  window_.clear();
  history_.clear();
  candidates_.clear();
  last_t1_.reset();
  // Before any fit the drift is 0, known only to lie within ±max_drift: a uniform prior.
  prior_drift_ = 0;
  prior_var_ = std::pow(options_.max_drift_ppm * kPpm, 2) / 3;
  drift_ = prior_drift_;
  drift_var_ = prior_var_;
  drift_fitted_ = drift_clamped_ = false;
  anchor_ = Anchor{};
  last_step_.reset();
  steps_ = outliers_ = 0;
}

// RFC 5905 §8: θ = ((t2−t1)+(t3−t4))/2, δ = (t4−t1)−(t3−t2), at the local midpoint (t1+t4)/2.
ClockEstimator::Sample ClockEstimator::ToSample(const ClockExchange& e) {
  using L = long double;
  Sample s;
  s.x = (L(e.t1_ns) + L(e.t4_ns)) / 2;
  s.theta = ((L(e.t2_ns) - L(e.t1_ns)) + (L(e.t3_ns) - L(e.t4_ns))) / 2;
  s.delay = static_cast<double>((L(e.t4_ns) - L(e.t1_ns)) - (L(e.t3_ns) - L(e.t2_ns)));
  s.t4 = e.t4_ns;
  return s;
}

// The dispersion rate: NTP's PHI (the reference's and the local oscillator's wander) plus what
// the drift may be wrong by, 3σ of its estimate, at most max_drift (what it is known within).
double ClockEstimator::Rate() const {
  const double max = options_.max_drift_ppm * kPpm;
  return options_.dispersion_ppm * kPpm + std::min(max, 3 * std::sqrt(drift_var_));
}

// The estimate at local x: offset(x) = θ* + drift·(x − x*), ± u* + rate·|x − x*|.
long double ClockEstimator::OffsetAt(long double x) const {
  return anchor_.offset + static_cast<long double>(drift_) * (x - anchor_.x);
}

double ClockEstimator::UncertaintyAt(long double x) const {
  return anchor_.half + Rate() * static_cast<double>(std::fabs(x - anchor_.x));
}

// Two step candidates agree when their offsets, carried to one time by the drift, differ by no
// more than their half round trips, the dispersion between them and step_agreement.
bool ClockEstimator::Agree(const Sample& a, const Sample& b) const {
  const double dx = static_cast<double>(a.x - b.x);
  const double diff = static_cast<double>(a.theta - b.theta) - drift_ * dx;
  const double allowed = std::max(a.delay, 0.0) / 2 + std::max(b.delay, 0.0) / 2 +
                         options_.step_agreement_ns + Rate() * std::fabs(dx);
  return std::fabs(diff) <= allowed;
}

ClockEstimator::Outcome ClockEstimator::Add(const ClockExchange& e) {
  if (e.t4_ns < e.t1_ns || e.t3_ns < e.t2_ns) return Outcome::kInvalid;
  if (last_t1_ && e.t1_ns <= *last_t1_) return Outcome::kInvalid;  // duplicated or out of order
  const Sample s = ToSample(e);
  if (s.delay < -kGranularityNs) return Outcome::kInvalid;
  last_t1_ = e.t1_ns;

  if (!synced()) {
    Accept(s);
    return Outcome::kAccepted;
  }

  // An exchange consistent with the prediction: its interval θ ± δ/2 meets the estimate's
  // (or it departs by less than the step threshold, which small corrections stay within).
  const double departure = static_cast<double>(std::fabs(s.theta - OffsetAt(s.x)));
  const double allowed =
      std::max(options_.step_threshold_ns, std::max(s.delay, 0.0) / 2 + UncertaintyAt(s.x));
  if (departure <= allowed) {
    outliers_ += static_cast<int>(candidates_.size());  // a run broken: they were outliers
    candidates_.clear();
    Accept(s);
    return Outcome::kAccepted;
  }

  // Departs: the start or the continuation of a run of step candidates. One that disagrees with
  // the run starts a new one (else a lone garbage exchange before a real step would block it).
  const bool continues =
      !candidates_.empty() && std::all_of(candidates_.begin(), candidates_.end(),
                                          [&](const Sample& c) { return Agree(c, s); });
  if (!continues) {
    outliers_ += static_cast<int>(candidates_.size());
    candidates_.clear();
  }
  candidates_.push_back(s);
  if (static_cast<int>(candidates_.size()) < options_.step_confirmations) {
    return candidates_.size() == 1 ? Outcome::kOutlier : Outcome::kStepCandidate;
  }
  const long double predicted = OffsetAt(s.x);
  Restart(candidates_);
  candidates_.clear();
  last_step_ = std::make_pair(static_cast<double>(OffsetAt(s.x) - predicted), s.t4);
  ++steps_;
  return Outcome::kStep;
}

// An exchange consistent with the prediction joins the window (where it votes in the
// intersection). The drift fit takes only exchanges the window's intersection agrees with: a lone
// one it outvotes (a glitch below the step threshold) stays out of it. When the newest one wins
// the vote against exchanges already fitted (a step below the threshold, now half the window),
// the old level is done with: the fit restarts from the exchanges that agree, the drift kept as
// its prior (as after a step).
void ClockEstimator::Accept(Sample s) {
  window_.push_back(s);
  while (static_cast<int>(window_.size()) > options_.window) window_.pop_front();
  const std::vector<bool> agrees = UpdateAnchor();
  if (!agrees.back()) {
    window_.back().fitted = false;
    return;
  }
  bool outvoted_fitted = false;
  for (std::size_t k = 0; k + 1 < window_.size(); ++k) {
    if (window_[k].fitted && !agrees[k]) outvoted_fitted = true;
  }
  if (outvoted_fitted) {
    std::vector<Sample> agreeing;
    for (std::size_t k = 0; k < window_.size(); ++k) {
      if (agrees[k]) agreeing.push_back(window_[k]);
    }
    Restart(agreeing);
    return;
  }
  window_.back().fitted = true;
  history_.push_back(window_.back());
  while (static_cast<int>(history_.size()) > options_.drift_window) history_.pop_front();
  FitDrift();
  UpdateAnchor();
}

// The filter restarts from `samples` (a step's exchanges, or those that outvoted the fitted ones);
// the drift (a property of the oscillators, not of the step) is kept as the prior of the next fits.
void ClockEstimator::Restart(std::vector<Sample> samples) {
  prior_drift_ = drift_;
  prior_var_ = std::max({drift_var_, std::pow(options_.dispersion_ppm * kPpm, 2), 1e-18});
  window_.clear();
  history_.clear();
  for (auto& s : samples) {
    s.fitted = true;
    window_.push_back(s);
    history_.push_back(s);
  }
  while (static_cast<int>(window_.size()) > options_.window) window_.pop_front();
  while (static_cast<int>(history_.size()) > options_.drift_window) history_.pop_front();
  FitDrift();
  UpdateAnchor();
}

// Weighted least squares of θ against x (slope = drift), weights 1/b²: b = (δ − δmin)/2 + floor
// bounds how far an exchange's θ may be from the truth beyond what the fastest exchange leaves
// (a slow exchange may hide up to its extra δ/2 in one direction). The floor (1 µs + δmin/20)
// keeps the fastest exchange from carrying all the weight. Slope variance s²/Σw(x−x̄)², with s²
// the weighted residual variance (n − 2 degrees of freedom); combined with the prior by inverse
// variance: drift = (d0/v0 + d/v)/(1/v0 + 1/v), var = 1/(1/v0 + 1/v).
void ClockEstimator::FitDrift() {
  drift_ = prior_drift_;
  drift_var_ = prior_var_;
  drift_fitted_ = drift_clamped_ = false;
  const auto [first, last] = std::minmax_element(
      history_.begin(), history_.end(), [](const Sample& a, const Sample& b) { return a.x < b.x; });
  if (history_.size() >= 3 && last->x - first->x >= kMinFitSpanNs) {
    double min_delay = std::numeric_limits<double>::infinity();
    for (const auto& s : history_) min_delay = std::min(min_delay, std::max(s.delay, 0.0));
    const double floor = kGranularityNs + min_delay / 20;
    const Sample& ref = history_.back();
    double sw = 0, swx = 0, swy = 0;
    for (const auto& s : history_) {
      const double b = (std::max(s.delay, 0.0) - min_delay) / 2 + floor;
      const double w = 1 / (b * b);
      sw += w;
      swx += w * static_cast<double>(s.x - ref.x);
      swy += w * static_cast<double>(s.theta - ref.theta);
    }
    const double mx = swx / sw, my = swy / sw;
    double sxx = 0, sxy = 0;
    for (const auto& s : history_) {
      const double b = (std::max(s.delay, 0.0) - min_delay) / 2 + floor;
      const double w = 1 / (b * b);
      const double dx = static_cast<double>(s.x - ref.x) - mx;
      const double dy = static_cast<double>(s.theta - ref.theta) - my;
      sxx += w * dx * dx;
      sxy += w * dx * dy;
    }
    const double slope = sxy / sxx;
    double ssr = 0;
    for (const auto& s : history_) {
      const double b = (std::max(s.delay, 0.0) - min_delay) / 2 + floor;
      const double r = static_cast<double>(s.theta - ref.theta) - my -
                       slope * (static_cast<double>(s.x - ref.x) - mx);
      ssr += r * r / (b * b);
    }
    const double var = ssr / static_cast<double>(history_.size() - 2) / sxx;
    if (var > 0) {
      drift_var_ = 1 / (1 / prior_var_ + 1 / var);
      drift_ = drift_var_ * (prior_drift_ / prior_var_ + slope / var);
    } else {
      drift_ = slope;  // an exact fit
      drift_var_ = 0;
    }
    drift_fitted_ = true;
  }
  const double max = options_.max_drift_ppm * kPpm;
  if (std::fabs(drift_) > max) {
    drift_ = std::copysign(max, drift_);
    drift_clamped_ = true;
  }
}

// The clock filter's output at the newest exchange's x: the window's intervals carried there,
// θ_i + drift·(x − x_i) ± (δ_i/2 + rate·|x − x_i|), and of them the largest set that agree (have
// a common point): Marzullo's intersection algorithm, as RFC 5905 §11.2.1 runs it over servers,
// here over the window's exchanges, so that a lone exchange that disagrees (a glitch below the
// step threshold) is outvoted. Their intersection's midpoint is the offset, its half width the
// uncertainty. Ties: the set with the newest exchange (a small step is followed once it holds
// half the window), then the narrower intersection.
std::vector<bool> ClockEstimator::UpdateAnchor() {
  const long double x = window_.back().x;
  const double rate = Rate();
  struct Interval {
    long double lo, hi;
    double round_trip;
  };
  std::vector<Interval> intervals;
  intervals.reserve(window_.size());
  for (const auto& s : window_) {
    const long double age = x - s.x;
    // A round trip slightly below 0 (clock granularity) widens the bound by as much.
    const double half = std::max(s.delay, 0.0) / 2 + std::max(-s.delay, 0.0) + kResolutionNs +
                        rate * static_cast<double>(std::fabs(age));
    const long double center = s.theta + static_cast<long double>(drift_) * age;
    intervals.push_back({center - half, center + half, s.delay});
  }
  const Interval& newest = intervals.back();

  // Sweep the endpoints (a lower end before an upper one at the same point: touching intervals
  // agree); after each lower end, the span to the next endpoint is covered by `count` intervals,
  // and it is exactly their intersection.
  struct End {
    long double at;
    int step;  // +1 lower end, −1 upper end
  };
  std::vector<End> ends;
  ends.reserve(2 * intervals.size());
  for (const auto& i : intervals) ends.push_back({i.lo, +1}), ends.push_back({i.hi, -1});
  std::sort(ends.begin(), ends.end(), [](const End& a, const End& b) {
    return a.at < b.at || (a.at == b.at && a.step > b.step);
  });
  struct Best {
    int count = 0;
    bool with_newest = false;
    long double lo = 0, hi = 0;
  } best;
  int count = 0;
  for (std::size_t k = 0; k + 1 < ends.size(); ++k) {
    count += ends[k].step;
    if (ends[k].step < 0) continue;
    const long double lo = ends[k].at, hi = ends[k + 1].at;
    const bool with_newest = newest.lo <= lo && hi <= newest.hi;
    const bool better =
        count > best.count ||
        (count == best.count && (with_newest > best.with_newest ||
                                 (with_newest == best.with_newest && hi - lo < best.hi - best.lo)));
    if (better) best = Best{count, with_newest, lo, hi};
  }
  // The exchange it rests on: the least round trip of the agreeing set.
  std::vector<bool> agrees(intervals.size());
  double round_trip = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < intervals.size(); ++k) {
    agrees[k] = intervals[k].lo <= best.lo && best.hi <= intervals[k].hi;
    if (agrees[k]) round_trip = std::min(round_trip, intervals[k].round_trip);
  }
  anchor_ =
      Anchor{x, (best.lo + best.hi) / 2, static_cast<double>((best.hi - best.lo) / 2), round_trip};
  return agrees;
}

ClockEstimate ClockEstimator::Estimate(std::int64_t local_ns) const {
  if (!synced()) throw InvalidArgument("ClockEstimator::Estimate: no exchange accepted yet");
  ClockEstimate e;
  e.at_local_ns = local_ns;
  e.offset_ns = static_cast<double>(OffsetAt(static_cast<long double>(local_ns)));
  e.drift_ppm = drift_ / kPpm;
  e.uncertainty_ns = UncertaintyAt(static_cast<long double>(local_ns));
  e.round_trip_ns = anchor_.round_trip;
  e.reference_ns = ToReference(local_ns);
  e.drift_fitted = drift_fitted_;
  e.drift_clamped = drift_clamped_;
  return e;
}

std::int64_t ClockEstimator::ToReference(std::int64_t local_ns) const {
  if (!synced()) throw InvalidArgument("ClockEstimator::ToReference: no exchange accepted yet");
  const long double local = static_cast<long double>(local_ns);
  return RoundSaturated(local + OffsetAt(local));
}

// reference = l + θ* + d·(l − x*)  ⇔  l = x* + (reference − θ* − x*)/(1 + d).
std::int64_t ClockEstimator::ToLocal(std::int64_t reference_ns) const {
  if (!synced()) throw InvalidArgument("ClockEstimator::ToLocal: no exchange accepted yet");
  const long double u = (static_cast<long double>(reference_ns) - anchor_.offset - anchor_.x) /
                        (1 + static_cast<long double>(drift_));
  return RoundSaturated(anchor_.x + u);
}

}  // namespace fdi::services
