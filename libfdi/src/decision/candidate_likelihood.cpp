#include "fdi/decision/candidate_likelihood.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "fdi/common/error.hpp"

namespace fdi::decision {

namespace {

// The standard normal quantile z_p (bisection on Φ(z) = p; Φ from erfc).
double NormalQuantile(double p) {
  double lo = -10.0, hi = 10.0;
  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The residual whose samples give a steady channel's block mean.
int ResidualOf(int channel) {
  switch (channel) {
    case kEvR1:
      return residual::kR1IrFront;
    case kEvR2:
      return residual::kR2WheelGyro;
    case kEvR5:
      return residual::kR5Gps;
    case kEvR6:
      return residual::kR6IrRear;
    default:
      return -1;
  }
}

}  // namespace

std::array<SensorEvidenceModel, residual::kMonitoredSensorCount> SensorEvidenceModels(double r) {
  std::array<SensorEvidenceModel, residual::kMonitoredSensorCount> out{};
  for (int k = 0; k < residual::kMonitoredSensorCount; ++k) {
    SensorEvidenceModel& m = out[k];
    m.sensor = residual::kMonitoredSensorTable[k].component;
    switch (m.sensor) {
      case sim::Component::kIrFront:
        m.anchor = kEvR1;
        break;
      case sim::Component::kIrRear:
        m.anchor = kEvR6;
        break;
      case sim::Component::kEncoderRight:
        // R2 = −u: S = (r/2)Δ_W u = −(r/2)Δ_W R2, R5 = −(r/2)u = (r/2)R2.
        m.anchor = kEvR2;
        m.per_anchor[kEvS] = -r / 2.0;
        m.per_anchor[kEvR5] = r / 2.0;
        break;
      case sim::Component::kEncoderLeft:
        // R2 = +u: S = (r/2)Δ_W R2, R5 = −(r/2)R2.
        m.anchor = kEvR2;
        m.per_anchor[kEvS] = r / 2.0;
        m.per_anchor[kEvR5] = -r / 2.0;
        break;
      case sim::Component::kGyro:
        // R2 = (d/r)u; R3 and R4 move by ∓(d/2)Δ_W u: their mean S does not, nor R5.
        m.anchor = kEvR2;
        break;
      case sim::Component::kAccelerometer:
        m.anchor = kEvS;
        break;
      case sim::Component::kGps:
        m.anchor = kEvR5;
        break;
      case sim::Component::kActuator:
        break;
    }
  }
  return out;
}

double ChiSquareQuantile(int k, double p) {
  const double z = NormalQuantile(p);
  const double a = 2.0 / (9.0 * k);
  const double c = 1.0 - a + z * std::sqrt(a);
  return k * c * c * c;
}

CandidateLikelihood::CandidateLikelihood(int vehicles, double wheel_radius_m, EvidenceNoise noise,
                                         double alpha)
    : models_(SensorEvidenceModels(wheel_radius_m)),
      noise_(std::move(noise)),
      log_threshold_(std::log(1.0 / alpha)),
      alpha_(alpha) {
  if (!(noise_.block_s > 0.0) || noise_.increment_blocks < 1)
    throw InvalidArgument("the likelihood test's block and W must be positive");
  for (int c = 0; c < kEvidenceChannelCount; ++c) {
    if (c != kEvS && !(noise_.sigma[c] > 0.0))
      throw InvalidArgument("the likelihood test's block σ must be positive");
  }
  if (noise_.increment_covariance.empty() || !(noise_.increment_covariance[0] > 0.0))
    throw InvalidArgument("the likelihood test's increment variance must be positive");
  if (!(alpha > 0.0 && alpha < 1.0))
    throw InvalidArgument("the likelihood test's α must be in (0, 1)");
  if (vehicles < 0) throw InvalidArgument("the likelihood test needs a vehicle count ≥ 0");
  history_.assign(vehicles, std::vector<Block>(kHistoryBlocks));
}

long CandidateLikelihood::BlockOf(double t_s) const {
  return static_cast<long>(std::floor(t_s / noise_.block_s + 1e-9));
}

void CandidateLikelihood::OnSample(int vehicle, int r, double t_s, double raw) {
  if (vehicle < 0 || vehicle >= static_cast<int>(history_.size()) || !std::isfinite(raw)) return;
  // Every residual of every vehicle reports at the same frame times: one division per frame.
  if (t_s != last_t_s_) {
    last_t_s_ = t_s;
    last_index_ = BlockOf(t_s);
  }
  const long index = last_index_;
  Block& b = history_[vehicle][Slot(index)];
  if (b.index != index) b = Block{index, {}, {}};
  b.sum[r] += raw;
  ++b.count[r];
}

std::optional<double> CandidateLikelihood::MeanOf(int vehicle, long index, int r) const {
  if (index < 0) return std::nullopt;
  const Block& b = history_[vehicle][Slot(index)];
  if (b.index != index || b.count[r] == 0) return std::nullopt;
  return b.sum[r] / b.count[r];
}

std::optional<double> CandidateLikelihood::ChannelMean(int vehicle, long index, int c) const {
  if (c == kEvS) {
    const auto r3 = MeanOf(vehicle, index, residual::kR3RightIncrement);
    const auto r4 = MeanOf(vehicle, index, residual::kR4LeftIncrement);
    if (!r3 || !r4) return std::nullopt;
    return 0.5 * (*r3 + *r4);
  }
  if (c == kEvR5) {
    // Pairs of blocks (2B: ten fixes), starting at even indices.
    if (index % 2 != 0) return std::nullopt;
    const auto a = MeanOf(vehicle, index, residual::kR5Gps);
    const auto b = MeanOf(vehicle, index + 1, residual::kR5Gps);
    if (!a || !b) return std::nullopt;
    return 0.5 * (*a + *b);
  }
  return MeanOf(vehicle, index, ResidualOf(c));
}

double CandidateLikelihood::VarianceScale(int vehicle, long index, int c) const {
  if (c == kEvS || !(noise_.samples[c] > 0.0)) return 1.0;
  auto count = [&](long i, int r) {
    const Block& b = history_[vehicle][Slot(i)];
    return b.index == i ? b.count[r] : 0;
  };
  const int n = c == kEvR5 ? count(index, residual::kR5Gps) + count(index + 1, residual::kR5Gps)
                           : count(index, ResidualOf(c));
  return n > 0 ? std::max(1.0, noise_.samples[c] / n) : 1.0;
}

std::pair<double, int> CandidateLikelihood::Misfit(int vehicle, const SensorEvidenceModel& m,
                                                   long first, long last) const {
  const int w = noise_.increment_blocks;
  // u_b read from the anchor, where it is steady (every model with other gains is).
  auto anchor_at = [&](long b) { return ChannelMean(vehicle, b, m.anchor); };
  // Each channel's mean from the anchor's blocks it depends on — needed whether the gain is 0 or
  // not, so that candidates of one anchor weigh the same blocks: S by the increment over W, R5
  // over its pair, the others block by block.
  auto mean_of = [&](int c, long b) -> std::optional<double> {
    if (c == kEvS) {
      const auto now = anchor_at(b), before = anchor_at(b - w);
      if (!now || !before) return std::nullopt;
      return m.per_anchor[c] * (*now - *before);
    }
    if (c == kEvR5) {
      const auto a = anchor_at(b), a2 = anchor_at(b + 1);
      if (!a || !a2) return std::nullopt;
      return m.per_anchor[c] * 0.5 * (*a + *a2);
    }
    const auto a = anchor_at(b);
    if (!a) return std::nullopt;
    return m.per_anchor[c] * *a;
  };
  double q = 0.0;
  int terms = 0;
  for (int c = 0; c < kEvidenceChannelCount; ++c) {
    if (c == m.anchor) continue;
    if (c != kEvS) {
      for (long b = first; b <= last; ++b) {
        if (c == kEvR5 && b + 1 > last) break;  // the pair must have ended
        const auto x = ChannelMean(vehicle, b, c);
        if (!x) continue;
        const auto mu = mean_of(c, b);
        if (!mu) continue;
        const double e = (*x - *mu) / noise_.sigma[c];
        q += e * e / VarianceScale(vehicle, b, c);
        ++terms;
      }
      continue;
    }
    // S: its blocks share ∫a over W, so its misfit is weighed by the inverse covariance.
    std::vector<long> at;
    std::vector<double> e;
    for (long b = first; b <= last; ++b) {
      const auto x = ChannelMean(vehicle, b, c);
      if (!x) continue;
      const auto mu = mean_of(c, b);
      if (!mu) continue;
      at.push_back(b);
      e.push_back(*x - *mu);
    }
    if (at.empty()) continue;
    const int n = static_cast<int>(at.size());
    Eigen::MatrixXd cov(n, n);
    const auto& lags = noise_.increment_covariance;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const auto lag = static_cast<size_t>(std::abs(at[i] - at[j]));
        cov(i, j) = lag < lags.size() ? lags[lag] : 0.0;
      }
    }
    const Eigen::Map<const Eigen::VectorXd> ev(e.data(), n);
    q += ev.dot(cov.ldlt().solve(ev));
    terms += n;
  }
  return {q, terms};
}

LikelihoodDecision CandidateLikelihood::Decide(int vehicle,
                                               const std::vector<sim::Component>& candidates,
                                               double from_s, double now_s) const {
  LikelihoodDecision out;
  if (vehicle < 0 || vehicle >= static_cast<int>(history_.size()) || candidates.size() < 2)
    return out;
  const long last = BlockOf(now_s) - 1;  // the block under way has not ended
  const long first = std::max(BlockOf(from_s), last - kHistoryBlocks + noise_.increment_blocks + 2);
  if (last < first) return out;
  struct Fit {
    sim::Component sensor;
    double q;
    int terms;
  };
  std::vector<Fit> fits;
  for (sim::Component c : candidates) {
    const int k = residual::MonitoredSensorIndex(c);
    if (k < 0) return out;  // not a monitored sensor: nothing to weigh
    // With a signal free in every block, each candidate explains its anchor exactly: misfits of
    // different anchors are not comparable (each leaves other channels' noise in), so only
    // candidates of one anchor are weighed.
    if (models_[k].anchor != models_[residual::MonitoredSensorIndex(candidates[0])].anchor) {
      return out;
    }
    const auto [q, terms] = Misfit(vehicle, models_[k], first, last);
    fits.push_back({c, q, terms});
  }
  std::sort(fits.begin(), fits.end(), [](const Fit& a, const Fit& b) { return a.q < b.q; });
  out.best = fits[0].sensor;
  out.runner_up = fits[1].sensor;
  out.log_ratio = 0.5 * (fits[1].q - fits[0].q);
  out.fit = fits[0].q;
  out.terms = fits[0].terms;
  const bool plausible =
      fits[0].terms > 0 && fits[0].q <= ChiSquareQuantile(fits[0].terms, 1.0 - alpha_);
  if (plausible && out.log_ratio >= log_threshold_) out.chosen = fits[0].sensor;
  return out;
}

}  // namespace fdi::decision
